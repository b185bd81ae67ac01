//! What the server deletes on time, whatever the traffic: rate-limit buckets that have
//! refilled (in memory on SQLite, in `rate_limit_buckets` on PostgreSQL), every
//! [`BUCKETS_EVERY`], so no hashed address outlives its window by more than that; and,
//! with `--retention-days`, recruiter ids and user agents older than it
//! (`crate::retention`), every [`RETENTION_EVERY`]. Every server runs it; the deletes are
//! idempotent, so servers sharing a store need no agreement.

use std::sync::Arc;
use std::time::{Duration, Instant};

use sqlx::AnyPool;

use crate::rate_limit::RateLimits;

pub const BUCKETS_EVERY: Duration = Duration::from_secs(30);
pub const RETENTION_EVERY: Duration = Duration::from_secs(10 * 60);

/// Starts the task; it runs until the process ends.
pub fn spawn(limits: Arc<RateLimits>, pool: AnyPool, retention_days: Option<u32>) {
    tokio::spawn(async move {
        let mut retention_due = Instant::now();
        let mut tick = tokio::time::interval(BUCKETS_EVERY);
        loop {
            tick.tick().await;
            forget_buckets(&limits).await;
            if let Some(days) = retention_days.filter(|_| Instant::now() >= retention_due) {
                retention_due = Instant::now() + RETENTION_EVERY;
                match crate::retention::delete_older_than(&pool, days).await {
                    Ok(deleted) if deleted.any() => tracing::info!(?deleted, "retention: deleted"),
                    Ok(_) => {}
                    Err(e) => tracing::warn!("retention: not run this time: {e}"),
                }
            }
        }
    });
}

async fn forget_buckets(limits: &RateLimits) {
    match &limits.shared {
        Some(shared) => {
            if let Err(e) = shared.forget().await {
                tracing::warn!("rate-limit buckets not pruned this time: {e}");
            }
        }
        None => {
            let now = Instant::now();
            for limit in [&limits.per_address, &limits.replay_ticks_per_address]
                .into_iter()
                .flatten()
            {
                limit.forget_full(now);
            }
            if let Some(limit) = &limits.per_participant {
                limit.forget_full(now);
            }
        }
    }
}
