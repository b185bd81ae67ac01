//! Replay verification off the request path: a task claims pending trials from the
//! database whenever one of its `workers` (the cores by default) is free, a worker's share
//! at a time (a few trials, bounded by their ticks), re-simulates each with `swarm_core::verify` on the blocking pool, and stores the verdict.
//! People's trials are claimed before AI trials, and AI trials get at most all workers but
//! one, so a flood of long AI replays leaves a worker for the next person's trial. The
//! database is the queue, so nothing is lost on a crash or restart: whatever is still
//! pending at start is verified then. Several servers on one store share the queue: a claim
//! marks a trial as one server's for a lease (`--verify-lease-seconds`), no other server
//! takes it meanwhile, and the claims of a server that died are taken again when their
//! lease has passed. A claim holds at most about one time-limit trial's ticks (a longer
//! trial alone), whose replays end well inside the lease, so no trial is verified twice by
//! a live server. Claims and verdicts are written through the one writer
//! ([`TrialWriter`]). Submissions and finished replays wake the task; a periodic look
//! covers a wake-up that raced with an empty queue (and another server's submissions).
//! A replay that panics rejects its trial, saying so, and the task goes on. At shutdown the
//! task claims nothing more, lets the replays running finish and store their verdicts, and
//! stops; the rest stay pending, on disk.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Duration;

use sqlx::AnyPool;
use tokio::sync::{watch, Notify, OwnedSemaphorePermit, Semaphore};
use tokio::task::{JoinHandle, JoinSet};

use crate::timestamp;
use crate::trials::judge::{self, Replay};
use crate::trials::kinds::Status;
use crate::trials::writer::TrialWriter;
use crate::trials::writes::{Claim, TrialVerdict};

/// Most trials a worker claims at once.
const CLAIM_TRIALS: i64 = 16;
/// Most simulated ticks a worker claims at once (a longer trial is claimed alone): about one
/// trial at a 900 s time limit, which replays in under 30 s at 500 robots in a release build
/// (45 s in a test build), well inside the 120 s lease, while a person's short trials are
/// claimed many at a time (a claim is a commit).
const CLAIM_TICKS: u64 = 60_000;
/// Longest sleep with an empty queue before looking again.
const IDLE_LOOK: Duration = Duration::from_secs(2);

/// The handle the request handlers hold: they only wake the worker.
pub struct Verifier {
    wake: Notify,
    /// Who this server is in its claims: the host, the process and a random part.
    pub id: String,
    /// Verifications this process has run (its verdicts stored), for /healthz.
    pub verified: AtomicU64,
    /// Whether the verification task is running (it stops only at shutdown), for /healthz.
    running: AtomicBool,
}

impl Default for Verifier {
    fn default() -> Self {
        let host = std::fs::read_to_string("/etc/hostname").unwrap_or_default();
        let random = uuid::Uuid::new_v4().simple().to_string();
        Self {
            wake: Notify::new(),
            id: format!("{}:{}:{}", host.trim(), std::process::id(), &random[..8]),
            verified: AtomicU64::new(0),
            running: AtomicBool::new(false),
        }
    }
}

impl Verifier {
    /// A trial was submitted: verify it soon.
    pub fn wake(&self) {
        self.wake.notify_one();
    }

    /// Whether this server is verifying trials now.
    pub fn alive(&self) -> bool {
        self.running.load(Ordering::Relaxed)
    }
}

/// Marks the task running while it lives, however it ends.
struct Running<'a>(&'a AtomicBool);

impl Drop for Running<'_> {
    fn drop(&mut self) {
        self.0.store(false, Ordering::Relaxed);
    }
}

/// Workers AI trials may take at once: all but one, so a person's trial always finds one.
fn ai_share(workers: usize) -> usize {
    workers.saturating_sub(1).max(1)
}

/// Starts the worker with `workers` concurrent verifications (0: none, trials stay pending,
/// for a server that leaves verification to others or for tests), claiming trials for
/// `lease`. It stops when `stop` turns true, after the replays it runs have stored their
/// verdicts; await the handle to know its last verdict is stored.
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
        verifier.running.store(true, Ordering::Relaxed);
        let _running = Running(&verifier.running);
        let free = Arc::new(Semaphore::new(workers));
        let ai_free = Arc::new(Semaphore::new(ai_share(workers)));
        let mut replays = JoinSet::new();
        while !*stop.borrow() {
            while replays.try_join_next().is_some() {}
            let worker = tokio::select! {
                permit = Arc::clone(&free).acquire_owned() => permit.expect("the semaphore is never closed"),
                _ = stop.changed() => break,
            };
            // With every AI share taken, only a person's trial is claimed.
            let ai = Arc::clone(&ai_free).try_acquire_owned().ok();
            match claim(&pool, &writer, &verifier, lease, ai.is_none()).await {
                Ok(batch) if !batch.is_empty() => {
                    let ai = if batch.iter().any(Replay::by_controller) {
                        ai
                    } else {
                        None
                    };
                    replays.spawn(verify(writer.clone(), Arc::clone(&verifier), batch, worker, ai));
                }
                Ok(_) => {
                    drop((worker, ai));
                    tokio::select! {
                        _ = tokio::time::timeout(IDLE_LOOK, verifier.wake.notified()) => {}
                        _ = stop.changed() => {}
                    }
                }
                Err(e) => {
                    drop((worker, ai));
                    tracing::error!("verification: {e}");
                    tokio::select! {
                        () = tokio::time::sleep(IDLE_LOOK) => {}
                        _ = stop.changed() => {}
                    }
                }
            }
        }
        while replays.join_next().await.is_some() {}
        tracing::info!("verification stopped; trials not yet verified stay pending");
    })
}

