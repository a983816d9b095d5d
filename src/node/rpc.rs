//! ROS 2 services that answer every client layout at once: rmw_fastrtps' (the default of Humble
//! and Jazzy), rmw_cyclonedds' and the DDS-RPC "basic" one, decided per request and answered in
//! the layout it came in. No flag is needed; `service_mapping` only says how a request that fits
//! several layouts is read.
//!
//! The three layouts of one request (after the 4-byte encapsulation header):
//! - **enhanced** (rmw_fastrtps): the bare request; the client's reply reader travels as the
//!   inline `related_sample_identity`, and the reply carries the request's identity there;
//! - **cyclone** (rmw_cyclonedds): a 16-byte header `{u64 client guid, i64 sequence}` before the
//!   request, echoed before the reply;
//! - **basic** (DDS-RPC 1.0 §7.5.1.1.1): `{SampleIdentity request_id; string instance_name}`
//!   before the request; the reply starts with `{SampleIdentity related_request_id; u32 code}`.
//!
//! ros2-client's `Server` fixes one layout per server. So the server here is ros2-client's in its
//! enhanced mapping (which writes no header, and puts the request's identity inline in every
//! reply) over *raw* payloads: [`RawPayload`] carries the bytes through unchanged, and this
//! module decodes and encodes the layouts itself. Staying on ros2-client's server keeps the
//! service's reader and writer in the node's `ros_discovery_info` and its QoS handling.
//!
//! A request is read in the layout its bytes fit exactly (a CDR decode that uses the whole
//! payload, bar at most 3 bytes of zero padding). When several fit, the inline identity decides:
//! rmw_fastrtps names a *reader* there (its reply reader), which no other layout does.

use std::marker::PhantomData;

use futures::{Stream, StreamExt};
use ros2_client::{Message, RmwRequestId, Server, ServiceMapping};
use rustdds::serialization::{deserialize_from_cdr_with_rep_id, to_writer_with_rep_id};
use rustdds::RepresentationIdentifier;
use serde::de::{DeserializeOwned, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A service payload as it is on the wire (after the encapsulation header), unparsed.
///
/// Its serde forms read and write the bytes one octet at a time, which CDR stores as they are:
/// reading stops at the end of the payload (the CDR reader's end-of-input error ends the loop).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct RawPayload(pub Vec<u8>);

impl Message for RawPayload {}

impl Serialize for RawPayload {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeTuple;
        let mut t = s.serialize_tuple(self.0.len())?;
        for b in &self.0 {
            t.serialize_element(b)?;
        }
        t.end()
    }
}

impl<'de> Deserialize<'de> for RawPayload {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<RawPayload, D::Error> {
        struct Octets;
        impl<'de> Visitor<'de> for Octets {
            type Value = RawPayload;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("the octets of a service payload")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<RawPayload, A::Error> {
                let mut bytes = Vec::with_capacity(64);
                while let Ok(Some(b)) = seq.next_element::<u8>() {
                    bytes.push(b);
                }
                Ok(RawPayload(bytes))
            }
        }
        d.deserialize_tuple(usize::MAX, Octets)
    }
}

/// A request layout (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// rmw_fastrtps: no header, identities inline.
    Enhanced,
    /// rmw_cyclonedds: a 16-byte header.
    Cyclone,
    /// DDS-RPC basic: a `RequestHeader` / `ReplyHeader`.
    Basic,
}

impl Layout {
    /// The name used in logs and in the `service_mapping` parameter.
    pub fn as_str(self) -> &'static str {
        match self {
            Layout::Enhanced => "enhanced",
            Layout::Cyclone => "cyclone",
            Layout::Basic => "basic",
        }
    }
}

/// One request as received: who asked, in which layout, and the header its reply must echo.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Call {
    /// ros2-client's identity of the request (the inline one, else the sample's own).
    pub id: RmwRequestId,
    /// The layout the request came in.
    pub layout: Layout,
    header: ReplyHeader,
}

