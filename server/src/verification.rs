//! Replay verification off the request path: a task claims pending trials from the
//! database in submission order, a few per worker at a time, re-simulates each with
//! `swarm_core::verify` on the blocking pool (at most `workers` at once, the cores by
//! default), and stores the verdict. The database is the queue, so nothing is lost on a
//! crash or restart: whatever is still pending at start is verified then. Several servers
//! on one store share the queue: a claim marks trials as one server's for a lease
//! (`--verify-lease-seconds`), no other server takes them meanwhile, and the claims of a
//! server that died are taken again when their lease has passed. Claims and verdicts are
//! written through the one writer ([`TrialWriter`]). Submissions wake the task; a periodic
//! look covers a wake-up that raced with an empty queue (and another server's submissions).
//! At shutdown the task claims nothing more, verifies what it holds and stores those
//! verdicts, and stops; the rest stay pending, on disk.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Duration;

use sqlx::Row;
use swarm_core::controller::config::Preset;
use swarm_core::game::GameDefinition;
use swarm_core::record::{EndReason, TrialRecord};
use swarm_core::verify::{verify_ending_under, Checked, PlayedBy, Verdict};
use tokio::sync::{watch, Notify, Semaphore};
use tokio::task::JoinHandle;

use crate::trial_writer::TrialWriter;
use crate::trials::kinds::Status;
use crate::trials::rows::record_of;
use crate::trials::writes::{Claim, TrialVerdict};
use crate::{experiments, timestamp};
use sqlx::AnyPool;

/// Trials claimed per round, per worker: enough to keep the workers busy while a round's
/// verdicts are committed, few enough that a stopping server finishes its claim in seconds.
const CLAIM_PER_WORKER: usize = 4;
/// Longest sleep with an empty queue before looking again.
const IDLE_LOOK: Duration = Duration::from_secs(2);

/// The handle the request handlers hold: they only wake the worker.
pub struct Verifier {
    wake: Notify,
    /// Who this server is in its claims: the host, the process and a random part.
    pub id: String,
    /// Verifications this process has run (its verdicts stored), for /healthz.
    pub verified: AtomicU64,
}

impl Default for Verifier {
    fn default() -> Self {
        let host = std::fs::read_to_string("/etc/hostname").unwrap_or_default();
        let random = uuid::Uuid::new_v4().simple().to_string();
        Self {
            wake: Notify::new(),
            id: format!("{}:{}:{}", host.trim(), std::process::id(), &random[..8]),
            verified: AtomicU64::new(0),
        }
    }
}

impl Verifier {
    /// A trial was submitted: verify it soon.
    pub fn wake(&self) {
        self.wake.notify_one();
    }
}

/// Starts the worker with `workers` concurrent verifications (0: none, trials stay pending,
/// for a server that leaves verification to others or for tests), claiming trials for
/// `lease`. It stops when `stop` turns true, after verifying what it has claimed; await the
/// handle to know its last verdict is stored.
pub fn spawn(
    pool: AnyPool,
    writer: TrialWriter,
    verifier: Arc<Verifier>,
    workers: usize,
    lease: Duration,
    mut stop: watch::Receiver<bool>,
) -> JoinHandle<()> {
    tokio::spawn(async move {
        if workers == 0 {
            return;
        }
        let permits = Arc::new(Semaphore::new(workers));
        while !*stop.borrow() {
            match verify_batch(&pool, &writer, &verifier, &permits, workers, lease).await {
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

/// Who played a stored trial, from its `controller` column: the rules its replay applies
/// (a person's: the length limit and the idle pause; the controller's: its timeout, and its
/// NaN guard may stop it).
fn played_by(controller: Option<&str>) -> Result<PlayedBy, String> {
    match controller {
        None => Ok(PlayedBy::Person),
        Some(name) => Preset::from_name(name)
            .map(|p| PlayedBy::Controller {
                timeout_ticks: p.config().timeout_ticks,
            })
            .ok_or_else(|| format!("unknown controller {name:?}")),
    }
}

/// The verdict on a stored trial: its status, when rejected why, when verified and
/// abandoned how it ended, and its score where its game's measure is not a time.
type Judged = (Status, Option<String>, Option<EndReason>, Option<f64>);

/// The verdict on a stored trial (see [`Judged`]).
fn judge(record: Result<(TrialRecord, PlayedBy, &'static GameDefinition), String>) -> Judged {
    let (record, by, game) = match record {
        Ok(r) => r,
        Err(e) => {
            return (
                Status::Rejected,
                Some(format!("the stored trial does not parse: {e}")),
                None,
                None,
            )
        }
    };
    match verify_ending_under(game, &record, by) {
        Ok(Checked {
            verdict: Verdict::Verified,
            end_reason,
            score,
        }) => (Status::Verified, None, end_reason, score),
        Ok(Checked {
            verdict: Verdict::Rejected(mismatch),
            ..
        }) => (Status::Rejected, Some(mismatch.to_string()), None, None),
        Err(e) => (Status::Rejected, Some(e.to_string()), None, None),
    }
}

/// Claims up to [`CLAIM_PER_WORKER`] pending trials per worker, verifies them and stores
/// the verdicts; returns how many it verified.
async fn verify_batch(
    pool: &AnyPool,
    writer: &TrialWriter,
    verifier: &Verifier,
    permits: &Arc<Semaphore>,
    workers: usize,
    lease: Duration,
) -> Result<usize, sqlx::Error> {
    let now = time::OffsetDateTime::now_utc();
    let rows = writer
        .claim(Claim {
            by: verifier.id.clone(),
            until: timestamp::format(now + lease),
            now: timestamp::format(now),
            limit: i64::try_from(workers * CLAIM_PER_WORKER).unwrap_or(i64::MAX),
        })
        .await?;
    let mut trials = Vec::with_capacity(rows.len());
    for r in &rows {
        let controller: Option<String> = r.try_get("controller")?;
        let version: Option<String> = r.try_get("definition_version")?;
        let stored = match record_of(r).and_then(|record| Ok((record, played_by(controller.as_deref())?))) {
            // Verified under the definition the trial was assigned under.
            Ok((record, by)) => experiments::definition_for(pool, &record.game, version.as_deref())
                .await
                .map(|game| (record, by, game)),
            Err(e) => Err(e),
        };
        trials.push((r.try_get::<String, _>("id")?, stored));
    }
    let mut n = 0;
    let mut running = tokio::task::JoinSet::new();
    for (id, record) in trials {
        let permit = Arc::clone(permits)
            .acquire_owned()
            .await
            .expect("the semaphore is never closed");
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
        .map(|(id, (status, reason, end_reason, score))| TrialVerdict {
            id: id.clone(),
            status: *status,
            reason: reason.clone(),
            end_reason: *end_reason,
            score: *score,
        })
        .collect();
    writer.record_verdicts(stored).await?;
    verifier.verified.fetch_add(verdicts.len() as u64, Ordering::Relaxed);
    for (id, (status, ..)) in &verdicts {
        if *status == Status::Rejected {
            tracing::warn!(trial = %id, "trial rejected by replay verification");
        }
    }
    Ok(n)
}
