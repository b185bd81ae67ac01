//! The file format of the original site's CSV export (`GET /result.csv`, docs/original.md P4.1), and the
//! syntax of its fields. Pure: bytes in, rows (or why a row is unusable) out; no database.
//!
//! The export's quirks (datasets/swarmcontrol-2013/README.md and docs/legacy-import.md):
//! * lines end in a bare CR; the `csv` crate's default terminator takes CR, LF and CRLF, but
//!   it counts lines by LF only, so physical line numbers are computed here from byte offsets;
//! * the header names six columns and ends in a comma, while every row carries a seventh
//!   value, the user agent (quoted when it holds commas, empty in early rows): the header is
//!   checked by hand and rows are read as plain records of seven fields.

use std::fmt;

use sha2::{Digest, Sha256};
use time::macros::format_description;
use time::{OffsetDateTime, PrimitiveDateTime};

use super::{RejectKind, Rejection};

/// The header's column names, in order (then one empty name, from the trailing comma).
pub const HEADER: [&str; 6] = ["Task", "Mode", "Participant", "Run time", "Created at", "Robot count"];

/// Values in each row: the six named columns and the unnamed user agent.
pub const FIELDS: usize = 7;

/// One data row, its fields as read (unquoted, otherwise untouched).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LegacyRow {
    /// Physical line of the file the row starts on (1 = the header).
    pub line: u64,
    pub task: String,
    pub mode: String,
    pub participant: String,
    pub run_time: String,
    pub created_at: String,
    pub robot_count: String,
    pub user_agent: String,
}

impl LegacyRow {
    /// The seven fields in file order.
    pub fn fields(&self) -> [&str; FIELDS] {
        [
            &self.task,
            &self.mode,
            &self.participant,
            &self.run_time,
            &self.created_at,
            &self.robot_count,
            &self.user_agent,
        ]
    }

    /// SHA-256 (lower-case hex) of the fields as read, each encoded as a netstring
    /// (`<byte length>:<bytes>,`), so no two different rows share an encoding. The line is
    /// not part of it: the same row in another export has the same hash.
    pub fn row_hash(&self) -> String {
        let mut hasher = Sha256::new();
        for field in self.fields() {
            hasher.update(field.len().to_string().as_bytes());
            hasher.update(b":");
            hasher.update(field.as_bytes());
            hasher.update(b",");
        }
        hasher.finalize().iter().map(|b| format!("{b:02x}")).collect()
    }
}

/// Why a file is not an export of this kind at all (nothing is imported from it).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FormatError {
    Empty,
    Header { found: Vec<String> },
    Csv(String),
}

impl fmt::Display for FormatError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let expected = format!("{},", HEADER.join(","));
        match self {
            Self::Empty => write!(f, "the file is empty; expected a header line {expected:?}"),
            Self::Header { found } => write!(
                f,
                "not a SwarmControl.net results export: the first line is {:?}, expected {expected:?}",
                found.join(",")
            ),
            Self::Csv(e) => write!(f, "cannot read the file as CSV: {e}"),
        }
    }
}

impl std::error::Error for FormatError {}

/// A data row's line and the row, or why it is unusable.
pub type ParsedRow = (u64, Result<LegacyRow, Rejection>);

/// The data rows of an export, each with its line: a [`LegacyRow`] or the reason it cannot be
/// one (wrong number of values, not UTF-8). Fails only if the file is not such an export
/// (header check) or not CSV at all.
pub fn parse(bytes: &[u8]) -> Result<Vec<ParsedRow>, FormatError> {
    let lines = LineIndex::new(bytes);
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(bytes);
    let mut record = csv::ByteRecord::new();

    if !reader
        .read_byte_record(&mut record)
        .map_err(|e| FormatError::Csv(e.to_string()))?
    {
        return Err(FormatError::Empty);
    }
    check_header(&record)?;

    let mut rows = Vec::new();
    while reader
        .read_byte_record(&mut record)
        .map_err(|e| FormatError::Csv(e.to_string()))?
    {
        // The reader's position may point at the end of the previous line (the LF of a CRLF,
        // blank lines it skipped): the row starts at its first byte that ends no line.
        let mut start = record.position().map_or(0, |p| p.byte()) as usize;
        while matches!(bytes.get(start), Some(b'\r' | b'\n')) {
            start += 1;
        }
        let line = lines.line_of(start);
        rows.push((line, row(&record, line)));
    }
    Ok(rows)
}

fn check_header(record: &csv::ByteRecord) -> Result<(), FormatError> {
    let found: Vec<String> = record.iter().map(|f| String::from_utf8_lossy(f).into_owned()).collect();
    let names_match = found.len() >= HEADER.len() && found.iter().zip(HEADER).all(|(f, h)| f == h);
    // The original's header ends in a comma (an empty seventh name); accept it with or without.
    let rest_empty = found.iter().skip(HEADER.len()).all(|f| f.is_empty()) && found.len() <= FIELDS;
    if names_match && rest_empty {
        Ok(())
    } else {
        Err(FormatError::Header { found })
    }
}

