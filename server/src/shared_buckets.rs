//! Rate-limit buckets in the database, for several servers on one PostgreSQL: the same
//! token bucket as the in-memory one (`rate_limit.rs`), kept per key in
//! `rate_limit_buckets` and taken from in one statement, so every server counts against
//! one allowance. A SQLite store is one server's, whose buckets stay in its memory.
//!
//! The counts go through a pool of their own whose sessions commit without waiting for the
//! WAL flush (`synchronous_commit = off`): a count lost in a database crash only lets a
//! client a few more requests, and an API request should not wait for a disk flush to be
//! counted. Trials are written by the other pool, synchronously.

use std::time::Duration;

use sqlx::any::{AnyConnectOptions, AnyPoolOptions};
use sqlx::{AnyPool, AssertSqlSafe, Executor};

/// Buckets untouched this long are deleted by [`SharedBuckets::forget`]: every bucket has
/// refilled by then (the longest, the replay budget's, in a minute), so it is as a new one.
pub const FORGET_AFTER_MS: i64 = 2 * 60 * 1000;

pub struct SharedBuckets {
    pool: AnyPool,
}

fn now_ms() -> i64 {
    i64::try_from(
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap_or_default()
            .as_millis(),
    )
    .unwrap_or(i64::MAX)
}

impl SharedBuckets {
    /// A small pool to the store at `url` (connected on first use).
    pub fn new(url: &str) -> Result<Self, String> {
        let options: AnyConnectOptions = url.parse().map_err(|e| format!("invalid DATABASE_URL: {e}"))?;
        let pool = AnyPoolOptions::new()
            .max_connections(4)
            .acquire_timeout(Duration::from_secs(2))
            .after_connect(|conn, _meta| {
                Box::pin(async move {
                    conn.execute("SET synchronous_commit = off").await?;
                    Ok(())
                })
            })
            .connect_lazy_with(options);
        Ok(Self { pool })
    }

    /// Deletes the buckets untouched for [`FORGET_AFTER_MS`] (run on time by
    /// `crate::forgetting`, whatever the traffic); how many.
    pub async fn forget(&self) -> sqlx::Result<u64> {
        let done = sqlx::query("DELETE FROM rate_limit_buckets WHERE at_ms < $1")
            .bind(now_ms() - FORGET_AFTER_MS)
            .execute(&self.pool)
            .await?;
        Ok(done.rows_affected())
    }

    /// Takes `cost` units (at most `capacity`) from `key`'s bucket (capacity `capacity`,
    /// refilled at `per_second`); `Ok(Err(wait))` when it holds fewer.
    pub async fn take(
        &self,
        key: &str,
        cost: f64,
        capacity: f64,
        per_second: f64,
    ) -> sqlx::Result<Result<(), Duration>> {
        let now_ms = now_ms();
        // The refilled level: the stored tokens plus what the time since brings, at most the
        // capacity (a server whose clock is behind adds nothing rather than taking away).
        let refilled = "CASE WHEN b.tokens + (CASE WHEN $3 > b.at_ms THEN $3 - b.at_ms ELSE 0 END) * $4 < $2 \
                        THEN b.tokens + (CASE WHEN $3 > b.at_ms THEN $3 - b.at_ms ELSE 0 END) * $4 ELSE $2 END";
        let sql = format!(
            "INSERT INTO rate_limit_buckets AS b (bucket, tokens, at_ms, allowed) VALUES ($1, $2 - $5, $3, 1) \
             ON CONFLICT (bucket) DO UPDATE SET \
             tokens = CASE WHEN {refilled} >= $5 THEN {refilled} - $5 ELSE {refilled} END, \
             allowed = CASE WHEN {refilled} >= $5 THEN 1 ELSE 0 END, \
             at_ms = CASE WHEN $3 > b.at_ms THEN $3 ELSE b.at_ms END \
             RETURNING tokens, allowed"
        );
        let (tokens, allowed): (f64, i64) = sqlx::query_as(AssertSqlSafe(sql))
            .bind(key)
            .bind(capacity)
            .bind(now_ms)
            .bind(per_second / 1000.0)
            .bind(cost)
            .fetch_one(&self.pool)
            .await?;
        Ok(if allowed == 1 {
            Ok(())
        } else {
            Err(Duration::from_secs_f64(((cost - tokens) / per_second).max(0.001)))
        })
    }
}
