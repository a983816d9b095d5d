// An independent Fast DDS 2.x peer for the dragline node (issue 10), written against the
// DDS-layer API (DomainParticipant, Topic, DataWriter, DataReader) with types that fastddsgen
// generates from tests/fastdds/idl/*.idl (the DDS IDL rosidl writes for ROS 2). It talks to the
// node exactly as a ROS 2 node on rmw_fastrtps does:
//   - topics `rt/<name>`; commands reliable, volatile, keep-last 10; latched outputs reliable,
//     transient-local, keep-last 1;
//   - services `rq/<service>Request` / `rr/<service>Reply` (reliable, volatile, keep-last 10)
//     in rmw_fastrtps's layout: plain request/response structs, the request written with
//     WriteParams whose related_sample_identity.writer_guid is the client's reply reader GUID;
//     a reply is accepted only when its SampleInfo.related_sample_identity has the client's
//     request writer GUID or reply reader GUID and the request's sequence number.
// Built by tests/fastdds/build.sh into target/fastdds/fastdds_peer; run by tests/node_interop.rs.
//
// Usage (ROS_DOMAIN_ID from the environment, default 0; one JSON object per line on stdout):
//   fastdds_peer scenario TIMEOUT HOIST D1,D2,... SETTLE_HOIST SETTLE_DRAG SETTLE_AZIMUTH
//   fastdds_peer settle TIMEOUT HOIST DRAG AZIMUTH
//   fastdds_peer list_parameters TIMEOUT
//   fastdds_peer get_parameters TIMEOUT NAME
//   fastdds_peer set_parameters TIMEOUT NAME double|string VALUE
// TIMEOUT (s) bounds each wait. Exit 0 when every step got its answer, 2 when one did not (the
// scenario goes on with its next step, so one missing answer does not hide the others).
// Run only inside .ci/netns-run.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastrtps/rtps/common/WriteParams.h>

#include "dragline_msgsPubSubTypes.h"
#include "geometry_msgsPubSubTypes.h"
#include "rcl_interfacesPubSubTypes.h"
#include "std_msgsPubSubTypes.h"

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::SequenceNumber_t;
using eprosima::fastrtps::rtps::WriteParams;
using Clock = std::chrono::steady_clock;

namespace ddsmsg = dragline_msgs::msg::dds_;
namespace ddssrv = dragline_msgs::srv::dds_;
namespace rclmsg = rcl_interfaces::msg::dds_;
namespace rclsrv = rcl_interfaces::srv::dds_;
using Float64 = std_msgs::msg::dds_::Float64_;
using PoseStamped = geometry_msgs::msg::dds_::PoseStamped_;

static const std::string NS = "/dragline";
static const std::string NODE = NS + "/dragline_equilibrium";
static const uint8_t PARAMETER_DOUBLE = 3;
static const uint8_t PARAMETER_STRING = 4;

// ---- JSON output ---------------------------------------------------------------------------

static std::string quote(const std::string& s) {
    std::ostringstream o;
    o << '"';
    for (unsigned char c : s) {
        if (c == '"' || c == '\\') o << '\\' << c;
        else if (c < 0x20) { char b[8]; std::snprintf(b, sizeof b, "\\u%04x", c); o << b; }
        else o << c;
    }
    o << '"';
    return o.str();
}

