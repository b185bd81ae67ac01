//! A trial's record as a row of `trials` and back: the one mapping each way. The record is
//! what the client reports (`swarm_core::record::TrialRecord`); the row adds who sent it,
//! when, from which browser, its origin and its verification.

use sqlx::any::AnyRow;
use sqlx::Row;
use swarm_core::game::ParameterValue;
use swarm_core::record::TrialRecord;

use super::diagnostics::ClientDiagnostics;
use super::kinds::{EndReason, Origin, Outcome, Status};

/// A parameter value as stored: JSON, a bare number or a bare string.
pub fn parameter_json(value: &ParameterValue) -> String {
    serde_json::to_string(value).expect("a parameter value always serializes")
}

/// Seeds are at most `MAX_SEED` (2^53 - 1), so they fit the stores' signed 64-bit integers.
pub fn seed_i64(seed: u64) -> i64 {
    i64::try_from(seed).expect("seeds are at most MAX_SEED")
}

/// A row of `trials` as submitted (status pending).
pub struct NewTrial {
    pub id: String,
    pub participant_id: String,
    pub game: &'static str,
    pub variant: &'static str,
    pub parameter: String,
    pub seed: i64,
    pub outcome: Outcome,
    pub completion_ticks: i64,
    /// The record's claim (confirmed, or filled in, by the verdict).
    pub end_reason: Option<EndReason>,
    /// JSON: the run-length input log.
    pub input_log: String,
    pub user_agent: Option<String>,
    /// The browser's unverified report of how smoothly the trial ran.
    pub diagnostics: ClientDiagnostics,
    pub origin: Origin,
    pub controller: Option<String>,
    pub created_at: String,
}

impl NewTrial {
    /// The row of a validated `record` of the game `game`, variant `variant` (resolved, never
    /// absent), sent by `participant_id` for the trial `id`.
    pub fn of_record(
        id: String,
        participant_id: String,
        record: &TrialRecord,
        (game, variant): (&'static str, &'static str),
        (origin, controller): (Origin, Option<String>),
        user_agent: Option<String>,
        diagnostics: ClientDiagnostics,
    ) -> Self {
        Self {
            id,
            participant_id,
            game,
            variant,
            parameter: parameter_json(&record.parameter),
            seed: seed_i64(record.seed),
            outcome: record.outcome,
            completion_ticks: i64::from(record.completion_ticks),
            end_reason: record.end_reason,
            input_log: serde_json::to_string(&record.input).expect("an input log always serializes"),
            user_agent,
            diagnostics,
            origin,
            controller,
            created_at: crate::timestamp::now(),
        }
    }
}

/// The columns [`record_of`] reads.
pub const RECORD_COLUMNS: &str = "game, variant, parameter, seed, input_log, outcome, completion_ticks, end_reason";

/// The record a stored row holds (the server wrote it from a validated record, so an error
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
        parameter: serde_json::from_str(&text("parameter")?).map_err(|e| format!("parameter: {e}"))?,
        seed: u64::try_from(number("seed")?).map_err(|e| format!("seed: {e}"))?,
        input: serde_json::from_str(&text("input_log")?).map_err(|e| format!("input log: {e}"))?,
        outcome: Outcome::from_name(&outcome).ok_or_else(|| format!("unknown outcome {outcome:?}"))?,
        completion_ticks: u32::try_from(number("completion_ticks")?).map_err(|e| format!("completion_ticks: {e}"))?,
        end_reason,
    })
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
