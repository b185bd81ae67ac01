//! A trial's record as a row of `trials` and back: the one mapping each way. The record is
//! what the client reports (`swarm_core::record::TrialRecord`); the row adds who sent it,
//! when, from which browser, its origin and its verification. The JSON columns (a
//! parameter, an input log) are written and read as [`super::columns::JsonText`], so their text is made
//! and parsed here only and every reader gets typed values.

use sqlx::any::AnyRow;
use sqlx::Row;
use swarm_core::record::{CheckedRecord, TrialRecord};
use swarm_core::trial_protocol::FrameReport;

use super::assignments::Assignment;
use super::columns::JsonText;
use super::kinds::{EndReason, Origin, Outcome, Status};

/// A row of `trials` as submitted (status pending).
pub struct NewTrial {
    pub id: String,
    pub participant_id: String,
    pub game: &'static str,
    pub variant: &'static str,
    /// Its outcome and end reason are the record's claim (confirmed, or the end reason
    /// filled in, by the verdict).
    pub record: TrialRecord,
    pub user_agent: Option<String>,
    /// The browser's unverified report of how smoothly the trial ran.
    pub diagnostics: FrameReport,
    pub origin: Origin,
    pub controller: Option<String>,
    /// The version of the game's definition it is verified under: its assignment's.
    pub definition_version: Option<String>,
    pub created_at: String,
    /// Its start: its assignment's (kept on the row, so the analysis orders a participant's
    /// trials without a join).
    pub started_at: String,
    /// Why it is stored rejected without a replay (it could not have been played in the
    /// time it took: `super::submit`); `None`: stored pending.
    pub rejected: Option<String>,
}

impl NewTrial {
    /// The row of `record`, checked, submitted for the trial `assigned`.
    pub fn submitted(
        record: &CheckedRecord<'_>,
        assigned: &Assignment,
        user_agent: Option<String>,
        diagnostics: FrameReport,
    ) -> Self {
        Self {
            id: assigned.trial_id.clone(),
            participant_id: assigned.participant_id.clone(),
            game: record.game().name,
            variant: record.variant(),
            record: record.record().clone(),
            user_agent,
            diagnostics,
            origin: if assigned.controller.is_some() {
                Origin::Ai
            } else {
                Origin::Live
            },
            controller: assigned.controller.clone(),
            definition_version: assigned.definition_version.clone(),
            created_at: crate::timestamp::now(),
            started_at: assigned.started_at.clone(),
            rejected: None,
        }
    }

    /// The status it is stored with.
    pub fn status(&self) -> Status {
        if self.rejected.is_some() {
            Status::Rejected
        } else {
            Status::Pending
        }
    }
}

/// The columns [`record_of`] reads.
pub const RECORD_COLUMNS: &str = "game, variant, parameter, seed, input_log, outcome, completion_ticks, end_reason";

/// The record a stored row holds (the server wrote it from a checked record, so an error
/// here means the row was changed behind its back).
pub fn record_of(row: &AnyRow) -> Result<TrialRecord, String> {
    let text = |column: &str| row.try_get::<String, _>(column).map_err(|e| e.to_string());
    let number = |column: &str| row.try_get::<i64, _>(column).map_err(|e| e.to_string());
    let outcome = text("outcome")?;
    let end_reason = match row
        .try_get::<Option<String>, _>("end_reason")
        .map_err(|e| e.to_string())?
    {
        Some(name) => Some(EndReason::from_name(&name).ok_or_else(|| format!("unknown end reason {name:?}"))?),
        None => None,
    };
    Ok(TrialRecord {
        game: text("game")?,
        variant: Some(text("variant")?),
        parameter: JsonText::parse(&text("parameter")?).map_err(|e| format!("parameter: {e}"))?,
        seed: u64::try_from(number("seed")?).map_err(|e| format!("seed: {e}"))?,
        input: JsonText::parse(&text("input_log")?).map_err(|e| format!("input log: {e}"))?,
        outcome: Outcome::from_name(&outcome).ok_or_else(|| format!("unknown outcome {outcome:?}"))?,
        completion_ticks: u32::try_from(number("completion_ticks")?).map_err(|e| format!("completion_ticks: {e}"))?,
        end_reason,
    })
}

/// A pending trial claimed for verification: its record (or why the row does not read
/// back as one, which rejects it), the controller that played it, if one did (the rules it
/// is replayed by), and the version of its game's definition it was assigned under.
#[derive(Debug)]
pub struct ClaimedTrial {
    pub id: String,
    pub controller: Option<String>,
    pub definition_version: Option<String>,
    pub record: Result<TrialRecord, String>,
}

impl ClaimedTrial {
    /// The columns [`Self::from_row`] reads.
    pub const COLUMNS: &str = "id, controller, definition_version";

    /// A claimed row; an error only where the claim's own columns do not read.
    pub fn from_row(row: &AnyRow) -> sqlx::Result<Self> {
        Ok(Self {
            id: row.try_get("id")?,
            controller: row.try_get("controller")?,
            definition_version: row.try_get("definition_version")?,
            record: record_of(row),
        })
    }
}

/// The columns [`StoredTrial::from_row`] reads.
pub const STORED_COLUMNS: &str = "id, participant_id, game, variant, parameter, seed, input_log, outcome, \
     completion_ticks, end_reason, user_agent, source, controller, status, rejection_reason, verified_seq, score, \
     created_at";

/// A stored trial, whole.
#[derive(Clone, Debug)]
pub struct StoredTrial {
    pub id: String,
    pub participant_id: String,
    pub record: TrialRecord,
    pub user_agent: Option<String>,
    pub origin: Origin,
    pub controller: Option<String>,
    pub status: Status,
    pub rejection_reason: Option<String>,
    /// Its number in the order of verifications, once verified (the in-memory tables read
    /// trials by it: `crate::analysis::cache::GameCounts::holds`).
    pub verified_seq: Option<i64>,
    /// Its result where the game's measure is not a time (the share saved), once verified.
    pub score: Option<f64>,
    pub created_at: String,
}

impl StoredTrial {
    pub fn from_row(row: &AnyRow) -> Result<Self, String> {
        let text = |column: &str| row.try_get::<String, _>(column).map_err(|e| format!("{column}: {e}"));
        let maybe = |column: &str| {
            row.try_get::<Option<String>, _>(column)
                .map_err(|e| format!("{column}: {e}"))
        };
        let status = text("status")?;
        Ok(Self {
            id: text("id")?,
            participant_id: text("participant_id")?,
            record: record_of(row)?,
            user_agent: maybe("user_agent")?,
            origin: Origin::of_trials_source(&text("source")?),
            controller: maybe("controller")?,
            status: Status::from_name(&status).ok_or_else(|| format!("unknown status {status:?}"))?,
            rejection_reason: maybe("rejection_reason")?,
            verified_seq: row
                .try_get::<Option<i64>, _>("verified_seq")
                .map_err(|e| format!("verified_seq: {e}"))?,
            score: row
                .try_get::<Option<f64>, _>("score")
                .map_err(|e| format!("score: {e}"))?,
            created_at: text("created_at")?,
        })
    }

    /// The game's variant as stored (always resolved).
    pub fn variant(&self) -> &str {
        self.record.variant.as_deref().unwrap_or_default()
    }
}
