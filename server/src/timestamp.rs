//! Timestamps as stored and served: ISO 8601 in UTC with milliseconds, which sort as text.

use time::macros::format_description;
use time::OffsetDateTime;

/// The current time, e.g. `2026-12-12T17:03:04.123Z`.
pub fn now() -> String {
    format(OffsetDateTime::now_utc())
}

/// A time as stored: ISO 8601 in UTC with milliseconds (also for imported timestamps).
pub fn format(t: OffsetDateTime) -> String {
    let f = format_description!("[year]-[month]-[day]T[hour]:[minute]:[second].[subsecond digits:3]Z");
    t.to_offset(time::UtcOffset::UTC)
        .format(&f)
        .expect("a UTC date always formats")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_as_iso_8601_utc_with_milliseconds() {
        let t = time::macros::datetime!(2026-12-12 17:03:04.123456 +01:00);
        assert_eq!(format(t), "2026-12-12T16:03:04.123Z");
    }
}
