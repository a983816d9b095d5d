//! The DDS context from the environment, read as rcl reads it: `ROS_DOMAIN_ID`,
//! `ROS_AUTOMATIC_DISCOVERY_RANGE`, the deprecated `ROS_LOCALHOST_ONLY`, and `ROS_STATIC_PEERS`.
//!
//! ros2-client's `Context::new()` is always domain 0 and reads no environment, so the node builds
//! its RustDDS participant here and hands it to `Context::from_domain_participant`.
//!
//! What each discovery range does to RustDDS 0.15 (its `DomainParticipantBuilder`):
//!
//! | range | RustDDS setting | effect |
//! |---|---|---|
//! | `SUBNET` (default), `SYSTEM_DEFAULT` | defaults | multicast SPDP on every multicast-capable interface, unicast locators of every IPv4 interface advertised, SPDP also sent to the localhost well-known ports |
//! | `LOCALHOST` | `with_only_networks([127.0.0.1])`, `same_host_loopback(true)` | multicast joined and sent only on `lo` (only if `lo` has the MULTICAST flag, as inside `.ci/netns-run`; a stock Linux `lo` has not, then discovery is by unicast SPDP to 127.0.0.1's well-known ports), only `127.0.0.1` locators advertised |
//! | `OFF` | `with_only_networks([])`, `same_host_loopback(false)` | no multicast socket, no locator advertised, no SPDP sent: the participant discovers no one and no one discovers it |
//!
//! What cannot be enforced: RustDDS binds its unicast receive sockets (and its unicast send
//! socket) to `0.0.0.0`, and `only_networks` is documented as "not a hard transport-level ACL".
//! Under `LOCALHOST` a remote peer that already knows our port numbers (ports are a function of
//! the domain id) can still unicast to our non-loopback addresses, and we would answer to the
//! locators it advertises. rmw implementations bind to loopback here; RustDDS 0.15 offers no such
//! knob. For a hard guarantee use a network namespace (`.ci/netns-run`) or a firewall.
//! `ROS_STATIC_PEERS` has no RustDDS equivalent; it is read and reported as ignored.

use std::net::{IpAddr, Ipv4Addr};

/// The largest domain id whose RTPS ports fit in 16 bits (7400 + 250·232 + 11 < 65536).
pub const DOMAIN_ID_MAX: u16 = 232;

/// `ROS_AUTOMATIC_DISCOVERY_RANGE`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DiscoveryRange {
    /// `OFF`: no automatic discovery.
    Off,
    /// `LOCALHOST`: peers on this host only (also `ROS_LOCALHOST_ONLY=1`).
    Localhost,
    /// `SUBNET`: the default, peers reachable by multicast.
    Subnet,
    /// `SYSTEM_DEFAULT`: the middleware's own default (RustDDS: same as `SUBNET`).
    SystemDefault,
}

/// A variable that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ContextError {
    /// `ROS_DOMAIN_ID` is not an integer in `0..=232`.
    #[error("ROS_DOMAIN_ID='{value}' is invalid: {reason} (valid: an integer 0..={max})", max = DOMAIN_ID_MAX)]
    BadDomainId {
        /// The variable's value.
        value: String,
        /// What is wrong.
        reason: String,
    },
    /// RustDDS could not create the participant (e.g. no free port).
    #[error("cannot create the DDS participant for domain {domain_id}: {reason}")]
    Participant {
        /// The domain id.
        domain_id: u16,
        /// RustDDS's or ros2-client's message.
        reason: String,
    },
}

/// What the environment asks of the DDS participant.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RosEnvironment {
    /// `ROS_DOMAIN_ID`, 0 when unset or empty.
    pub domain_id: u16,
    /// The discovery range in force (after `ROS_LOCALHOST_ONLY`).
    pub discovery_range: DiscoveryRange,
    /// `ROS_STATIC_PEERS`, split at `;` (ignored by RustDDS; see the module doc).
    pub static_peers: Vec<String>,
    /// Things rcl would warn about (deprecated or invalid values, ignored settings).
    pub warnings: Vec<String>,
}

impl RosEnvironment {
    /// Reads the process environment.
    pub fn from_env() -> Result<RosEnvironment, ContextError> {
        RosEnvironment::from_vars(|k| std::env::var(k).ok())
    }