fn row(record: &csv::ByteRecord, line: u64) -> Result<LegacyRow, Rejection> {
    if record.len() != FIELDS {
        return Err(Rejection::new(
            RejectKind::FieldCount,
            format!("{} values, expected {FIELDS}", record.len()),
        ));
    }
    let mut fields = Vec::with_capacity(FIELDS);
    for (i, raw) in record.iter().enumerate() {
        match String::from_utf8(raw.to_vec()) {
            Ok(s) => fields.push(s),
            Err(_) => {
                let name = HEADER.get(i).copied().unwrap_or("user agent");
                return Err(Rejection::new(RejectKind::NotUtf8, format!("{name} is not UTF-8")));
            }
        }
    }
    let [task, mode, participant, run_time, created_at, robot_count, user_agent]: [String; FIELDS] =
        fields.try_into().expect("exactly FIELDS fields");
    Ok(LegacyRow {
        line,
        task,
        mode,
        participant,
        run_time,
        created_at,
        robot_count,
        user_agent,
    })
}

/// Physical line numbers from byte offsets, a line ending in CR, LF or CRLF.
struct LineIndex {
    /// Byte offset where each line after the first starts.
    starts: Vec<usize>,
}

impl LineIndex {
    fn new(bytes: &[u8]) -> Self {
        let mut starts = Vec::new();
        let mut i = 0;
        while i < bytes.len() {
            match bytes[i] {
                b'\r' if bytes.get(i + 1) == Some(&b'\n') => {
                    starts.push(i + 2);
                    i += 2;
                    continue;
                }
                b'\r' | b'\n' => starts.push(i + 1),
                _ => {}
            }
            i += 1;
        }
        Self { starts }
    }

    /// The line (from 1) holding byte `offset`.
    fn line_of(&self, offset: usize) -> u64 {
        self.starts.partition_point(|&s| s <= offset) as u64 + 1
    }
}

/// A non-negative decimal written as digits with an optional fraction (`12`, `243.906`):
/// the digits as one integer and the number of fraction digits. Nothing else is accepted
/// (no sign, exponent, spaces, `inf` or `NaN`), and at most 30 digits, so the arithmetic on
/// it below is exact.
pub fn decimal(s: &str) -> Option<(u128, u32)> {
    let (whole, fraction) = match s.split_once('.') {
        Some((w, f)) => (w, f),
        None => (s, ""),
    };
    let all_digits = |p: &str| p.bytes().all(|b| b.is_ascii_digit());
    if whole.is_empty() || !all_digits(whole) || !all_digits(fraction) || (s.contains('.') && fraction.is_empty()) {
        return None;
    }
    if whole.len() + fraction.len() > 30 {
        return None;
    }
    let digits: u128 = format!("{whole}{fraction}").parse().ok()?;
    Some((digits, fraction.len() as u32))
}

/// `Run time` (seconds, decimal) in ticks at 60 Hz, rounded half up, computed exactly.
pub fn run_time_ticks(s: &str) -> Option<i64> {
    let (digits, scale) = decimal(s)?;
    let unit = 10u128.pow(scale);
    let ticks = (digits * 60 + unit / 2) / unit;
    i64::try_from(ticks).ok()
}

/// `Created at`, e.g. `2013-08-07 19:21:22 UTC`.
pub fn created_at(s: &str) -> Option<OffsetDateTime> {
    let f = format_description!("[year]-[month]-[day] [hour]:[minute]:[second] UTC");
    PrimitiveDateTime::parse(s, &f).ok().map(PrimitiveDateTime::assume_utc)
}

