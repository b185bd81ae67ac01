//! One line of a JSON Lines download (docs/data-dictionary.md) read back as a trial to
//! replay: its record as the browser sent it (seed, input log, claimed outcome and time),
//! who played it, the definition version it was played under, and what the server's
//! verifier stored of its replay (score, final-state hash). Imported and unverified rows
//! are skipped, saying why.

use serde::Deserialize;
use serde_json::Value;
use swarm_core::game::ParameterValue;
use swarm_core::input::InputLog;
use swarm_core::record::{EndReason, Outcome, TrialRecord};

/// The row's columns that make its record's claim (the others are read by name).
#[derive(Deserialize)]
struct Claim {
    game: String,
    variant: Option<String>,
    parameter: ParameterValue,
    outcome: Outcome,
    completion_ticks: u32,
    end_reason: Option<EndReason>,
}

/// A verified live or AI trial, ready for its replay.
pub struct Trial {
    pub id: String,
    pub definition_version: Option<String>,
    pub controller: Option<String>,
    pub record: TrialRecord,
    /// The stored score (percent saved) and final-state hash, compared with the replay's.
    pub score: Option<f64>,
    pub final_hash: Option<String>,
}

/// A row not replayed: imported (no input log exists) or not verified (pending, rejected:
/// a download with status=all).
pub enum Skip {
    Imported,
    NotVerified,
}

/// What a download line is. `Err`: a line that cannot be replayed and should have been
/// (no seed or input log: a download made without `input_logs=true`).
pub fn parse(line: &str) -> Result<Result<Trial, Skip>, String> {
    let row: Value = serde_json::from_str(line).map_err(|e| format!("not a JSON Lines download row: {e}"))?;
    let text = |key: &str| row.get(key).and_then(Value::as_str).map(str::to_owned);
    let id = text("trial_id").ok_or("a row without a trial_id: not a SwarmControl download")?;
    if text("origin").as_deref() == Some("imported") {
        return Ok(Err(Skip::Imported));
    }
    if text("status").as_deref() != Some("verified") {
        return Ok(Err(Skip::NotVerified));
    }
    let (Some(seed), Some(input)) = (row.get("seed").and_then(Value::as_u64), row.get("input_log")) else {
        return Err(format!(
            "trial {id} has no seed or input log: download with input logs (/results/trials.jsonl?input_logs=true)"
        ));
    };
    let input: InputLog =
        serde_json::from_value(input.clone()).map_err(|e| format!("trial {id}: its input log does not read: {e}"))?;
    let claim: Claim = serde_json::from_value(row.clone()).map_err(|e| format!("trial {id}: {e}"))?;
    let record = TrialRecord {
        game: claim.game,
        variant: claim.variant,
        parameter: claim.parameter,
        seed,
        input,
        outcome: claim.outcome,
        completion_ticks: claim.completion_ticks,
        end_reason: claim.end_reason,
    };
    Ok(Ok(Trial {
        id,
        definition_version: text("definition_version"),
        controller: text("controller"),
        record,
        score: row.get("score").and_then(Value::as_f64),
        final_hash: text("final_hash"),
    }))
}
