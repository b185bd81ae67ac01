//! The statements that change `trials`: a submission's insert (pending, or rejected at once), a claim of pending trials
//! for verification, and the verdicts. Run inside the group commit of
//! [`super::writer`], which decides what shares a transaction.

use sqlx::{AssertSqlSafe, Row};
use swarm_core::verify::{Checked, Verdict};

use super::columns::{seed_i64, JsonText};
use super::kinds::{EndReason, Status, PENDING};
use super::rows::{ClaimedTrial, NewTrial, RECORD_COLUMNS};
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

/// A verification's verdict on a pending trial: what its replay found, stored as it is
/// (`Err`: why it could not be replayed at all, which rejects it).
#[derive(Debug)]
pub struct TrialVerdict {
    pub id: String,
    pub verdict: Result<Checked, String>,
}

impl TrialVerdict {
    pub fn status(&self) -> Status {
        match self.verdict {
            Ok(Checked {
                verdict: Verdict::Verified,
                ..
            }) => Status::Verified,
            _ => Status::Rejected,
        }
    }

    /// Why it was rejected; `None` when verified.
    pub fn rejection_reason(&self) -> Option<String> {
        match &self.verdict {
            Ok(Checked {
                verdict: Verdict::Verified,
                ..
            }) => None,
            Ok(Checked {
                verdict: Verdict::Rejected(mismatch),
                ..
            }) => Some(mismatch.to_string()),
            Err(why) => Some(why.clone()),
        }
    }

    /// What the replay found beside the verdict (a rejected trial's: nothing): a verified
    /// abandoned trial's end (kept as claimed if `None`), and its score where its game's
    /// measure is not a time, and its final state's hash (16 hex digits, as downloads show it).
    fn findings(&self) -> (Option<EndReason>, Option<f64>, Option<String>) {
        match &self.verdict {
            Ok(c) => (c.end_reason, c.score, c.final_hash.map(swarm_core::hash::format_hash)),
            Err(_) => (None, None, None),
        }
    }
}

/// A claim on pending trials for verification: who, until when (a lease), how many, and
/// the time now (claims that expired before it are taken again); people's trials only, or
/// AI trials too.
pub struct Claim {
    pub by: String,
    pub until: String,
    pub now: String,
    pub limit: i64,
    /// Most simulated ticks the claimed trials' logs may add up to (the first trial is
    /// taken whatever its length), so a claim's replays end inside its lease.
    pub max_ticks: u64,
    pub people_only: bool,
}

pub async fn insert(tx: &mut Tx, t: &NewTrial) -> Result<Written, sqlx::Error> {
    // ON CONFLICT: the primary key is the trial id, so the database decides which of two
    // racing submissions of one trial is stored; the other learns it is a repeat.
    let done = sqlx::query(
        "INSERT INTO trials (id, participant_id, game, variant, parameter, seed, outcome, completion_ticks, \
         input_log, user_agent, source, controller, status, created_at, end_reason, client_ticks_per_second, \
         client_frames_per_second, definition_version, rejection_reason, started_at) \
         VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14, $15, $16, $17, $18, $19, $20) \
         ON CONFLICT (id) DO NOTHING",
    )
    .bind(&t.id)
    .bind(&t.participant_id)
    .bind(t.game)
    .bind(t.variant)
    .bind(JsonText(&t.record.parameter))
    .bind(seed_i64(t.record.seed))
    .bind(t.record.outcome.as_str())
    .bind(i64::from(t.record.completion_ticks))
    .bind(JsonText(&t.record.input))
    .bind(&t.user_agent)
    .bind(t.origin.as_str())
    .bind(&t.controller)
    .bind(t.status().as_str())
    .bind(&t.created_at)
    .bind(t.record.end_reason.map(EndReason::as_str))
    .bind(t.diagnostics.ticks_per_second)
    .bind(t.diagnostics.frames_per_second)
    .bind(&t.definition_version)
    .bind(&t.rejected)
    .bind(&t.started_at)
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
    Ok(Written::Inserted)
}

