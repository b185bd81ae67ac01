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

use sqlx::AnyPool;
use tokio::sync::{watch, Notify, Semaphore};
use tokio::task::JoinHandle;

use crate::timestamp;
use crate::trials::judge;
use crate::trials::kinds::Status;
use crate::trials::writer::TrialWriter;
use crate::trials::writes::Claim;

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
    let claim = Claim {
        by: verifier.id.clone(),
        until: timestamp::format(now + lease),
        now: timestamp::format(now),
        limit: i64::try_from(workers * CLAIM_PER_WORKER).unwrap_or(i64::MAX),
    };
    let replays = judge::claim(pool, writer, claim).await?;
    let n = replays.len();
    let mut running = tokio::task::JoinSet::new();
    for replay in replays {
        let permit = Arc::clone(permits)
            .acquire_owned()
            .await
            .expect("the semaphore is never closed");
        running.spawn_blocking(move || {
            let verdict = judge::judge(replay);
            drop(permit);
            verdict
        });
    }
    let mut verdicts = Vec::with_capacity(n);
    while let Some(done) = running.join_next().await {
        verdicts.push(done.expect("a verification does not panic"));
    }
    let rejected: Vec<String> = verdicts
        .iter()
        .filter(|v| v.status() == Status::Rejected)
        .map(|v| v.id.clone())
        .collect();
    // The batch's verdicts go to the one writer, committed with whatever else is waiting.
    writer.record_verdicts(verdicts).await?;
    verifier.verified.fetch_add(n as u64, Ordering::Relaxed);
    for id in &rejected {
        tracing::warn!(trial = %id, "trial rejected by replay verification");
    }
    Ok(n)
}
