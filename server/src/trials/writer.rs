//! Group commit of submitted trials and of verification verdicts (the statements are
//! [`super::writes`]). SQLite has one writer and,
//! with `synchronous=FULL`, one fsync per commit, so a transaction per submission caps the
//! site at the disk's fsyncs per second (about a thousand here), and writers that wait for
//! each other's lock sleep in SQLite's busy handler (up to 100 ms a time). Instead one task
//! does these writes: it takes every job waiting at that moment (submitted trials, batches
//! of verdicts), runs them in one transaction and commits once; each submission is answered
//! only after the commit that holds its row, so an acknowledged trial is still on disk before
//! its acknowledgement. Under light load a batch is one job (no waiting for company); under
//! heavy load it grows while the previous commit runs.

use tokio::sync::{mpsc, oneshot};

use super::rows::{ClaimedTrial, NewTrial};
use super::writes::{self, Claim, TrialVerdict, Written};
use crate::db::{Backend, Store};

/// Jobs committed together at most (a bound on one transaction's work and latency).
const MAX_BATCH: usize = 512;
/// Submissions waiting for the writer before new ones wait for room.
const QUEUE: usize = 4096;

/// Where a job's result goes.
type Answer<T> = oneshot::Sender<Result<T, sqlx::Error>>;

enum Job {
    Insert(Box<NewTrial>, Answer<Written>),
    Verdicts(Vec<TrialVerdict>, Answer<()>),
    Claim(Claim, Answer<Vec<ClaimedTrial>>),
}

/// The handle the submissions and the verification hold.
#[derive(Clone)]
pub struct TrialWriter {
    queue: mpsc::Sender<Job>,
}

impl TrialWriter {
    /// Starts the writer task on `store`. It ends when the last handle is dropped, after
    /// committing what it holds.
    pub fn spawn(store: Store) -> Self {
        let (queue, jobs) = mpsc::channel(QUEUE);
        tokio::spawn(write_batches(store, jobs));
        Self { queue }
    }

    /// Stores `trial`; returns once it is committed (or found already stored).
    pub async fn insert(&self, trial: NewTrial) -> Result<Written, sqlx::Error> {
        self.ask(|reply| Job::Insert(Box::new(trial), reply)).await
    }

    /// Claims up to `claim.limit` pending trials that no server holds (in submission order)
    /// and returns them, typed. Through the writer, so that SQLite still has one writing
    /// connection.
    pub async fn claim(&self, claim: Claim) -> Result<Vec<ClaimedTrial>, sqlx::Error> {
        self.ask(|reply| Job::Claim(claim, reply)).await
    }

    /// Stores verdicts on pending trials (a trial already judged keeps its verdict); returns
    /// once they are committed.
    pub async fn record_verdicts(&self, verdicts: Vec<TrialVerdict>) -> Result<(), sqlx::Error> {
        self.ask(|reply| Job::Verdicts(verdicts, reply)).await
    }

    /// Queues the job `job` makes of its reply and waits for the reply.
    async fn ask<T>(&self, job: impl FnOnce(Answer<T>) -> Job) -> Result<T, sqlx::Error> {
        let (reply, answer) = oneshot::channel();
        self.queue.send(job(reply)).await.map_err(|_| sqlx::Error::PoolClosed)?;
        answer.await.map_err(|_| sqlx::Error::PoolClosed)?
    }
}

/// What a job's statements gave, before the commit.
enum Done {
    Insert(Result<Written, sqlx::Error>),
    Verdicts(Result<(), sqlx::Error>),
    Claim(Result<Vec<ClaimedTrial>, sqlx::Error>),
}

async fn write_batches(store: Store, mut jobs: mpsc::Receiver<Job>) {
    let mut batch = Vec::with_capacity(MAX_BATCH);
    while jobs.recv_many(&mut batch, MAX_BATCH).await > 0 {
        let done = write_group(&store, &batch).await;
        for (job, result) in batch.drain(..).zip(done) {
            // A submitter that gave up (its request timed out) no longer listens.
            match (job, result) {
                (Job::Insert(_, reply), Done::Insert(r)) => {
                    let _ = reply.send(r);
                }
                (Job::Verdicts(_, reply), Done::Verdicts(r)) => {
                    let _ = reply.send(r);
                }
                (Job::Claim(_, reply), Done::Claim(r)) => {
                    let _ = reply.send(r);
                }
                _ => unreachable!("results are in the order of the jobs"),
            }
        }
    }
}

/// Runs `batch` in one transaction. A statement that fails (a constraint) fails alone: SQLite
/// rolls back that statement only, but PostgreSQL aborts the whole transaction, so there the
/// batch is rolled back and each job runs in a transaction of its own.
async fn write_group(store: &Store, batch: &[Job]) -> Vec<Done> {
    let done = write(store, batch).await;
    let failed = |d: &Done| matches!(d, Done::Insert(Err(_)) | Done::Verdicts(Err(_)) | Done::Claim(Err(_)));
    if store.backend == Backend::Postgres && batch.len() > 1 && done.iter().any(failed) {
        let mut alone = Vec::with_capacity(batch.len());
        for job in batch {
            alone.extend(write(store, std::slice::from_ref(job)).await);
        }
        return alone;
    }
    done
}

/// Runs `batch` in one transaction; the result of each job, all errors when the
/// transaction itself fails (then nothing of it is stored).
async fn write(store: &Store, batch: &[Job]) -> Vec<Done> {
    let failed = |e: &sqlx::Error| -> Vec<Done> {
        batch
            .iter()
            .map(|job| match job {
                Job::Insert(..) => Done::Insert(Err(copy_error(e))),
                Job::Verdicts(..) => Done::Verdicts(Err(copy_error(e))),
                Job::Claim(..) => Done::Claim(Err(copy_error(e))),
            })
            .collect()
    };
    let mut tx = match store.pool.begin().await {
        Ok(tx) => tx,
        Err(e) => return failed(&e),
    };
    let verifies = batch.iter().any(|job| matches!(job, Job::Verdicts(..)));
    if let (true, Some(lock)) = (verifies, store.backend.verified_seq_lock()) {
        if let Err(e) = sqlx::query(lock).execute(&mut *tx).await {
            return failed(&e);
        }
    }
    let mut results = Vec::with_capacity(batch.len());
    for job in batch {
        results.push(match job {
            Job::Insert(t, _) => Done::Insert(writes::insert(&mut tx, t).await),
            Job::Verdicts(verdicts, _) => Done::Verdicts(writes::judge(&mut tx, verdicts).await),
            Job::Claim(claim, _) => Done::Claim(writes::take_claim(&mut tx, store.backend, claim).await),
        });
    }
    match tx.commit().await {
        Ok(()) => results,
        Err(e) => failed(&e),
    }
}

/// sqlx errors are not `Clone`; every row of a failed transaction gets its text.
fn copy_error(e: &sqlx::Error) -> sqlx::Error {
    match e {
        // Overload stays overload (a 503 the client retries).
        sqlx::Error::PoolTimedOut => sqlx::Error::PoolTimedOut,
        e => sqlx::Error::Protocol(format!("the batch's transaction failed: {e}")),
    }
}
