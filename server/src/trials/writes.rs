//! The statements that change `trials`: a submission's insert, a claim of pending trials
//! for verification, and the verdicts. Run inside the group commit of
//! [`crate::trial_writer`], which decides what shares a transaction.

use sqlx::any::AnyRow;
use sqlx::AssertSqlSafe;

use super::kinds::{EndReason, Status, PENDING};
use super::rows::{NewTrial, RECORD_COLUMNS};
use crate::db::Backend;

pub type Tx = sqlx::Transaction<'static, sqlx::Any>;

/// What became of a row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Written {
    /// Inserted and committed.
    Inserted,
    /// A trial with this id was already stored (this one or an earlier submission of it).
    AlreadyStored,
}

/// A verification's verdict on a pending trial: its id, verified or rejected, and why.
pub struct TrialVerdict {
    pub id: String,
    pub status: Status,
    pub reason: Option<String>,
    /// A verified abandoned trial's end, as the replay found it (kept as claimed if `None`).
    pub end_reason: Option<EndReason>,
    /// A verified trial's result where its game's measure is not a time (percent saved).
    pub score: Option<f64>,
}

/// A claim on pending trials for verification: who, until when (a lease), how many, and
/// the time now (claims that expired before it are taken again).
pub struct Claim {
    pub by: String,
    pub until: String,
    pub now: String,
    pub limit: i64,
}

pub async fn insert(tx: &mut Tx, t: &NewTrial) -> Result<Written, sqlx::Error> {
    // ON CONFLICT: the primary key is the trial id, so the database decides which of two
    // racing submissions of one trial is stored; the other learns it is a repeat.
    let done = sqlx::query(
        "INSERT INTO trials (id, participant_id, game, variant, parameter, seed, outcome, completion_ticks, \
         input_log, user_agent, source, controller, status, created_at, end_reason, client_ticks_per_second, \
         client_frames_per_second) \
         VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14, $15, $16, $17) ON CONFLICT (id) DO NOTHING",
    )
    .bind(&t.id)
    .bind(&t.participant_id)
    .bind(t.game)
    .bind(t.variant)
    .bind(&t.parameter)
    .bind(t.seed)
    .bind(t.outcome.as_str())
    .bind(t.completion_ticks)
    .bind(&t.input_log)
    .bind(&t.user_agent)
    .bind(t.origin.as_str())
    .bind(&t.controller)
    .bind(Status::Pending.as_str())
    .bind(&t.created_at)
    .bind(t.end_reason.map(EndReason::as_str))
    .bind(t.diagnostics.ticks_per_second)
    .bind(t.diagnostics.frames_per_second)
    .execute(&mut **tx)
    .await?;
    if done.rows_affected() != 1 {
        return Ok(Written::AlreadyStored);
    }
    // The start is reported: it leaves the index of the starts without a record, which the
    // results count as never reported or still running (super::attrition).
    sqlx::query("UPDATE trial_assignments SET reported_at = $1 WHERE trial_id = $2")
        .bind(&t.created_at)
        .bind(&t.id)
        .execute(&mut **tx)
        .await?;
    // The definition it is verified under: the one it was assigned under.
    sqlx::query(
        "UPDATE trials SET definition_version = (SELECT definition_version FROM trial_assignments WHERE trial_id = $1) \
         WHERE id = $1",
    )
    .bind(&t.id)
    .execute(&mut **tx)
    .await?;
    Ok(Written::Inserted)
}

pub async fn judge(tx: &mut Tx, verdicts: &[TrialVerdict]) -> Result<(), sqlx::Error> {
    for v in verdicts {
        // Only a pending row changes: a verdict is given once. A verified trial takes the
        // next `verified_seq`, by which the results pick it up; the numbers follow the commits
        // (SQLite's one writer; on PostgreSQL the advisory lock the writer takes, held to the
        // commit, orders the servers' verdict transactions). The `IS NOT NULL` lets the
        // maximum come off the partial index instead of a scan of every trial.
        sqlx::query(AssertSqlSafe(format!(
            "UPDATE trials SET status = $1, rejection_reason = $2, verified_seq = CASE WHEN $3 = 1 \
             THEN (SELECT COALESCE(MAX(verified_seq), 0) + 1 FROM trials WHERE verified_seq IS NOT NULL) END, \
             end_reason = COALESCE($5, end_reason), score = $6 WHERE id = $4 AND {PENDING}"
        )))
        .bind(v.status.as_str())
        .bind(&v.reason)
        .bind(i64::from(v.status == Status::Verified))
        .bind(&v.id)
        .bind(v.end_reason.map(EndReason::as_str))
        .bind(v.score)
        .execute(&mut **tx)
        .await?;
    }
    Ok(())
}

/// The claim's statement: pending trials nobody holds, oldest first, marked as this
/// server's until the lease ends; their records (and the controller that played each, if
/// one did: the rules it is replayed by) come back. On PostgreSQL the rows another
/// server's claim has locked in a transaction not yet committed are skipped (`FOR UPDATE
/// SKIP LOCKED`), so two servers never claim one trial; the outer condition rechecks what
/// the lock found.
pub async fn take_claim(tx: &mut Tx, backend: Backend, claim: &Claim) -> Result<Vec<AnyRow>, sqlx::Error> {
    let sql = format!(
        "UPDATE trials SET claimed_by = $1, claim_expires_at = $2 WHERE {PENDING} AND id IN \
         (SELECT id FROM trials WHERE {PENDING} AND (claim_expires_at IS NULL OR claim_expires_at < $3) \
         ORDER BY created_at, id LIMIT $4{}) \
         RETURNING id, controller, definition_version, {RECORD_COLUMNS}",
        backend.skip_locked()
    );
    sqlx::query(AssertSqlSafe(sql))
        .bind(&claim.by)
        .bind(&claim.until)
        .bind(&claim.now)
        .bind(claim.limit)
        .fetch_all(&mut **tx)
        .await
}