static std::string num(double v) {
    if (!std::isfinite(v)) return "null";
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

static std::string strings(const std::vector<std::string>& v) {
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + quote(v[i]);
    return s + "]";
}

static std::string guid(const GUID_t& g) {
    std::ostringstream o;
    o << g;
    return o.str();
}

// One JSON object, fields in the order added: Obj("settle").b("success", true).emit().
struct Obj {
    std::string body;
    explicit Obj(const std::string& event) { raw("event", quote(event)); }
    Obj& raw(const std::string& k, const std::string& json) {
        body += (body.empty() ? "" : ",") + quote(k) + ":" + json;
        return *this;
    }
    Obj& n(const std::string& k, double v) { return raw(k, num(v)); }
    Obj& i(const std::string& k, long long v) { return raw(k, std::to_string(v)); }
    Obj& s(const std::string& k, const std::string& v) { return raw(k, quote(v)); }
    Obj& b(const std::string& k, bool v) { return raw(k, v ? "true" : "false"); }
    void emit() const { std::cout << "{" << body << "}" << std::endl; }
};

static int failures = 0;

static void fail(const std::string& what) {
    std::cerr << "fastdds_peer: " << what << std::endl;
    Obj("error").s("what", what).emit();
    ++failures;
}

// ---- DDS entities --------------------------------------------------------------------------

static DataWriterQos writer_qos() {
    DataWriterQos q = DATAWRITER_QOS_DEFAULT;
    q.reliability().kind = RELIABLE_RELIABILITY_QOS;
    q.durability().kind = VOLATILE_DURABILITY_QOS;
    q.history().kind = KEEP_LAST_HISTORY_QOS;
    q.history().depth = 10;
    return q;
}

static DataReaderQos reader_qos(bool latched) {
    DataReaderQos q = DATAREADER_QOS_DEFAULT;
    q.reliability().kind = RELIABLE_RELIABILITY_QOS;
    q.durability().kind = latched ? TRANSIENT_LOCAL_DURABILITY_QOS : VOLATILE_DURABILITY_QOS;
    q.history().kind = KEEP_LAST_HISTORY_QOS;
    q.history().depth = latched ? 1 : 10;
    return q;
}

// The participant, its publisher and subscriber, and topics by name (types registered once).
struct Dds {
    DomainParticipant* participant = nullptr;
    Publisher* publisher = nullptr;
    Subscriber* subscriber = nullptr;
    std::map<std::string, Topic*> topics;

    explicit Dds(int domain) {
        DomainParticipantQos q = PARTICIPANT_QOS_DEFAULT;
        q.name("fastdds_peer");
        participant = DomainParticipantFactory::get_instance()->create_participant(domain, q);
        if (!participant) { std::cerr << "fastdds_peer: no participant\n"; std::exit(3); }
        publisher = participant->create_publisher(PUBLISHER_QOS_DEFAULT);
        subscriber = participant->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
    }

    template <class PubSubType>
    Topic* topic(const std::string& name) {
        auto it = topics.find(name);
        if (it != topics.end()) return it->second;
        TypeSupport type(new PubSubType());
        type.register_type(participant);  // a second registration of the same type is a no-op
        Topic* t = participant->create_topic(name, type.get_type_name(), TOPIC_QOS_DEFAULT);
        if (!t) { std::cerr << "fastdds_peer: cannot create topic " << name << "\n"; std::exit(3); }
        return topics[name] = t;
    }
};

static bool wait_until(const std::function<bool()>& pred, Clock::time_point end) {
    while (Clock::now() < end) {
        if (pred()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return pred();
}

static Clock::time_point after(double seconds) {
    return Clock::now() + std::chrono::milliseconds(static_cast<long long>(seconds * 1000));
}

static int matched(DataWriter* w) {
    PublicationMatchedStatus s;
    w->get_publication_matched_status(s);
    return s.current_count;
}

static int matched(DataReader* r) {
    SubscriptionMatchedStatus s;
    r->get_subscription_matched_status(s);
    return s.current_count;
}

// Takes every valid sample available now.
template <class T>
static std::vector<T> take_all(DataReader* r) {
    std::vector<T> out;
    T sample;
    SampleInfo info;
    while (r->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) out.push_back(sample);
    }
    return out;
}

// ---- Service client, rmw_fastrtps layout --------------------------------------------------

template <class ReqPS, class RepPS, class Req, class Rep>
struct Client {
    std::string service;
    DataWriter* writer;
    DataReader* reader;
    int ignored = 0;

    Client(Dds& dds, const std::string& name) : service(name) {
        writer = dds.publisher->create_datawriter(dds.topic<ReqPS>("rq" + name + "Request"), writer_qos());
        reader = dds.subscriber->create_datareader(dds.topic<RepPS>("rr" + name + "Reply"), reader_qos(false));
    }

    // Sends `req` once the service is available (both directions matched, as rcl's
    // wait_for_service) and waits for its reply; false (and a reason on stderr) on a timeout.
    bool call(const Req& req, Rep& rep, double timeout) {
        auto end = after(timeout);
        if (!wait_until([&] { return matched(writer) >= 1 && matched(reader) >= 1; }, end)) {
            fail(service + ": service not available (request writer matched " +
                 std::to_string(matched(writer)) + ", reply reader matched " +
                 std::to_string(matched(reader)) + ")");
            return false;
        }
        // Matched here is not yet matched there: give the node time to take in our reply
        // reader, or its (volatile) reply may be written before it knows of us.
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
        WriteParams wparams;
        wparams.related_sample_identity().writer_guid() = reader->guid();
        if (!writer->write(const_cast<Req*>(&req), wparams)) {
            fail(service + ": write failed");
            return false;
        }
        const GUID_t writer_guid = wparams.sample_identity().writer_guid();
        const SequenceNumber_t seq = wparams.sample_identity().sequence_number();
        Obj("request").s("service", service).s("writer_guid", guid(writer_guid))
            .s("reader_guid", guid(reader->guid())).i("seq", seq.to64long()).emit();
        if (writer_guid != writer->guid() || seq == SequenceNumber_t::unknown()) {
            fail(service + ": the write did not report the request's sample identity");
            return false;
        }
        while (Clock::now() < end) {
            SampleInfo info;
            Rep sample;
            while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
                if (!info.valid_data) continue;
                const auto& rel = info.related_sample_identity;
                bool ours = rel.writer_guid() == writer->guid() || rel.writer_guid() == reader->guid();
                if (ours && rel.sequence_number() == seq) {
                    rep = sample;
                    return true;
                }
                ++ignored;
                Obj("ignored_reply").s("service", service).s("related_writer_guid", guid(rel.writer_guid()))
                    .i("related_seq", rel.sequence_number().to64long()).emit();
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        fail(service + ": no reply to request seq " + std::to_string(seq.to64long()) + " within " +
             num(timeout) + " s (" + std::to_string(ignored) + " replies ignored)");
        return false;
    }
};

using SettleClient = Client<ddssrv::Settle_Request_PubSubType, ddssrv::Settle_Response_PubSubType,
                            ddssrv::Settle_Request_, ddssrv::Settle_Response_>;
using ListClient = Client<rclsrv::ListParameters_Request_PubSubType, rclsrv::ListParameters_Response_PubSubType,
                          rclsrv::ListParameters_Request_, rclsrv::ListParameters_Response_>;
using GetClient = Client<rclsrv::GetParameters_Request_PubSubType, rclsrv::GetParameters_Response_PubSubType,
                         rclsrv::GetParameters_Request_, rclsrv::GetParameters_Response_>;
using SetClient = Client<rclsrv::SetParameters_Request_PubSubType, rclsrv::SetParameters_Response_PubSubType,
                         rclsrv::SetParameters_Request_, rclsrv::SetParameters_Response_>;

// The node's parameter services.
struct Params {
    ListClient list;
    GetClient get;
    SetClient set;
    explicit Params(Dds& dds)
        : list(dds, NODE + "/list_parameters"), get(dds, NODE + "/get_parameters"),
          set(dds, NODE + "/set_parameters") {}
};

static double segment_max(const ddsmsg::EquilibriumState_& s, const std::string& name) {
    for (const auto& g : s.segments()) if (g.name() == name) return g.tension_max();
    return NAN;
}

// ---- Steps ---------------------------------------------------------------------------------

static void do_settle(SettleClient& c, double h, double d, double a, double timeout) {
    ddssrv::Settle_Request_ req;
    req.hoist_length(h);
    req.drag_length(d);
    req.boom_azimuth(a);
    ddssrv::Settle_Response_ rep;
    if (!c.call(req, rep, timeout)) return;
    const auto& s = rep.state();
    Obj("settle").b("success", rep.success()).s("message", rep.message())
        .n("carry_angle", s.carry_angle()).s("frame_id", s.header().frame_id())
        .n("hoist_length", s.command().hoist_length()).n("drag_length", s.command().drag_length())
        .n("boom_azimuth", s.command().boom_azimuth()).b("converged", s.report().converged())
        .i("bodies", s.bodies().size()).i("segments", s.segments().size()).emit();
}

static void do_list(ListClient& c, double timeout) {
    rclsrv::ListParameters_Request_ req;  // prefixes empty, depth 0 (DEPTH_RECURSIVE)
    req.depth(0);
    rclsrv::ListParameters_Response_ rep;
    if (!c.call(req, rep, timeout)) return;
    Obj("list_parameters").raw("names", strings(rep.result().names()))
        .raw("prefixes", strings(rep.result().prefixes())).emit();
}

static void do_get(GetClient& c, const std::string& name, const std::string& phase, double timeout) {
    rclsrv::GetParameters_Request_ req;
    req.names({name});
    rclsrv::GetParameters_Response_ rep;
    if (!c.call(req, rep, timeout)) return;
    Obj o("get_parameters");
    o.s("phase", phase).s("name", name).i("values", rep.values().size());
    if (!rep.values().empty()) {
        const auto& v = rep.values()[0];
        o.i("type", v.type()).n("double_value", v.double_value()).s("string_value", v.string_value());
    }
    o.emit();
}

static void do_set(SetClient& c, const std::string& label, const std::string& name,
                   const std::string& kind, const std::string& value, double timeout) {
    rclmsg::Parameter_ p;
    p.name(name);
    if (kind == "double") {
        p.value().type(PARAMETER_DOUBLE);
        p.value().double_value(std::strtod(value.c_str(), nullptr));
    } else {
        p.value().type(PARAMETER_STRING);
        p.value().string_value(value);
    }
    rclsrv::SetParameters_Request_ req;
    req.parameters({p});
    rclsrv::SetParameters_Response_ rep;
    if (!c.call(req, rep, timeout)) return;
    Obj o("set_parameters");
    o.s("case", label).s("name", name).s("type", kind).s("value", value).i("results", rep.results().size());
    if (!rep.results().empty()) o.b("successful", rep.results()[0].successful()).s("reason", rep.results()[0].reason());
    o.emit();
}

// The node's latched outputs, read as a late joiner.
struct Latched {
    DataReader* carry;
    DataReader* pose;
    DataReader* state;
    DataReader* hoist_tension;
    explicit Latched(Dds& dds) {
        auto r = [&](Topic* t) { return dds.subscriber->create_datareader(t, reader_qos(true)); };
        using namespace std_msgs::msg::dds_;
        carry = r(dds.topic<Float64_PubSubType>("rt" + NS + "/carry_angle"));
        pose = r(dds.topic<geometry_msgs::msg::dds_::PoseStamped_PubSubType>("rt" + NS + "/bucket_pose"));
        state = r(dds.topic<ddsmsg::EquilibriumState_PubSubType>("rt" + NS + "/state"));
        hoist_tension = r(dds.topic<Float64_PubSubType>("rt" + NS + "/tension/hoist_rope"));
    }
};

static int scenario(Dds& dds, double timeout, double hoist, const std::vector<double>& drags,
                    double sh, double sd, double sa) {
    Latched in(dds);
    // 1. The latched outputs, as a late joiner gets them.
    std::vector<double> carry, tension;
    std::vector<PoseStamped> pose;
    std::vector<ddsmsg::EquilibriumState_> state;
    auto poll = [&] {
        for (auto& c : take_all<Float64>(in.carry)) carry.push_back(c.data());
        for (auto& t : take_all<Float64>(in.hoist_tension)) tension.push_back(t.data());
        for (auto& p : take_all<PoseStamped>(in.pose)) pose.push_back(p);
        for (auto& s : take_all<ddsmsg::EquilibriumState_>(in.state)) state.push_back(s);
    };
    if (!wait_until([&] { poll(); return !carry.empty() && !pose.empty() && !state.empty() && !tension.empty(); },
                    after(timeout))) {
        fail("no latched sample on carry_angle, bucket_pose, state or tension/hoist_rope (got " +
             std::to_string(carry.size()) + ", " + std::to_string(pose.size()) + ", " +
             std::to_string(state.size()) + ", " + std::to_string(tension.size()) + ")");
        return 2;
    }
    const auto& p = pose.back().pose();
    const auto& s0 = state.back();
    Obj("latched_carry").n("value", carry.back()).i("samples", carry.size()).emit();
    Obj("latched_pose").s("frame_id", pose.back().header().frame_id())
        .n("x", p.position().x()).n("y", p.position().y()).n("z", p.position().z())
        .n("qx", p.orientation().x()).n("qy", p.orientation().y()).n("qz", p.orientation().z())
        .n("qw", p.orientation().w()).i("samples", pose.size()).emit();
    Obj("latched_state").n("carry_angle", s0.carry_angle()).s("frame_id", s0.header().frame_id())
        .n("hoist_length", s0.command().hoist_length()).n("drag_length", s0.command().drag_length())
        .n("x", s0.bucket_pose().position().x()).n("y", s0.bucket_pose().position().y())
        .n("z", s0.bucket_pose().position().z()).n("hoist_tension_max", segment_max(s0, "hoist_rope"))
        .b("converged", s0.report().converged()).i("bodies", s0.bodies().size())
        .i("segments", s0.segments().size()).emit();
    Obj("latched_tension").s("segment", "hoist_rope").n("value", tension.back()).emit();

    // 2. Commands, as `ros2 topic pub` sends them; each answered by a new latched carry angle.
    auto command_writer = [&](const std::string& name) {
        return dds.publisher->create_datawriter(dds.topic<std_msgs::msg::dds_::Float64_PubSubType>("rt" + NS + "/" + name),
                                                writer_qos());
    };
    DataWriter* hoist_w = command_writer("hoist_length_cmd");
    DataWriter* drag_w = command_writer("drag_length_cmd");
    if (!wait_until([&] { return matched(hoist_w) >= 1 && matched(drag_w) >= 1; }, after(timeout))) {
        fail("the node's hoist_length_cmd / drag_length_cmd readers never matched");
        return 2;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    Float64 msg;
    msg.data(hoist);
    hoist_w->write(&msg);
    Obj("sent").s("topic", "hoist_length_cmd").n("value", hoist).emit();
    for (double d : drags) {
        carry.clear();
        state.clear();
        msg.data(d);
        drag_w->write(&msg);
        Obj("sent").s("topic", "drag_length_cmd").n("value", d).emit();
        // The state answering (hoist, d), then a carry angle equal to that state's.
        bool answered = false;
        ddsmsg::EquilibriumState_ answer;
        size_t shown = 0;
        bool ok = wait_until([&] {
            poll();
            for (; shown < carry.size(); ++shown) Obj("carry").n("value", carry[shown]).n("after_drag", d).emit();
            for (const auto& s : state) {
                if (std::fabs(s.command().drag_length() - d) < 1e-9 &&
                    std::fabs(s.command().hoist_length() - hoist) < 1e-9) {
                    answer = s;
                    answered = true;
                }
            }
            state.clear();
            return answered && !carry.empty() && std::fabs(carry.back() - answer.carry_angle()) <= 1e-12;
        }, after(timeout));
        if (!answered) {
            fail("no state answering hoist " + num(hoist) + " drag " + num(d));
            continue;
        }
        Obj o("step");
        o.n("drag", d).n("hoist", hoist).n("carry_angle", carry.empty() ? NAN : carry.back())
            .n("state_carry_angle", answer.carry_angle()).n("state_drag", answer.command().drag_length())
            .n("state_hoist", answer.command().hoist_length()).b("converged", answer.report().converged())
            .i("carry_samples", carry.size());
        o.emit();
        if (!ok) fail("carry_angle never agreed with the state answering drag " + num(d));
    }

    // 3. ~/settle: answers without moving the node.
    SettleClient settle(dds, NODE + "/settle");
    state.clear();
    do_settle(settle, sh, sd, sa, timeout);
    std::this_thread::sleep_for(std::chrono::seconds(1));
    poll();
    Obj("states_after_settle").i("count", state.size()).emit();

    // 4. Parameters: list, get, a valid set, two invalid ones (out of range, wrong type), get.
    Params params(dds);
    do_list(params.list, timeout);
    do_get(params.get, "transient_rate", "before", timeout);
    do_set(params.set, "valid", "transient_rate", "double", "10.0", timeout);
    do_set(params.set, "out_of_range", "transient_rate", "double", "-1.0", timeout);
    do_set(params.set, "wrong_type", "transient_rate", "string", "fast", timeout);
    do_get(params.get, "transient_rate", "after", timeout);

    int ignored = settle.ignored + params.list.ignored + params.get.ignored + params.set.ignored;
    Obj("done").i("failures", failures).i("ignored_replies", ignored).emit();
    return failures ? 2 : 0;
}

static std::vector<double> numbers(const std::string& csv) {
    std::vector<double> out;
    std::stringstream ss(csv);
    for (std::string item; std::getline(ss, item, ',');) out.push_back(std::strtod(item.c_str(), nullptr));
    return out;
}

int main(int argc, char** argv) {
    std::vector<std::string> a(argv, argv + argc);
    auto usage = [] {
        std::cerr << "usage: fastdds_peer scenario TIMEOUT HOIST D1,D2,... SETTLE_HOIST SETTLE_DRAG SETTLE_AZIMUTH\n"
                     "       fastdds_peer settle TIMEOUT HOIST DRAG AZIMUTH\n"
                     "       fastdds_peer list_parameters TIMEOUT\n"
                     "       fastdds_peer get_parameters TIMEOUT NAME\n"
                     "       fastdds_peer set_parameters TIMEOUT NAME double|string VALUE\n";
        return 64;
    };
    if (a.size() < 3) return usage();
    const char* env = std::getenv("ROS_DOMAIN_ID");
    int domain = env && *env ? std::atoi(env) : 0;
    double timeout = std::strtod(a[2].c_str(), nullptr);
    const std::string& mode = a[1];
    Dds dds(domain);
    int rc;
    if (mode == "scenario" && a.size() == 8) {
        rc = scenario(dds, timeout, std::strtod(a[3].c_str(), nullptr), numbers(a[4]),
                      std::strtod(a[5].c_str(), nullptr), std::strtod(a[6].c_str(), nullptr),
                      std::strtod(a[7].c_str(), nullptr));
    } else if (mode == "settle" && a.size() == 6) {
        SettleClient c(dds, NODE + "/settle");
        do_settle(c, std::strtod(a[3].c_str(), nullptr), std::strtod(a[4].c_str(), nullptr),
                  std::strtod(a[5].c_str(), nullptr), timeout);
        rc = failures ? 2 : 0;
    } else if (mode == "list_parameters" && a.size() == 3) {
        Params p(dds);
        do_list(p.list, timeout);
        rc = failures ? 2 : 0;
    } else if (mode == "get_parameters" && a.size() == 4) {
        Params p(dds);
        do_get(p.get, a[3], "now", timeout);
        rc = failures ? 2 : 0;
    } else if (mode == "set_parameters" && a.size() == 6) {
        Params p(dds);
        do_set(p.set, "given", a[3], a[4], a[5], timeout);
        rc = failures ? 2 : 0;
    } else {
        return usage();
    }
    dds.participant->delete_contained_entities();
    DomainParticipantFactory::get_instance()->delete_participant(dds.participant);
    return rc;
}