impl Call {
    /// The client's sequence number for this request (the Cyclone header's for that layout).
    pub fn sequence_number(&self) -> i64 {
        match &self.header {
            ReplyHeader::Cyclone(h) => {
                let mut seq = [0u8; 8];
                seq.copy_from_slice(&h[8..]);
                i64::from_le_bytes(seq)
            }
            _ => self.id.sequence_number,
        }
    }

    /// The client's 16-byte id, as the server's rmw reports it in a request header:
    /// rmw_cyclonedds the header's 8-byte client id then zeros, otherwise the GUID that names
    /// the client.
    pub fn client_gid(&self) -> [u8; 16] {
        match &self.header {
            ReplyHeader::Cyclone(h) => {
                let mut gid = [0u8; 16];
                gid[..8].copy_from_slice(&h[..8]);
                gid
            }
            _ => self.id.writer_gid.to_bytes16(),
        }
    }
}

/// What a reply starts with, by layout.
#[derive(Debug, Clone, PartialEq, Eq)]
enum ReplyHeader {
    None,
    Cyclone([u8; 16]),
    /// The request's `SampleIdentity` (GUID, then sequence number high and low).
    Basic([u8; 24]),
}

/// A request that fits no layout.
#[derive(Debug, thiserror::Error)]
#[error("a request of {len} bytes fits none of the enhanced, cyclone and basic layouts of {type_name}: {reason}")]
pub struct DecodeError {
    /// Payload length, bytes.
    pub len: usize,
    /// The request type.
    pub type_name: &'static str,
    /// The enhanced layout's decode error (the one most clients use).
    pub reason: String,
}

/// Whether `consumed` of `len` bytes is the whole payload (bar CDR's 4-byte end padding).
fn whole(payload: &[u8], consumed: usize) -> bool {
    consumed <= payload.len()
        && payload.len() - consumed < 4
        && payload[consumed..].iter().all(|&b| b == 0)
}

fn decode_exact<T: DeserializeOwned>(payload: &[u8]) -> Result<T, String> {
    let (value, consumed) =
        deserialize_from_cdr_with_rep_id::<T>(payload, RepresentationIdentifier::CDR_LE)
            .map_err(|e| e.to_string())?;
    if whole(payload, consumed) {
        Ok(value)
    } else {
        Err(format!(
            "{} bytes left over",
            payload.len().saturating_sub(consumed)
        ))
    }
}

/// Reads `payload` in the layout it fits; `inline_reader` says whether the request's inline
/// identity names a reader (rmw_fastrtps), `prefer` which layout wins when several fit.
pub fn decode<Req: DeserializeOwned>(
    payload: &[u8],
    inline_reader: bool,
    prefer: Layout,
) -> Result<(Layout, Req), DecodeError> {
    read_request(payload, inline_reader, prefer).map(|(layout, req, _)| (layout, req))
}

/// As [`decode`], with the header the reply must echo.
fn read_request<Req: DeserializeOwned>(
    payload: &[u8],
    inline_reader: bool,
    prefer: Layout,
) -> Result<(Layout, Req, ReplyHeader), DecodeError> {
    let enhanced = decode_exact::<Req>(payload);
    let mut fits: Vec<(Layout, Req, ReplyHeader)> = Vec::with_capacity(3);
    let reason = match enhanced {
        Ok(r) => {
            fits.push((Layout::Enhanced, r, ReplyHeader::None));
            String::new()
        }
        Err(e) => e,
    };
    if let Ok((h, r)) = decode_exact::<([u8; 16], Req)>(payload) {
        fits.push((Layout::Cyclone, r, ReplyHeader::Cyclone(h)));
    }
    if let Ok((h, _name, r)) = decode_exact::<([u8; 24], String, Req)>(payload) {
        fits.push((Layout::Basic, r, ReplyHeader::Basic(h)));
    }
    let chosen = if inline_reader {
        Layout::Enhanced
    } else {
        prefer
    };
    let pick = fits.iter().position(|(l, _, _)| *l == chosen).unwrap_or(0);
    if fits.is_empty() {
        return Err(DecodeError {
            len: payload.len(),
            type_name: std::any::type_name::<Req>(),
            reason,
        });
    }
    Ok(fits.swap_remove(pick))
}

