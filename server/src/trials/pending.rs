//! The verification queue's size: the trials pending their replay, all of them (for
//! `/healthz`), one participant's or one address's, which a submission must leave room in
//! (`--pending-per-participant`, `--pending-per-address`), so one client cannot fill the
//! queue everyone waits in.

use std::net::IpAddr;
use std::time::{Duration, Instant};

use sqlx::{AnyPool, AssertSqlSafe};

use super::kinds::PENDING;
use super::pending_addresses::PendingByAddress;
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

/// Which of `ids` are pending verification.
async fn still_pending(pool: &AnyPool, ids: &[String]) -> sqlx::Result<Vec<String>> {
    let places: Vec<String> = (1..=ids.len()).map(|n| format!("${n}")).collect();
    let sql = format!(
        "SELECT id FROM trials WHERE id IN ({}) AND {PENDING}",
        places.join(", ")
    );
    let mut query = sqlx::query_scalar(AssertSqlSafe(sql));
    for id in ids {
        query = query.bind(id);
    }
    query.fetch_all(pool).await
}

/// The 429 when `key` has as many trials pending as `queue` allows (asking the store only
/// when this server admitted that many from it).
async fn check_address(
    pool: &AnyPool,
    queue: &PendingByAddress,
    key: crate::address_hash::AddressHash,
) -> Result<(), TooMany> {
    let Some(asked) = queue.at_bound(key) else {
        return Ok(());
    };
    match still_pending(pool, &asked).await {
        Ok(pending) => {
            queue.keep_only(key, &asked, &pending);
            if pending.len() >= queue.bound as usize {
                return Err(TooMany::new(
                    Duration::from_secs(10),
                    format!(
                        "from this address: {} trials are awaiting verification (at most {})",
                        pending.len(),
                        queue.bound
                    ),
                ));
            }
        }
        Err(e) => tracing::warn!("pending trials not counted, submission let through: {e}"),
    }
    Ok(())
}

/// Whether a submission of trial `trial_id`, `ticks` simulated ticks from `participant` at
/// `address`, may be stored for verification: the participant and the address have fewer
/// pending trials than their bounds, and the address has replay budget left (taken only
/// when the others pass).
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
    let queue = limits
        .pending_per_address
        .as_ref()
        .zip(address.map(|a| limits.addresses.hash(a)));
    if let Some((queue, key)) = queue {
        check_address(pool, queue, key).await?;
    }
    limits.check_replay_ticks(address, ticks).await?;
    if let Some((queue, key)) = queue {
        queue.admitted(key, trial_id.to_owned(), Instant::now());
    }
    Ok(())
}
