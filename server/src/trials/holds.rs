//! Held levels: a participant's level in an experiment stays theirs until a trial at it is
//! won or reaches the time limit, so reloading, leaving or a second tab cannot draw an
//! easier one (the original's override buttons broke random assignment the same way). Only
//! verified trials release a level: a forged win, rejected by the replay, releases nothing.
//! A hold also ends [`HOLD_HOURS`] after its level was drawn, so a participant who gave up
//! on a level is not bound to it for ever. See docs/decisions.md, "Held levels".

use sqlx::{AnyPool, AssertSqlSafe, Row};
use swarm_core::game::ParameterValue;
use time::OffsetDateTime;

use super::columns::JsonText;
use super::kinds::{EndReason, VERIFIED, WON};

/// How long a drawn level is held at most.
pub const HOLD_HOURS: i64 = 24;

/// The hold an assignment belongs to: the trial id of the assignment that drew its level,
/// and when that was.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Hold {
    pub id: String,
    pub since: String,
}

/// The level `participant` holds in `game`'s `variant` at `now`, with its hold, if any.
pub async fn current(
    pool: &AnyPool,
    participant: &str,
    game: &str,
    variant: &str,
    now: OffsetDateTime,
) -> sqlx::Result<Option<(Hold, ParameterValue)>> {
    let Some(row) = sqlx::query(
        "SELECT hold_id, held_since, parameter FROM trial_assignments \
         WHERE participant_id = $1 AND game = $2 AND variant = $3 AND controller IS NULL AND hold_id IS NOT NULL \
         ORDER BY created_at DESC, trial_id DESC LIMIT 1",
    )
    .bind(participant)
    .bind(game)
    .bind(variant)
    .fetch_optional(pool)
    .await?
    else {
        return Ok(None);
    };
    let hold = Hold {
        id: row.try_get("hold_id")?,
        since: row.try_get("held_since")?,
    };
    let expiry = crate::timestamp::format(now - time::Duration::hours(HOLD_HOURS));
    if hold.since <= expiry || released(pool, &hold.id).await? {
        return Ok(None);
    }
    let parameter: JsonText<ParameterValue> = row.try_get("parameter")?;
    Ok(Some((hold, parameter.0)))
}

/// Whether a verified trial of the hold was won or reached the time limit.
async fn released(pool: &AnyPool, hold_id: &str) -> sqlx::Result<bool> {
    // Unqualified names are the trials' own (assignments have no status, outcome or end).
    let sql = format!(
        "SELECT 1 FROM trials t JOIN trial_assignments a ON a.trial_id = t.id \
         WHERE a.hold_id = $1 AND {VERIFIED} AND ({WON} OR end_reason = '{time_limit}') LIMIT 1",
        time_limit = EndReason::TimeLimit.as_str(),
    );
    Ok(sqlx::query(AssertSqlSafe(sql))
        .bind(hold_id)
        .fetch_optional(pool)
        .await?
        .is_some())
}