pub async fn judge(tx: &mut Tx, verdicts: &[TrialVerdict]) -> Result<(), sqlx::Error> {
    for v in verdicts {
        let status = v.status();
        let (end_reason, score, final_hash) = v.findings();
        // Only a pending row changes: a verdict is given once. A verified trial takes the
        // next `verified_seq`, by which the results pick it up; the numbers follow the commits
        // (SQLite's one writer; on PostgreSQL the advisory lock the writer takes, held to the
        // commit, orders the servers' verdict transactions). The `IS NOT NULL` lets the
        // maximum come off the partial index instead of a scan of every trial.
        sqlx::query(AssertSqlSafe(format!(
            "UPDATE trials SET status = $1, rejection_reason = $2, verified_seq = CASE WHEN $3 = 1 \
             THEN (SELECT COALESCE(MAX(verified_seq), 0) + 1 FROM trials WHERE verified_seq IS NOT NULL) END, \
             end_reason = COALESCE($5, end_reason), score = $6, final_hash = $7 WHERE id = $4 AND {PENDING}"
        )))
        .bind(status.as_str())
        .bind(v.rejection_reason())
        .bind(i64::from(status == Status::Verified))
        .bind(&v.id)
        .bind(end_reason.map(EndReason::as_str))
        .bind(score)
        .bind(final_hash)
        .execute(&mut **tx)
        .await?;
    }
    Ok(())
}

/// The claim's statements: pending trials nobody holds, people's before AI trials (a
/// person waits for a verdict, a held level and a completion code; an AI trial's viewer
/// has seen its run), oldest first, marked as this server's until the lease ends; those
/// beyond the claim's ticks are let go again in the same transaction. They come back as
/// [`ClaimedTrial`]s. On PostgreSQL the rows another server's claim has locked in a
/// transaction not yet committed are skipped (`FOR UPDATE SKIP LOCKED`), so two servers
/// never claim one trial; the outer condition rechecks what the lock found. The first
/// statement writes: a SQLite transaction that read first could not then write after
/// another connection's commit.
pub async fn take_claim(tx: &mut Tx, backend: Backend, claim: &Claim) -> Result<Vec<ClaimedTrial>, sqlx::Error> {
    let sql = format!(
        "UPDATE trials SET claimed_by = $1, claim_expires_at = $2 WHERE {PENDING} AND id IN \
         (SELECT id FROM trials WHERE {PENDING} AND (claim_expires_at IS NULL OR claim_expires_at < $3){} \
         ORDER BY CASE WHEN controller IS NULL THEN 0 ELSE 1 END, created_at, id LIMIT $4{}) \
         RETURNING {}, created_at, {RECORD_COLUMNS}",
        if claim.people_only {
            " AND controller IS NULL"
        } else {
            ""
        },
        backend.skip_locked(),
        ClaimedTrial::COLUMNS,
    );
    let rows = sqlx::query(AssertSqlSafe(sql))
        .bind(&claim.by)
        .bind(&claim.until)
        .bind(&claim.now)
        .bind(claim.limit)
        .fetch_all(&mut **tx)
        .await?;
    let mut claimed = Vec::with_capacity(rows.len());
    for row in &rows {
        claimed.push((row.try_get::<String, _>("created_at")?, ClaimedTrial::from_row(row)?));
    }
    // RETURNING keeps no order: the claim's order again, people first.
    claimed.sort_by(|(a_at, a), (b_at, b)| {
        (a.controller.is_some(), a_at, &a.id).cmp(&(b.controller.is_some(), b_at, &b.id))
    });
    let ticks: Vec<u64> = claimed
        .iter()
        .map(|(_, t)| t.record.as_ref().map_or(0, |r| r.input.ticks()))
        .collect();
    let kept = within_ticks(&ticks, claim.max_ticks);
    let released: Vec<String> = claimed.drain(kept..).map(|(_, t)| t.id).collect();
    if !released.is_empty() {
        let placeholders: Vec<String> = (1..=released.len()).map(|i| format!("${i}")).collect();
        let mut query = sqlx::query(AssertSqlSafe(format!(
            "UPDATE trials SET claimed_by = NULL, claim_expires_at = NULL WHERE id IN ({})",
            placeholders.join(", ")
        )));
        for id in &released {
            query = query.bind(id);
        }
        query.execute(&mut **tx).await?;
    }
    Ok(claimed.into_iter().map(|(_, t)| t).collect())
}

/// How many of the first trials (of these log lengths) add up to at most `max_ticks`: the
/// first whatever its length (a row that does not read costs nothing: its trial is
/// rejected unreplayed).
fn within_ticks(ticks: &[u64], max_ticks: u64) -> usize {
    let mut total = 0u64;
    for (kept, t) in ticks.iter().enumerate() {
        total = total.saturating_add(*t);
        if total > max_ticks && kept > 0 {
            return kept;
        }
    }
    ticks.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_claim_takes_trials_up_to_its_ticks_and_always_one() {
        let ticks = [600, 54_000, 600];
        assert_eq!(within_ticks(&ticks, 55_000), 2);
        assert_eq!(within_ticks(&ticks, 1_000), 1);
        assert_eq!(within_ticks(&ticks[1..], 1_000), 1, "a long first trial alone");
        assert_eq!(within_ticks(&ticks, 1_000_000), 3);
        assert_eq!(within_ticks(&[], 1), 0);
    }
}
