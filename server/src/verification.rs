//! Replay verification off the request path: a task takes pending trials from the
//! database in submission order, re-simulates each with `swarm_core::verify` on the
//! blocking pool (at most `workers` at once, the cores by default), and stores the verdict.
//! The database is the queue, so nothing is lost on a crash or restart: whatever is still
//! pending at start is verified then. Verdicts are stored through the one writer
//! ([`TrialWriter`]), a batch at a time. Submissions wake the task; a periodic look covers a
//! wake-up that raced with an empty queue. At shutdown the task starts no new verification,
//! stores the verdicts of those running, and stops; the rest stay pending, on disk.

use std::sync::Arc;
use std::time::Duration;

use sqlx::sqlite::SqliteRow;
use sqlx::{Row, SqlitePool};
use swarm_core::record::{Outcome, TrialRecord};
use swarm_core::verify::{verify, Verdict};
use tokio::sync::{watch, Notify, Semaphore};
use tokio::task::JoinHandle;

use crate::trial_writer::{TrialVerdict, TrialWriter};

/// Trials read per round.
const BATCH: i64 = 64;
/// Longest sleep with an empty queue before looking again.
const IDLE_LOOK: Duration = Duration::from_secs(2);

/// The handle the request handlers hold: they only wake the worker.
#[derive(Default)]
pub struct Verifier {
    wake: Notify,
}

impl Verifier {
    /// A trial was submitted: verify it soon.
    pub fn wake(&self) {
        self.wake.notify_one();
    }
}

/// Starts the worker with `workers` concurrent verifications (0: none, trials stay pending,
/// for a server that leaves verification to others or for tests). It stops when `stop`
/// turns true; await the handle to know its last verdict is stored.
pub fn spawn(
    pool: SqlitePool,
    writer: TrialWriter,
    verifier: Arc<Verifier>,
    workers: usize,
    mut stop: watch::Receiver<bool>,
) -> JoinHandle<()> {
    tokio::spawn(async move {
        if workers == 0 {
            return;
        }
        let permits = Arc::new(Semaphore::new(workers));
        while !*stop.borrow() {
            match verify_batch(&pool, &writer, &permits, &stop).await {
                Ok(0) => {
                    tokio::select! {
                        _ = tokio::time::timeout(IDLE_LOOK, verifier.wake.notified()) => {}
                        _ = stop.changed() => {}
                    }
                }
                Ok(_) => {}
                Err(e) => {
                    tracing::error!("verification: {e}");
                    tokio::select! {
                        () = tokio::time::sleep(IDLE_LOOK) => {}
                        _ = stop.changed() => {}
                    }
                }
            }
        }
        tracing::info!("verification stopped; trials not yet verified stay pending");
    })
}

/// The verdict on a stored trial: its status and, when rejected, why.
fn judge(record: Result<TrialRecord, String>) -> (&'static str, Option<String>) {
    let record = match record {
        Ok(r) => r,
        Err(e) => return ("rejected", Some(format!("the stored trial does not parse: {e}"))),
    };
    match verify(&record) {
        Ok(Verdict::Verified) => ("verified", None),
        Ok(Verdict::Rejected(mismatch)) => ("rejected", Some(mismatch.to_string())),
        Err(e) => ("rejected", Some(e.to_string())),
    }
}

/// The record a stored row holds (the server wrote it from a validated record, so an error
/// here means the row was changed behind its back).
fn stored_record(row: &SqliteRow) -> Result<TrialRecord, String> {
    let text = |column: &str| row.try_get::<String, _>(column).map_err(|e| e.to_string());
    let number = |column: &str| row.try_get::<i64, _>(column).map_err(|e| e.to_string());
    let outcome = text("outcome")?;
    Ok(TrialRecord {
        game: text("game")?,
        variant: Some(text("variant")?),
        parameter: serde_json::from_str(&text("parameter")?).map_err(|e| format!("parameter: {e}"))?,
        seed: u64::try_from(number("seed")?).map_err(|e| format!("seed: {e}"))?,
        input: serde_json::from_str(&text("input_log")?).map_err(|e| format!("input log: {e}"))?,
        outcome: Outcome::from_name(&outcome).ok_or_else(|| format!("unknown outcome {outcome:?}"))?,
        completion_ticks: u32::try_from(number("completion_ticks")?).map_err(|e| format!("completion_ticks: {e}"))?,
    })
}

/// Verifies up to [`BATCH`] pending trials, fewer when `stop` turns true; returns how many
/// it started.
async fn verify_batch(
    pool: &SqlitePool,
    writer: &TrialWriter,
    permits: &Arc<Semaphore>,
    stop: &watch::Receiver<bool>,
) -> Result<usize, sqlx::Error> {
    let rows = sqlx::query(
        "SELECT id, game, variant, parameter, seed, input_log, outcome, completion_ticks FROM trials \
         WHERE status = 'pending' ORDER BY rowid LIMIT ?",
    )
    .bind(BATCH)
    .fetch_all(pool)
    .await?;
    let trials = rows
        .iter()
        .map(|r| Ok((r.try_get::<String, _>("id")?, stored_record(r))))
        .collect::<Result<Vec<_>, sqlx::Error>>()?;
    let mut n = 0;
    let mut running = tokio::task::JoinSet::new();
    for (id, record) in trials {
        let permit = Arc::clone(permits)
            .acquire_owned()
            .await
            .expect("the semaphore is never closed");
        if *stop.borrow() {
            break;
        }
        n += 1;
        running.spawn_blocking(move || {
            let verdict = judge(record);
            drop(permit);
            (id, verdict)
        });
    }
    let mut verdicts = Vec::with_capacity(n);
    while let Some(done) = running.join_next().await {
        verdicts.push(done.expect("a verification does not panic"));
    }
    // The batch's verdicts go to the one writer, committed with whatever else is waiting.
    let stored = verdicts
        .iter()
        .map(|(id, (status, reason))| TrialVerdict {
            id: id.clone(),
            status,
            reason: reason.clone(),
        })
        .collect();
    writer.record_verdicts(stored).await?;
    for (id, (status, _)) in &verdicts {
        if *status == "rejected" {
            tracing::warn!(trial = %id, "trial rejected by replay verification");
        }
    }
    Ok(n)
}
