//! The type each publisher of a command topic announced in discovery. RustDDS matches a reader
//! with every writer of the topic's name whatever type it announces, so without this check a
//! `std_msgs/msg/String` publisher on a `std_msgs/msg/Float64` topic has its bytes read as a
//! number. Fast DDS and Cyclone DDS do not match such a pair at all; here its samples are
//! refused as malformed, the announced type named.

use std::collections::HashMap;

use ros2_client::Gid;

/// Most publishers remembered per topic; past it the memory starts again (a bound on a
/// long-running node that sees many short-lived publishers).
const MAX_KNOWN: usize = 1024;

/// The announced types of one topic's publishers, by GID, looked up in the participant's
/// discovery data the first time each sends.
pub struct WriterTypes {
    participant: rustdds::DomainParticipant,
    /// The type this topic carries, DDS form (`std_msgs::msg::dds_::Float64_`).
    expected: String,
    known: HashMap<Gid, String>,
}

impl WriterTypes {
    pub fn new(participant: rustdds::DomainParticipant, expected: String) -> WriterTypes {
        WriterTypes {
            participant,
            expected,
            known: HashMap::new(),
        }
    }

    /// The type `publisher` announced, if it differs from the topic's; `None` if it is the
    /// same or not (yet) in discovery.
    pub fn mismatch(&mut self, publisher: Gid) -> Option<String> {
        if !self.known.contains_key(&publisher) {
            let guid = rustdds::GUID::from(publisher);
            let found = self
                .participant
                .discovered_writers()
                .into_iter()
                .find(|w| w.writer_proxy.remote_writer_guid == guid)?;
            if self.known.len() >= MAX_KNOWN {
                self.known.clear();
            }
            self.known
                .insert(publisher, found.publication_topic_data.type_name);
        }
        self.known
            .get(&publisher)
            .filter(|t| **t != self.expected)
            .cloned()
    }

    /// Why a sample of a publisher announcing `found` is not read.
    pub fn reason(&self, found: &str) -> String {
        format!(
            "its publisher announced the type `{found}`, and this topic carries `{}`: a \
             publisher of another type is not read (fix the publisher's type)",
            self.expected
        )
    }
}