/// The request `payload` sent as `id`, and what its reply needs.
fn decode_call<Req: DeserializeOwned + 'static>(
    id: RmwRequestId,
    payload: &[u8],
    prefer: Layout,
) -> Result<(Call, Req), DecodeError> {
    let inline_reader = rustdds::GUID::from(id.writer_gid)
        .entity_id
        .entity_kind
        .is_reader();
    let (layout, req, header) = read_request::<Req>(payload, inline_reader, prefer)?;
    Ok((Call { id, layout, header }, req))
}

/// The reply to `call`, laid out as its request was.
pub fn encode<Resp: Serialize>(call: &Call, resp: &Resp) -> Result<Vec<u8>, String> {
    let mut out = Vec::with_capacity(256);
    let le = RepresentationIdentifier::CDR_LE;
    let r = match &call.header {
        ReplyHeader::None => to_writer_with_rep_id(&mut out, resp, le),
        ReplyHeader::Cyclone(h) => to_writer_with_rep_id(&mut out, &(h, resp), le),
        // remote_exception_code 0: REMOTE_EX_OK.
        ReplyHeader::Basic(h) => to_writer_with_rep_id(&mut out, &(h, 0u32, resp), le),
    };
    r.map_err(|e| e.to_string())?;
    Ok(out)
}

/// Why a request could not be taken or a reply not sent.
#[derive(Debug, thiserror::Error)]
pub enum RpcError {
    /// DDS could not deliver the sample.
    #[error("{0}")]
    Read(String),
    /// The payload fits no layout.
    #[error(transparent)]
    Decode(#[from] DecodeError),
    /// The reply could not be encoded or written.
    #[error("cannot send the reply: {0}")]
    Write(String),
}

/// A service server for requests `Req` and replies `Resp` in every layout.
pub struct RpcServer<Req, Resp> {
    server: Server<RawPayload, RawPayload>,
    prefer: Layout,
    types: PhantomData<fn(Req) -> Resp>,
}

impl<Req, Resp> RpcServer<Req, Resp>
where
    Req: DeserializeOwned + 'static,
    Resp: Serialize,
{
    /// Creates the server `name` (a ros2-client name) of type `type_name` on `node`.
    pub fn create(
        node: &mut ros2_client::Node,
        name: &ros2_client::Name,
        type_name: &ros2_client::ServiceTypeName,
        qos: ros2_client::QosProfile,
        prefer: Layout,
    ) -> Result<RpcServer<Req, Resp>, ros2_client::CreateError> {
        let server = node.create_server::<RawPayload, RawPayload>(
            ServiceMapping::Enhanced,
            name,
            type_name,
            qos.clone(),
            qos,
        )?;
        Ok(RpcServer {
            server,
            prefer,
            types: PhantomData,
        })
    }

    /// Every request, decoded, as it arrives (never ends).
    pub fn requests(&self) -> impl Stream<Item = Result<(Call, Req), RpcError>> + '_ {
        self.server.receive_request_stream().map(move |r| {
            let (id, raw) = r.map_err(|e| RpcError::Read(format!("{e:?}")))?;
            Ok(decode_call::<Req>(id, &raw.0, self.prefer)?)
        })
    }