/// A whole number written as plain digits (`Robot count`).
pub fn count(s: &str) -> Option<u32> {
    if s.is_empty() || !s.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    s.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = "Task,Mode,Participant,Run time,Created at,Robot count,";

    #[test]
    fn reads_bare_cr_lines_and_a_seventh_unnamed_value() {
        let file = format!(
            "{HEAD}\rpyramid_building,8.4,1298a14055b8b0e86233f8ee1631da03,243.906,2013-08-07 19:21:22 UTC,8,\r\
             maze_positioning,default,#NAME?,1.5,2013-09-07 19:21:22 UTC,386,\"Mozilla/5.0 (X11, Linux)\""
        );
        let rows = parse(file.as_bytes()).unwrap();
        assert_eq!(rows.len(), 2);
        let first = rows[0].1.as_ref().unwrap();
        assert_eq!(first.line, 2);
        assert_eq!(first.task, "pyramid_building");
        assert_eq!(first.mode, "8.4");
        assert_eq!(first.run_time, "243.906");
        assert_eq!(first.user_agent, "");
        let second = rows[1].1.as_ref().unwrap();
        assert_eq!(second.line, 3);
        assert_eq!(second.participant, "#NAME?");
        assert_eq!(second.user_agent, "Mozilla/5.0 (X11, Linux)");
    }

    #[test]
    fn line_numbers_count_cr_lf_and_crlf_and_skip_blank_lines() {
        let file = format!("{HEAD}\r\na,b,c,d,e,f,g\n\rh,i,j,k,l,m,n\ro,p,q,r,s,t,u\r");
        let rows = parse(file.as_bytes()).unwrap();
        let lines: Vec<u64> = rows
            .iter()
            .map(|(line, r)| {
                assert_eq!(r.as_ref().unwrap().line, *line);
                *line
            })
            .collect();
        // Line 3 is blank (LF then CR): the csv reader skips it, the numbering does not.
        assert_eq!(lines, [2, 4, 5]);
    }

    #[test]
    fn a_quoted_value_spanning_lines_starts_on_its_first_line() {
        let file = format!("{HEAD}\ra,b,c,d,e,f,\"two\rlines\"\rh,i,j,k,l,m,n");
        let rows = parse(file.as_bytes()).unwrap();
        assert_eq!(rows[0].1.as_ref().unwrap().user_agent, "two\rlines");
        assert_eq!(rows[1].0, 4);
    }

    #[test]
    fn rows_with_the_wrong_number_of_values_or_bad_utf8_are_rejected_not_fatal() {
        let mut file = format!("{HEAD}\ra,b,c\ra,b,c,d,e,f,g,h\r").into_bytes();
        file.extend_from_slice(b"a,\xff,c,d,e,f,g\ra,b,c,d,e,f,g");
        let rows = parse(&file).unwrap();
        assert_eq!(rows[0].1.as_ref().unwrap_err().kind, RejectKind::FieldCount);
        assert_eq!(rows[1].1.as_ref().unwrap_err().kind, RejectKind::FieldCount);
        assert_eq!(rows[2].1.as_ref().unwrap_err().kind, RejectKind::NotUtf8);
        assert_eq!(rows[2].0, 4);
        assert!(rows[3].1.is_ok());
    }

    #[test]
    fn the_header_is_checked() {
        assert_eq!(parse(b""), Err(FormatError::Empty));
        assert!(parse(b"Task,Mode,Participant,Run time,Created at,Robot count").is_ok());
        for bad in [
            "Task,Mode,Participant,Runtime,Created at,Robot count,",
            "id,task,participant,runtime",
            "Task,Mode,Participant,Run time,Created at,Robot count,Agent",
            "{\"results\": []}",
        ] {
            let err = parse(bad.as_bytes()).unwrap_err();
            assert!(matches!(err, FormatError::Header { .. }), "{bad}: {err}");
            assert!(err.to_string().contains("not a SwarmControl.net results export"));
        }
    }

    #[test]
    fn row_hashes_depend_on_every_field_but_not_the_line() {
        let file = format!("{HEAD}\ra,b,c,d,e,f,g\ra,b,c,d,e,f,g\ra,b,c,d,e,f,h\rab,,c,d,e,f,g");
        let rows: Vec<LegacyRow> = parse(file.as_bytes())
            .unwrap()
            .into_iter()
            .map(|(_, r)| r.unwrap())
            .collect();
        assert_eq!(rows[0].row_hash(), rows[1].row_hash());
        assert_ne!(rows[0].row_hash(), rows[2].row_hash());
        // Moving a character between fields changes the hash (the lengths are encoded).
        assert_ne!(rows[0].row_hash(), rows[3].row_hash());
        assert_eq!(rows[0].row_hash().len(), 64);
    }

    #[test]
    fn decimals_are_plain_digits_only() {
        assert_eq!(decimal("243.906"), Some((243_906, 3)));
        assert_eq!(decimal("9"), Some((9, 0)));
        assert_eq!(decimal("0.0"), Some((0, 1)));
        for bad in ["", ".5", "5.", "-1", "+1", "1e3", "inf", "NaN", " 1", "1,5", "1.2.3"] {
            assert_eq!(decimal(bad), None, "{bad:?}");
        }
    }

    #[test]
    fn run_times_become_ticks_rounded_half_up_exactly() {
        assert_eq!(run_time_ticks("243.906"), Some(14_634)); // 14634.36
        assert_eq!(run_time_ticks("1.102"), Some(66)); // 66.12
        assert_eq!(run_time_ticks("0.025"), Some(2)); // exactly 1.5: half up
        assert_eq!(run_time_ticks("0.008"), Some(0)); // 0.48
        assert_eq!(run_time_ticks("9789.139"), Some(587_348));
        assert_eq!(run_time_ticks("12"), Some(720));
        assert_eq!(run_time_ticks(""), None);
        assert_eq!(run_time_ticks("-3"), None);
        assert_eq!(run_time_ticks("999999999999999999999999999999"), None);
    }

    #[test]
    fn created_at_is_utc_and_stored_as_iso_8601() {
        let t = created_at("2013-08-07 19:21:22 UTC").unwrap();
        assert_eq!(crate::timestamp::format(t), "2013-08-07T19:21:22.000Z");
        for bad in [
            "",
            "2013-08-07 19:21:22",
            "2013-08-07T19:21:22Z",
            "2013-02-30 00:00:00 UTC",
        ] {
            assert_eq!(created_at(bad), None, "{bad:?}");
        }
    }

    #[test]
    fn counts_are_plain_digits() {
        assert_eq!(count("386"), Some(386));
        assert_eq!(count("0"), Some(0));
        for bad in ["", "-1", "3.0", " 3", "99999999999"] {
            assert_eq!(count(bad), None, "{bad:?}");
        }
    }
}