    /// Reads the variables through `get` (for tests and for callers with their own map).
    pub fn from_vars(get: impl Fn(&str) -> Option<String>) -> Result<RosEnvironment, ContextError> {
        let mut warnings = Vec::new();
        let domain_id = match get("ROS_DOMAIN_ID") {
            None => 0,
            Some(v) if v.is_empty() => 0,
            Some(v) => parse_domain_id(&v)?,
        };
        let mut discovery_range = match get("ROS_AUTOMATIC_DISCOVERY_RANGE").as_deref() {
            None | Some("") => DiscoveryRange::Subnet,
            Some("OFF") => DiscoveryRange::Off,
            Some("LOCALHOST") => DiscoveryRange::Localhost,
            Some("SUBNET") => DiscoveryRange::Subnet,
            Some("SYSTEM_DEFAULT") => DiscoveryRange::SystemDefault,
            Some(other) => {
                // rcl: "Invalid value '%s' specified for '%s', assuming localhost only".
                warnings.push(format!(
                    "invalid value '{other}' for ROS_AUTOMATIC_DISCOVERY_RANGE (OFF, LOCALHOST, SUBNET, \
                     SYSTEM_DEFAULT), assuming localhost only"
                ));
                DiscoveryRange::Localhost
            }
        };
        let mut static_peers: Vec<String> = get("ROS_STATIC_PEERS")
            .unwrap_or_default()
            .split(';')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(str::to_owned)
            .collect();
        if get("ROS_LOCALHOST_ONLY").as_deref() == Some("1") {
            warnings.push(
                "ROS_LOCALHOST_ONLY is deprecated but still honored; use ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST \
                 (ROS_AUTOMATIC_DISCOVERY_RANGE and ROS_STATIC_PEERS are ignored while it is set)"
                    .to_owned(),
            );
            discovery_range = DiscoveryRange::Localhost;
            static_peers.clear();
        }
        if !static_peers.is_empty() {
            warnings.push(format!(
                "ROS_STATIC_PEERS={} is ignored: RustDDS has no static peer list",
                static_peers.join(";")
            ));
        }
        Ok(RosEnvironment {
            domain_id,
            discovery_range,
            static_peers,
            warnings,
        })
    }

    /// The RustDDS participant builder for this environment (see the module doc's table).
    pub fn participant_builder(&self) -> rustdds::DomainParticipantBuilder {
        let b = rustdds::DomainParticipantBuilder::new(self.domain_id);
        match self.discovery_range {
            DiscoveryRange::Subnet | DiscoveryRange::SystemDefault => b,
            DiscoveryRange::Localhost => b
                .with_only_networks([IpAddr::V4(Ipv4Addr::LOCALHOST)])
                .same_host_loopback(true),
            DiscoveryRange::Off => b
                .with_only_networks(Vec::<IpAddr>::new())
                .same_host_loopback(false),
        }
    }

    /// Creates the ros2-client context: builds the participant and wraps it.
    pub fn create_context(&self) -> Result<ros2_client::Context, ContextError> {
        let err = |reason: String| ContextError::Participant {
            domain_id: self.domain_id,
            reason,
        };
        let participant = self
            .participant_builder()
            .build()
            .map_err(|e| err(e.to_string()))?;
        ros2_client::Context::from_domain_participant(participant)
            .map_err(|e| err(format!("{e:?}")))
    }
}

fn parse_domain_id(v: &str) -> Result<u16, ContextError> {
    let bad = |reason: &str| ContextError::BadDomainId {
        value: v.into(),
        reason: reason.into(),
    };
    if !v.bytes().all(|b| b.is_ascii_digit()) {
        return Err(bad("not a non-negative decimal integer"));
    }
    let n: u64 = v.parse().map_err(|_| bad("too large"))?;
    if n > u64::from(DOMAIN_ID_MAX) {
        return Err(bad("out of range"));
    }
    Ok(n as u16)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env(pairs: &[(&str, &str)]) -> Result<RosEnvironment, ContextError> {
        let map: std::collections::HashMap<String, String> = pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        RosEnvironment::from_vars(|k| map.get(k).cloned())
    }

    #[test]
    fn domain_id() {
        assert_eq!(env(&[]).map(|e| e.domain_id).ok(), Some(0));
        assert_eq!(
            env(&[("ROS_DOMAIN_ID", "")]).map(|e| e.domain_id).ok(),
            Some(0)
        );
        assert_eq!(
            env(&[("ROS_DOMAIN_ID", "42")]).map(|e| e.domain_id).ok(),
            Some(42)
        );
        assert_eq!(
            env(&[("ROS_DOMAIN_ID", "232")]).map(|e| e.domain_id).ok(),
            Some(232)
        );
        for bad in ["233", "-1", "abc", "1.5", " 3", "99999999999999999999999"] {
            assert!(
                matches!(
                    env(&[("ROS_DOMAIN_ID", bad)]),
                    Err(ContextError::BadDomainId { .. })
                ),
                "{bad}"
            );
        }
    }

    #[test]
    fn discovery_range() {
        let r = |p: &[(&str, &str)]| env(p).map(|e| e.discovery_range).ok();
        assert_eq!(r(&[]), Some(DiscoveryRange::Subnet));
        assert_eq!(
            r(&[("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")]),
            Some(DiscoveryRange::Localhost)
        );
        assert_eq!(
            r(&[("ROS_AUTOMATIC_DISCOVERY_RANGE", "OFF")]),
            Some(DiscoveryRange::Off)
        );
        assert_eq!(
            r(&[("ROS_AUTOMATIC_DISCOVERY_RANGE", "SYSTEM_DEFAULT")]),
            Some(DiscoveryRange::SystemDefault)
        );
        assert_eq!(
            r(&[("ROS_AUTOMATIC_DISCOVERY_RANGE", "bogus")]),
            Some(DiscoveryRange::Localhost)
        );
        assert_eq!(
            r(&[
                ("ROS_AUTOMATIC_DISCOVERY_RANGE", "SUBNET"),
                ("ROS_LOCALHOST_ONLY", "1")
            ]),
            Some(DiscoveryRange::Localhost)
        );
        assert_eq!(
            r(&[("ROS_LOCALHOST_ONLY", "0")]),
            Some(DiscoveryRange::Subnet)
        );
    }
}
