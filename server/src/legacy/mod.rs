//! Importing the original SwarmControl.net's results (the public CSV export of 2013-10-14,
//! datasets/swarmcontrol-2013/show_results1014.csv) into `imported_trials`, by
//! `swarmcontrol import-legacy FILE` or at start-up with `serve --import-legacy FILE`
//! (`crate::cli`, which also words the [`Report`]).
//!
//! * [`parse`]: the file format and field syntax (pure);
//! * [`mapping`]: original tasks and modes onto our games, variants and parameters (pure);
//! * [`store`]: the insert, each row at most once (by its row hash), in one transaction.
//!
//! Importing is idempotent: a row already stored, by this or an earlier import of any file
//! holding it, is counted as already present and left as it is.

pub mod mapping;
pub mod parse;
pub mod store;

use std::collections::{BTreeMap, HashSet};
use std::fmt;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use sqlx::AnyPool;

use crate::timestamp;

/// `imported_trials.source` of rows from the original site's export.
pub const SOURCE: &str = "swarmcontrol-2013";

/// Participant values that name nobody in particular: empty, and `#NAME?`, a spreadsheet's
/// rendering of every cookie that began with `-` (several people share it). Such a row keeps
/// the value in `original_participant` (raw data, part of the row hash) and has no
/// participant (NULL) in `analysis_trials`, whose definition (migration
/// 20261219000003_unknown_imported_participants.sql, on both stores) says the same.
pub const UNKNOWN_PARTICIPANTS: [&str; 2] = ["", "#NAME?"];

/// Whether an original participant value stands for one person.
pub fn participant_known(value: &str) -> bool {
    !UNKNOWN_PARTICIPANTS.contains(&value)
}

/// Why a row was not imported.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum RejectKind {
    FieldCount,
    NotUtf8,
    EmptyRow,
    UnknownTask,
    UnknownMode,
    BadRunTime,
    BadCreatedAt,
    BadRobotCount,
    RobotCountMismatch,
    BadNoiseLevel,
    OutsideDomain,
}

impl fmt::Display for RejectKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::FieldCount => "wrong number of values",
            Self::NotUtf8 => "not UTF-8",
            Self::EmptyRow => "empty task, mode and run time",
            Self::UnknownTask => "unknown task",
            Self::UnknownMode => "unknown mode for its task",
            Self::BadRunTime => "bad run time (not a decimal number of seconds)",
            Self::BadCreatedAt => "bad created at (not like 2013-08-07 19:21:22 UTC)",
            Self::BadRobotCount => "bad robot count (not a whole number)",
            Self::RobotCountMismatch => "robot count not the game's fixed number of robots",
            Self::BadNoiseLevel => "bad noise level (20 x level is not a whole percent)",
            Self::OutsideDomain => "parameter outside the game's domain",
        })
    }
}

/// A row's rejection: the reason and the offending value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rejection {
    pub kind: RejectKind,
    pub detail: String,
}

impl Rejection {
    pub fn new(kind: RejectKind, detail: String) -> Self {
        Self { kind, detail }
    }
}

impl fmt::Display for Rejection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.detail.is_empty() {
            write!(f, "{}", self.kind)
        } else {
            write!(f, "{}: {}", self.kind, self.detail)
        }
    }
}

/// The rows of one reason.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Rejected {
    pub lines: Vec<u64>,
    /// The distinct offending values, in order of first appearance.
    pub details: Vec<String>,
}

/// Imported and already present rows of one game variant.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GameCount {
    pub imported: u64,
    pub already_present: u64,
}

/// What an import did.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    pub file: PathBuf,
    /// Data rows read (the header not counted).
    pub rows_read: u64,
    pub imported: u64,
    /// Rows whose row hash was already stored, or repeated an earlier row of the file.
    pub already_present: u64,
    /// Of those, the rows repeating an earlier row of this same file.
    pub repeated_in_file: u64,
    pub rejected: BTreeMap<RejectKind, Rejected>,
    /// By (game, variant), in the order of the game registry.
    pub per_game: Vec<(&'static str, &'static str, GameCount)>,
    /// Mapped rows longer than their game's longest trial today (kept as they are).
    pub longer_than_max_ticks: u64,
    /// Mapped rows whose participant is unknown ([`participant_known`]).
    pub unknown_participants: u64,
    pub elapsed: Duration,
}

impl Report {
    pub fn rejected_total(&self) -> u64 {
        self.rejected.values().map(|r| r.lines.len() as u64).sum()
    }
}

