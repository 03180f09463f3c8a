//! Samples written before the node started, which the node must not act on.
//!
//! RustDDS's reliable volatile readers ask a matched writer for everything it still holds
//! (its first HEARTBEAT advertises its history and the reader NACKs the lot), and Cyclone
//! DDS's writers send it. Cyclone's and Fast DDS's own volatile readers skip what a writer
//! held before their first HEARTBEAT from it; RustDDS 0.14 neither does that nor exposes
//! the HEARTBEAT to the application. So a node started while a client is alive would
//! otherwise answer the requests still in that client's writer history (rmw's keep last
//! 10) and take RViz's last `/initialpose` samples (keep last 5).
//!
//! The check here is by the sample's source timestamp (the writer's clock, sent in every
//! DATA's INFO_TS by Cyclone and Fast DDS) against the node's start (this host's clock):
//! exact on one host; across hosts a sample written within the clocks' offset of the
//! node's start can be misjudged (see docs/ros2.md).

use std::time::{SystemTime, UNIX_EPOCH};

/// The instant the node started, in nanoseconds since the Unix epoch (system clock).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Since {
    start_ns: i64,
}

/// What [`Since::check`] says of a sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Age {
    /// Written at or after the node's start.
    Fresh,
    /// Without a source timestamp: taken as fresh (nothing to tell by).
    Unknown,
    /// Written this many nanoseconds before the node's start.
    Stale {
        /// How long before the start, nanoseconds (at least 1).
        before_ns: i64,
    },
}

impl Since {
    /// The node's start: now.
    pub fn now() -> Since {
        let ns = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map(|d| i64::try_from(d.as_nanos()).unwrap_or(i64::MAX))
            .unwrap_or(0);
        Since { start_ns: ns }
    }

    /// A start at `start_ns` nanoseconds since the Unix epoch.
    pub fn at(start_ns: i64) -> Since {
        Since { start_ns }
    }

    /// The start, nanoseconds since the Unix epoch.
    pub fn start_ns(&self) -> i64 {
        self.start_ns
    }

    /// Whether a sample written at `source_ns` (nanoseconds since the Unix epoch, the
    /// writer's clock; `None`: the sample had no source timestamp) was written before
    /// the start.
    pub fn check(&self, source_ns: Option<i64>) -> Age {
        match source_ns {
            None => Age::Unknown,
            Some(t) if t < self.start_ns => Age::Stale {
                before_ns: self.start_ns.saturating_sub(t),
            },
            Some(_) => Age::Fresh,
        }
    }
}

impl Age {
    /// Whether the sample may be acted on.
    pub fn is_usable(&self) -> bool {
        !matches!(self, Age::Stale { .. })
    }

    /// The message a stale request gets (`None` when usable).
    pub fn refusal(&self, what: &str) -> Option<String> {
        match self {
            Age::Stale { before_ns } => Some(format!(
                "{what} written {:.3} s before this node started (by the writer's clock): not acted on \
                 (a writer's history reaching a restarted node; send it again; if the writer's host \
                 clock is behind this host's, synchronise the clocks)",
                *before_ns as f64 * 1e-9
            )),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn before_the_start_is_stale_by_the_difference() {
        let s = Since::at(1_000_000_000_000);
        assert_eq!(
            s.check(Some(999_000_000_000)),
            Age::Stale {
                before_ns: 1_000_000_000
            }
        );
        assert_eq!(s.check(Some(999_999_999_999)), Age::Stale { before_ns: 1 });
        assert!(!s.check(Some(0)).is_usable());
    }

    #[test]
    fn at_or_after_the_start_is_fresh_and_no_timestamp_is_unknown() {
        let s = Since::at(1_000_000_000_000);
        assert_eq!(s.check(Some(1_000_000_000_000)), Age::Fresh);
        assert_eq!(s.check(Some(1_000_000_000_001)), Age::Fresh);
        assert_eq!(s.check(Some(i64::MAX)), Age::Fresh);
        assert_eq!(s.check(None), Age::Unknown);
        assert!(s.check(None).is_usable());
        assert_eq!(s.check(None).refusal("a request"), None);
    }

    #[test]
    fn the_refusal_says_how_old() {
        let s = Since::at(10_000_000_000);
        let m = s.check(Some(7_500_000_000)).refusal("a request").unwrap();
        assert!(
            m.starts_with("a request written 2.500 s before this node started"),
            "{m}"
        );
    }
}
