//! [`MessageStamp`]: a message's own time stamp, where it has one: the recorder's publish time
//! (rosbag2 writes the send time; the stamp is what a replay or a plot wants).

use super::{
    Command, DiagnosticArray, EquilibriumState, Float64, Log, MarkerArray, PayloadEstimate,
    PoseStamped, SettleRequest, SettleResponse, TFMessage, TightLine, Time,
};

/// The stamp of a message, in ns since the epoch; `None` for a type without one, or for a zero
/// (unset) or negative stamp.
pub trait MessageStamp {
    /// The message's stamp (`header.stamp`, `Log.stamp`, the first transform's or marker's).
    fn stamp_ns(&self) -> Option<u64> {
        None
    }
}

fn positive(t: Time) -> Option<u64> {
    u64::try_from(t.to_nanos()).ok().filter(|t| *t > 0)
}

impl MessageStamp for Float64 {}
impl MessageStamp for SettleRequest {}

/// `MessageStamp` from `header.stamp`.
macro_rules! header_stamp {
    ($($t:ty),+) => {$(
        impl MessageStamp for $t {
            fn stamp_ns(&self) -> Option<u64> {
                positive(self.header.stamp)
            }
        }
    )+};
}

header_stamp!(
    Command,
    PoseStamped,
    EquilibriumState,
    DiagnosticArray,
    TightLine,
    PayloadEstimate
);

impl MessageStamp for Log {
    fn stamp_ns(&self) -> Option<u64> {
        positive(self.stamp)
    }
}

impl MessageStamp for TFMessage {
    fn stamp_ns(&self) -> Option<u64> {
        self.transforms
            .first()
            .and_then(|t| positive(t.header.stamp))
    }
}

impl MessageStamp for MarkerArray {
    fn stamp_ns(&self) -> Option<u64> {
        self.markers.first().and_then(|m| positive(m.header.stamp))
    }
}

impl MessageStamp for SettleResponse {
    fn stamp_ns(&self) -> Option<u64> {
        positive(self.state.header.stamp)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stamps_where_the_type_has_one() {
        assert_eq!(Float64 { data: 1.0 }.stamp_ns(), None);
        let mut log = Log::default();
        assert_eq!(log.stamp_ns(), None, "an unset stamp is no stamp");
        log.stamp = Time::from_nanos(1_797_087_480_123_456_789);
        assert_eq!(log.stamp_ns(), Some(1_797_087_480_123_456_789));
        let mut state = EquilibriumState::default();
        state.header.stamp = Time::from_nanos(5_000_000_001);
        assert_eq!(state.stamp_ns(), Some(5_000_000_001));
        assert_eq!(TFMessage::default().stamp_ns(), None);
    }
}