/// Why an import did not happen at all (nothing was stored).
#[derive(Debug)]
pub enum ImportError {
    Read(PathBuf, std::io::Error),
    Format(PathBuf, parse::FormatError),
    Database(sqlx::Error),
}

impl fmt::Display for ImportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Read(path, e) => write!(f, "cannot read {}: {e}", path.display()),
            Self::Format(path, e) => write!(f, "{}: {e}", path.display()),
            Self::Database(e) => write!(f, "cannot store the imported rows (nothing was imported): {e}"),
        }
    }
}

impl std::error::Error for ImportError {}

/// Imports a file: parses and maps every row, inserts those not yet stored.
pub async fn import_file(pool: &AnyPool, file: &Path) -> Result<Report, ImportError> {
    let started = Instant::now();
    let bytes = std::fs::read(file).map_err(|e| ImportError::Read(file.to_owned(), e))?;
    let rows = parse::parse(&bytes).map_err(|e| ImportError::Format(file.to_owned(), e))?;

    let mut rejected: BTreeMap<RejectKind, Rejected> = BTreeMap::new();
    let mut reject = |line: u64, r: Rejection| {
        let entry = rejected.entry(r.kind).or_default();
        entry.lines.push(line);
        if !entry.details.contains(&r.detail) {
            entry.details.push(r.detail);
        }
    };
    let mut mapped = Vec::with_capacity(rows.len());
    let rows_read = rows.len() as u64;
    for (line, row) in rows {
        match row.and_then(|row| mapping::map_row(&row).map(|trial| (row, trial))) {
            Ok((row, trial)) => {
                let hash = row.row_hash();
                mapped.push((row, hash, trial));
            }
            Err(r) => reject(line, r),
        }
    }

    let mut seen = HashSet::new();
    let repeated_in_file = mapped.iter().filter(|(_, hash, _)| !seen.insert(hash.as_str())).count() as u64;

    let inserts: Vec<store::Insert<'_>> = mapped
        .iter()
        .map(|(row, row_hash, trial)| store::Insert { row, row_hash, trial })
        .collect();
    let inserted = store::insert_all(pool, SOURCE, &inserts, &timestamp::now())
        .await
        .map_err(ImportError::Database)?;

    let mut per_game: Vec<(&'static str, &'static str, GameCount)> = swarm_core::games::all()
        .iter()
        .flat_map(|g| g.variants.iter().map(move |v| (g.name, *v, GameCount::default())))
        .collect();
    let mut longer_than_max_ticks = 0;
    for ((_, _, trial), &new) in mapped.iter().zip(&inserted) {
        let (_, _, count) = per_game
            .iter_mut()
            .find(|(g, v, _)| *g == trial.game.name && *v == trial.variant)
            .expect("every mapped game and variant is in the registry");
        if new {
            count.imported += 1;
        } else {
            count.already_present += 1;
        }
        if trial.completion_ticks > i64::from(trial.game.max_ticks) {
            longer_than_max_ticks += 1;
        }
    }
    per_game.retain(|(_, _, c)| c.imported + c.already_present > 0);
    let unknown_participants = mapped
        .iter()
        .filter(|(row, _, _)| !participant_known(&row.participant))
        .count() as u64;

    let imported = inserted.iter().filter(|&&new| new).count() as u64;
    Ok(Report {
        file: file.to_owned(),
        rows_read,
        imported,
        already_present: inserted.len() as u64 - imported,
        repeated_in_file,
        rejected,
        per_game,
        longer_than_max_ticks,
        unknown_participants,
        elapsed: started.elapsed(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_participants_are_the_empty_and_the_mangled_values() {
        assert!(!participant_known(""));
        assert!(!participant_known("#NAME?"));
        assert!(participant_known("QYmsicrjz7zLB38sqelnUw"));
        assert!(participant_known("1298a14055b8b0e86233f8ee1631da03"));
        assert!(participant_known("#name?"), "only the spreadsheet's exact rendering");
    }

    #[test]
    fn the_view_of_both_stores_applies_the_same_rule() {
        // The SQL cannot call participant_known: the migrations must list the same values.
        let condition = "CASE WHEN original_participant IN ('', '#NAME?') THEN NULL ELSE original_participant END";
        assert_eq!(UNKNOWN_PARTICIPANTS, ["", "#NAME?"], "update the migrations too");
        for migration in [
            include_str!("../../../migrations/sqlite/20261219000003_unknown_imported_participants.sql"),
            include_str!("../../../migrations/postgres/20261219000003_unknown_imported_participants.sql"),
        ] {
            assert!(migration.contains(condition), "{migration}");
        }
    }
}
