//! `trial_assignments`: the trials the server handed out. The server, not the client, picks
//! each trial's parameter and seed, so a submitted record must match one of these.

use sqlx::{AnyPool, Row};
use swarm_core::game::ParameterValue;

use super::columns::{seed_i64, JsonText};

/// A trial handed out.
#[derive(Clone, Debug, PartialEq)]
pub struct Assignment {
    pub trial_id: String,
    pub participant_id: String,
    pub game: String,
    /// Always resolved: the game's default variant by name, never absent.
    pub variant: String,
    pub parameter: ParameterValue,
    pub seed: u64,
    /// The automatic controller's preset, for its trials; `None` for a person's.
    pub controller: Option<String>,
    /// The held level it belongs to (a person's trials only, [`super::holds`]).
    pub hold: Option<super::holds::Hold>,
    /// The version of the game's definition it was assigned under (a data-defined game's).
    pub definition_version: Option<String>,
    /// When the server handed it out: the trial's start (a timestamp, `crate::timestamp`).
    /// Its record must fit between it and its arrival (`super::submit`'s real-time rule),
    /// and a participant's trials are ordered by it (`super::analysable::ranked`).
    pub started_at: String,
}

/// Stores the assignment, tied to the participant's current recruitment (the recruiting
/// service's link they arrived with last, see crate::recruitment), so each trial is
/// attributable to the study and submission it was played for. The automatic controller's
/// trials (a controller set) belong to no study.
pub async fn insert(pool: &AnyPool, a: &Assignment) -> sqlx::Result<()> {
    sqlx::query(
        "INSERT INTO trial_assignments (trial_id, participant_id, game, variant, parameter, seed, controller, created_at, \
         hold_id, held_since, definition_version, recruitment_id) \
         VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, \
         (SELECT id FROM recruitments WHERE participant_id = $2 AND $7 IS NULL ORDER BY last_seen_at DESC, id DESC LIMIT 1))",
    )
    .bind(&a.trial_id)
    .bind(&a.participant_id)
    .bind(&a.game)
    .bind(&a.variant)
    .bind(JsonText(&a.parameter))
    .bind(seed_i64(a.seed))
    .bind(&a.controller)
    .bind(&a.started_at)
    .bind(a.hold.as_ref().map(|h| h.id.as_str()))
    .bind(a.hold.as_ref().map(|h| h.since.as_str()))
    .bind(&a.definition_version)
    .execute(pool)
    .await?;
    Ok(())
}

/// The trial `trial_id` handed out to `participant`, if it was (someone else's trial is as
/// absent as a made-up id: existence is not revealed).
pub async fn find(pool: &AnyPool, trial_id: &str, participant: &str) -> sqlx::Result<Option<Assignment>> {
    let Some(row) = sqlx::query(
        "SELECT game, variant, parameter, seed, controller, hold_id, held_since, definition_version, created_at \
         FROM trial_assignments WHERE trial_id = $1 AND participant_id = $2",
    )
    .bind(trial_id)
    .bind(participant)
    .fetch_optional(pool)
    .await?
    else {
        return Ok(None);
    };
    let decode = |e: String| sqlx::Error::Decode(e.into());
    let assignment = Assignment {
        trial_id: trial_id.to_owned(),
        participant_id: participant.to_owned(),
        game: row.try_get("game")?,
        variant: row.try_get("variant")?,
        parameter: row.try_get::<JsonText<ParameterValue>, _>("parameter")?.0,
        seed: u64::try_from(row.try_get::<i64, _>("seed")?).map_err(|e| decode(format!("seed: {e}")))?,
        controller: row.try_get("controller")?,
        hold: match (row.try_get("hold_id")?, row.try_get("held_since")?) {
            (Some(id), Some(since)) => Some(super::holds::Hold { id, since }),
            _ => None,
        },
        definition_version: row.try_get("definition_version")?,
        started_at: row.try_get("created_at")?,
    };
    Ok(Some(assignment))
}

/// The recruitment a trial was started under: its id, service name and the service's
/// participant id, if any.
pub async fn recruitment(pool: &AnyPool, trial_id: &str) -> sqlx::Result<Option<(String, String, String)>> {
    sqlx::query_as(
        "SELECT r.id, r.service, r.external_id FROM trial_assignments a JOIN recruitments r ON r.id = a.recruitment_id \
         WHERE a.trial_id = $1",
    )
    .bind(trial_id)
    .fetch_optional(pool)
    .await
}
