//! Bag file names from the recording's start time, and UTC calendar formatting.

use std::path::{Path, PathBuf};

/// A UTC calendar time, to the nanosecond.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UtcTime {
    /// Year, e.g. 2026.
    pub year: i64,
    /// Month, 1 ..= 12.
    pub month: u32,
    /// Day of the month, 1 ..= 31.
    pub day: u32,
    /// Hour, 0 ..= 23.
    pub hour: u32,
    /// Minute, 0 ..= 59.
    pub minute: u32,
    /// Second, 0 ..= 59 (no leap seconds: Unix time has none).
    pub second: u32,
    /// Nanoseconds within the second.
    pub nanosecond: u32,
}

impl UtcTime {
    /// The UTC calendar time of `unix_time_ns` nanoseconds since 1970-01-01T00:00:00Z.
    pub fn from_unix_ns(unix_time_ns: u64) -> Self {
        let secs = unix_time_ns / 1_000_000_000;
        let nanosecond = (unix_time_ns % 1_000_000_000) as u32;
        let days = (secs / 86_400) as i64;
        let rem = secs % 86_400;
        let (year, month, day) = civil_from_days(days);
        UtcTime {
            year,
            month,
            day,
            hour: (rem / 3600) as u32,
            minute: (rem % 3600 / 60) as u32,
            second: (rem % 60) as u32,
            nanosecond,
        }
    }

    /// Compact ISO 8601 basic format, e.g. `20261212T145800Z` (second resolution).
    pub fn compact(&self) -> String {
        format!(
            "{:04}{:02}{:02}T{:02}{:02}{:02}Z",
            self.year, self.month, self.day, self.hour, self.minute, self.second
        )
    }

    /// Like `ros2 bag info`, in UTC: `Dec 12 2026 14:58:00.123456789`.
    pub fn human(&self) -> String {
        const MONTHS: [&str; 12] = [
            "Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec",
        ];
        let month = MONTHS
            .get((self.month as usize).wrapping_sub(1))
            .copied()
            .unwrap_or("???");
        format!(
            "{month} {:02} {:04} {:02}:{:02}:{:02}.{:09}",
            self.day, self.year, self.hour, self.minute, self.second, self.nanosecond
        )
    }
}

/// Days since 1970-01-01 to (year, month, day) in the proleptic Gregorian calendar
/// (H. Hinnant's `civil_from_days`).
fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let month = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let year = yoe + era * 400 + i64::from(month <= 2);
    (year, month, day)
}

/// The stem shared by every file of one run: `{prefix}_{start}`, e.g.
/// `dragline_20261212T145800Z`.
pub fn run_stem(prefix: &str, start_unix_ns: u64) -> String {
    format!(
        "{prefix}_{}",
        UtcTime::from_unix_ns(start_unix_ns).compact()
    )
}

/// The path of file number `index` (0, 1, ... as files roll over) of a run:
/// `{directory}/{stem}_{index}.mcap`.
pub fn bag_file_path(directory: &Path, stem: &str, index: u32) -> PathBuf {
    directory.join(format!("{stem}_{index}.mcap"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unix_epoch_and_a_known_date() {
        assert_eq!(UtcTime::from_unix_ns(0).compact(), "19700101T000000Z");
        // 2026-12-12T14:58:00Z = 1_797_087_480 s.
        let t = UtcTime::from_unix_ns(1_797_087_480_123_456_789);
        assert_eq!(t.compact(), "20261212T145800Z");
        assert_eq!(t.human(), "Dec 12 2026 14:58:00.123456789");
    }

    #[test]
    fn leap_day() {
        // 2024-02-29T23:59:59Z = 1_709_251_199 s.
        assert_eq!(
            UtcTime::from_unix_ns(1_709_251_199_000_000_000).compact(),
            "20240229T235959Z"
        );
    }

    #[test]
    fn file_names_carry_the_run_stem_and_index() {
        let stem = run_stem("dragline", 1_797_087_480_000_000_000);
        assert_eq!(
            bag_file_path(Path::new("bags"), &stem, 3),
            PathBuf::from("bags/dragline_20261212T145800Z_3.mcap")
        );
    }
}