    /// Sends `resp` to `call`'s client, in its layout.
    pub async fn reply(&self, call: &Call, resp: &Resp) -> Result<(), RpcError> {
        let bytes = encode(call, resp).map_err(RpcError::Write)?;
        self.server
            .async_send_response(call.id, RawPayload(bytes))
            .await
            .map_err(|e| RpcError::Write(format!("{e:?}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    struct Lengths {
        hoist: f64,
        drag: f64,
        azimuth: f64,
    }

    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    struct List {
        prefixes: Vec<String>,
        depth: u64,
    }

    fn cdr<T: Serialize>(v: &T) -> Vec<u8> {
        let mut out = Vec::new();
        to_writer_with_rep_id(&mut out, v, RepresentationIdentifier::CDR_LE).expect("cdr");
        out
    }

    const HDR: [u8; 16] = [1, 2, 3, 4, 5, 6, 7, 8, 42, 0, 0, 0, 0, 0, 0, 0];
    const SID: [u8; 24] = [9; 24];

    fn settle() -> Lengths {
        Lengths {
            hoist: 8.001,
            drag: 4.45,
            azimuth: 0.1,
        }
    }

    #[test]
    fn raw_payload_round_trips_through_cdr() {
        let bytes = cdr(&settle());
        let (raw, used) = deserialize_from_cdr_with_rep_id::<RawPayload>(
            &bytes,
            RepresentationIdentifier::CDR_LE,
        )
        .expect("raw");
        assert_eq!(raw.0, bytes);
        assert_eq!(used, bytes.len());
        assert_eq!(cdr(&raw), bytes);
    }

    #[test]
    fn each_layout_is_recognised() {
        let enhanced = cdr(&settle());
        let cyclone = cdr(&(HDR, settle()));
        let basic = cdr(&(SID, String::new(), settle()));
        for prefer in [Layout::Enhanced, Layout::Cyclone, Layout::Basic] {
            let got = |p: &[u8]| decode::<Lengths>(p, false, prefer).ok();
            assert_eq!(got(&enhanced), Some((Layout::Enhanced, settle())));
            assert_eq!(got(&cyclone), Some((Layout::Cyclone, settle())));
            assert_eq!(got(&basic), Some((Layout::Basic, settle())));
        }
        // Strings and sequences: the lengths decide.
        let list = List {
            prefixes: vec!["settle".into(), "initial".into()],
            depth: 0,
        };
        for (payload, layout) in [
            (cdr(&list), Layout::Enhanced),
            (cdr(&(HDR, list.clone())), Layout::Cyclone),
            (cdr(&(SID, "x".to_owned(), list.clone())), Layout::Basic),
        ] {
            assert_eq!(
                decode::<List>(&payload, false, Layout::Cyclone).ok(),
                Some((layout, list.clone()))
            );
        }
    }

    #[test]
    fn zero_padding_is_allowed_and_garbage_is_refused() {
        let mut padded = cdr(&List {
            prefixes: vec!["a".into()],
            depth: 1,
        });
        padded.extend([0, 0]);
        assert!(decode::<List>(&padded, false, Layout::Cyclone).is_ok());
        let e = decode::<Lengths>(&[1, 2, 3], false, Layout::Cyclone).err();
        assert!(e.is_some_and(|e| e.to_string().contains("3 bytes")));
        let mut long = cdr(&settle());
        long.extend([7; 8]);
        assert!(decode::<Lengths>(&long, false, Layout::Enhanced).is_err());
    }

    #[test]
    fn an_inline_reader_decides_a_tie() {
        #[derive(Debug, PartialEq, Serialize, Deserialize)]
        struct Octets(Vec<u8>);
        // Bare: 13 octets and 3 bytes of padding; after a cyclone header: no octets.
        let mut tie = vec![13, 0, 0, 0];
        tie.extend([0; 16]);
        let layout = |inline_reader, prefer| {
            decode::<Octets>(&tie, inline_reader, prefer)
                .map(|(l, _)| l)
                .ok()
        };
        assert_eq!(layout(true, Layout::Cyclone), Some(Layout::Enhanced));
        assert_eq!(layout(false, Layout::Cyclone), Some(Layout::Cyclone));
        assert_eq!(layout(false, Layout::Enhanced), Some(Layout::Enhanced));
    }

    #[test]
    fn replies_echo_their_request_header() {
        let id = RmwRequestId::default();
        let answer = 2.5f64;
        let call = |payload: Vec<u8>| {
            decode_call::<Lengths>(id, &payload, Layout::Enhanced)
                .map(|(c, _)| c)
                .expect("decodes")
        };
        let enhanced = call(cdr(&settle()));
        assert_eq!(encode(&enhanced, &answer).ok(), Some(cdr(&answer)));
        let cyclone = call(cdr(&(HDR, settle())));
        assert_eq!(encode(&cyclone, &answer).ok(), Some(cdr(&(HDR, answer))));
        assert_eq!(cyclone.sequence_number(), 42);
        let basic = call(cdr(&(SID, String::new(), settle())));
        assert_eq!(
            encode(&basic, &answer).ok(),
            Some(cdr(&(SID, 0u32, answer)))
        );
    }
}