/// Claims one worker's share of the oldest pending trials (people's first; only people's
/// if `people_only`): up to [`CLAIM_TRIALS`] trials of [`CLAIM_TICKS`] ticks in all.
async fn claim(
    pool: &AnyPool,
    writer: &TrialWriter,
    verifier: &Verifier,
    lease: Duration,
    people_only: bool,
) -> Result<Vec<Replay>, sqlx::Error> {
    let now = time::OffsetDateTime::now_utc();
    let claim = Claim {
        by: verifier.id.clone(),
        until: timestamp::format(now + lease),
        now: timestamp::format(now),
        limit: CLAIM_TRIALS,
        max_ticks: CLAIM_TICKS,
        people_only,
    };
    judge::claim(pool, writer, claim).await
}

/// Replays one worker's claimed trials in turn on the blocking pool, holding the worker
/// (and the AI share) until the last replay ends; each verdict is stored as it comes (a
/// person's first trial does not wait for the rest), all of them before this returns.
async fn verify(
    writer: TrialWriter,
    verifier: Arc<Verifier>,
    batch: Vec<Replay>,
    worker: OwnedSemaphorePermit,
    ai: Option<OwnedSemaphorePermit>,
) {
    let mut stored = JoinSet::new();
    for replay in batch {
        let id = replay.id.clone();
        let judged = move || {
            #[cfg(debug_assertions)]
            failpoint(&replay);
            judge::judge(replay)
        };
        match tokio::task::spawn_blocking(move || caught(id, judged)).await {
            Ok(verdict) => {
                stored.spawn(store(writer.clone(), Arc::clone(&verifier), verdict));
            }
            // Only a panic outside the replay itself; the trial's claim runs out and it is
            // claimed again.
            Err(e) => tracing::error!("verification task failed: {e}"),
        }
    }
    drop((worker, ai));
    verifier.wake();
    while stored.join_next().await.is_some() {}
}

async fn store(writer: TrialWriter, verifier: Arc<Verifier>, verdict: TrialVerdict) {
    let (id, rejected) = (verdict.id.clone(), verdict.status() == Status::Rejected);
    match writer.record_verdicts(vec![verdict]).await {
        Ok(()) => {
            verifier.verified.fetch_add(1, Ordering::Relaxed);
            if rejected {
                tracing::warn!(trial = %id, "trial rejected by replay verification");
            }
        }
        // It stays pending: claimed again when the lease has passed.
        Err(e) => tracing::error!(trial = %id, "verification: the verdict was not stored: {e}"),
    }
}

/// The verdict `judge` gives on trial `id`, or, if it panics, a rejection saying so (the
/// panic is logged): one trial's failing replay costs that trial, not the verifier.
fn caught(id: String, judge: impl FnOnce() -> TrialVerdict) -> TrialVerdict {
    match catch_unwind(AssertUnwindSafe(judge)) {
        Ok(verdict) => verdict,
        Err(panic) => {
            let message = panic
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "no message".to_owned());
            tracing::error!(trial = %id, "the replay panicked: {message}");
            TrialVerdict {
                id,
                verdict: Err(format!(
                    "the replay failed (the server's error, not the record's): {message}"
                )),
            }
        }
    }
}

/// Debug builds only (the ones `cargo test` runs): the replay of a trial whose seed
/// `SWARMCONTROL_TEST_PANIC_ON_SEED` names panics, so a test can show against the real
/// binary that a panicking replay costs its trial alone (docs/testing.md). A release build,
/// the one `scripts/serve` and a deployment run, has no such switch.
#[cfg(debug_assertions)]
fn failpoint(replay: &Replay) {
    let Ok(seed) = std::env::var("SWARMCONTROL_TEST_PANIC_ON_SEED") else {
        return;
    };
    if let Ok((record, ..)) = &replay.input {
        if seed.parse() == Ok(record.seed) {
            panic!("SWARMCONTROL_TEST_PANIC_ON_SEED={seed}");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_replay_that_panics_rejects_its_trial_saying_so() {
        let verdict = caught("t".into(), || panic!("index out of bounds"));
        assert_eq!(verdict.id, "t");
        assert_eq!(verdict.status(), Status::Rejected);
        assert_eq!(
            verdict.rejection_reason().as_deref(),
            Some("the replay failed (the server's error, not the record's): index out of bounds")
        );
        let formatted = caught("u".into(), || panic!("{} robots", 3));
        assert!(formatted.rejection_reason().unwrap().ends_with(": 3 robots"));
    }

    #[test]
    fn a_replay_that_returns_keeps_its_verdict() {
        let verdict = caught("t".into(), || TrialVerdict {
            id: "t".into(),
            verdict: Err("unknown controller".into()),
        });
        assert_eq!(verdict.rejection_reason().as_deref(), Some("unknown controller"));
    }

    #[test]
    fn ai_trials_leave_a_worker_for_people_when_there_are_two() {
        assert_eq!([1, 2, 4, 8].map(ai_share), [1, 1, 3, 7]);
    }
}
