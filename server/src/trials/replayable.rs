//! Who may watch a trial's replay (`/trials/{id}/replay`): anyone, once it is verified
//! (its id is an unguessable UUID, and the consent says a verified game can be watched by
//! whoever has its link); only its sender while it is pending or was rejected (someone
//! else is told there is none, as for a made-up id). A withdrawn trial is deleted, so its
//! replay is gone with it. Imported trials are not in `trials`: they have no input log.

use sqlx::{AnyPool, AssertSqlSafe, Row};
use swarm_core::replay_protocol::ReplayView;

use super::error::TrialError;
use super::kinds::Status;
use super::read::{shown, trial_id};
use super::rows::{StoredTrial, STORED_COLUMNS};

/// A trial's replay as the asking participant may see it, and the version of its game's
/// definition it was played under.
pub struct Replayable {
    pub view: ReplayView,
    pub definition_version: Option<String>,
    /// The asker sent it (the page says "your game").
    pub own: bool,
}

/// The replay of trial `id` for `asker`, or why not.
pub async fn replayable(pool: &AnyPool, asker: &str, id: &str) -> Result<Replayable, TrialError> {
    let id = trial_id(id)?;
    let row = sqlx::query(AssertSqlSafe(format!(
        "SELECT {STORED_COLUMNS}, final_hash, definition_version FROM trials WHERE id = $1"
    )))
    .bind(&id)
    .fetch_optional(pool)
    .await?;
    let absent = || TrialError::NotFound(format!("there is no replay of trial {id}"));
    let Some(row) = row else { return Err(absent()) };
    let trial = StoredTrial::from_row(&row).map_err(|e| TrialError::Internal(format!("trial {id}: {e}")))?;
    let own = trial.participant_id == asker;
    if trial.status != Status::Verified && !own {
        return Err(absent());
    }
    Ok(Replayable {
        view: ReplayView {
            status: shown(&id, trial.status)?,
            rejection_reason: trial.rejection_reason,
            controller: trial.controller,
            final_hash: row.try_get("final_hash")?,
            record: trial.record,
            id,
        },
        definition_version: row.try_get("definition_version")?,
        own,
    })
}
