//! The verification queue's size: the trials pending their replay, all of them (for
//! `/healthz`) or one participant's, which a submission must leave room in
//! (`--pending-per-participant`), so one client cannot fill the queue everyone waits in.

use std::net::IpAddr;
use std::time::Duration;

use sqlx::{AnyPool, AssertSqlSafe};

use super::kinds::PENDING;
use crate::rate_limit::{RateLimits, TooMany};

/// Trials pending verification in the store (every server's).
pub async fn count(pool: &AnyPool) -> sqlx::Result<i64> {
    sqlx::query_scalar(AssertSqlSafe(format!("SELECT COUNT(*) FROM trials WHERE {PENDING}")))
        .fetch_one(pool)
        .await
}

async fn count_of(pool: &AnyPool, participant: &str) -> sqlx::Result<i64> {
    sqlx::query_scalar(AssertSqlSafe(format!(
        "SELECT COUNT(*) FROM trials WHERE participant_id = $1 AND {PENDING}"
    )))
    .bind(participant)
    .fetch_one(pool)
    .await
}

/// Whether a submission of trial `trial_id`, `ticks` simulated ticks from `participant` at
/// `address`, may be stored for verification: the participant has fewer pending trials than
/// the bound, and the address has replay budget left (taken only when the first passes).
/// A trial already stored is always let through: its retry (an acknowledgement lost on the
/// way) adds nothing to the queue and must get its receipt. The 429 to answer when not; the
/// store failing lets it through (the insert would fail itself).
pub async fn admit(
    pool: &AnyPool,
    limits: &RateLimits,
    (trial_id, participant): (&str, &str),
    address: Option<IpAddr>,
    ticks: u64,
) -> Result<(), TooMany> {
    if let Ok(Some(_)) = super::own::status(pool, trial_id, participant).await {
        return Ok(());
    }
    if let Some(bound) = limits.pending_per_participant {
        match count_of(pool, participant).await {
            Ok(pending) if pending >= i64::from(bound) => {
                // Verdicts come in seconds; a few is long enough to see the queue move.
                return Err(TooMany::new(
                    Duration::from_secs(10),
                    format!("from this participant: {pending} trials are awaiting verification (at most {bound})"),
                ));
            }
            Ok(_) => {}
            Err(e) => tracing::warn!("pending trials not counted, submission let through: {e}"),
        }
    }
    limits.check_replay_ticks(address, ticks).await
}
