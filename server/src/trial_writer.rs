//! Group commit of submitted trials and of verification verdicts. SQLite has one writer and,
//! with `synchronous=FULL`, one fsync per commit, so a transaction per submission caps the
//! site at the disk's fsyncs per second (about a thousand here), and writers that wait for
//! each other's lock sleep in SQLite's busy handler (up to 100 ms a time). Instead one task
//! does these writes: it takes every job waiting at that moment (submitted trials, batches
//! of verdicts), runs them in one transaction and commits once; each submission is answered
//! only after the commit that holds its row, so an acknowledged trial is still on disk before
//! its acknowledgement. Under light load a batch is one job (no waiting for company); under
//! heavy load it grows while the previous commit runs.

use tokio::sync::{mpsc, oneshot};

use sqlx::any::AnyRow;
use sqlx::AssertSqlSafe;

use crate::db::{Backend, Store};

/// Jobs committed together at most (a bound on one transaction's work and latency).
const MAX_BATCH: usize = 512;
/// Submissions waiting for the writer before new ones wait for room.
const QUEUE: usize = 4096;

/// A row of `trials` as submitted (status `pending`).
pub struct NewTrial {
    pub id: String,
    pub participant_id: String,
    pub game: &'static str,
    pub variant: &'static str,
    pub parameter: String,
    pub seed: i64,
    pub outcome: &'static str,
    pub completion_ticks: i64,
    pub input_log: String,
    pub user_agent: Option<String>,
    pub source: &'static str,
    pub controller: Option<String>,
    pub created_at: String,
}

/// What became of a row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Written {
    /// Inserted and committed.
    Inserted,
    /// A trial with this id was already stored (this one or an earlier submission of it).
    AlreadyStored,
}

/// A verification's verdict on a pending trial: its id, `verified` or `rejected`, and why.
pub struct TrialVerdict {
    pub id: String,
    pub status: &'static str,
    pub reason: Option<String>,
}

/// A claim on pending trials for verification: who, until when (a lease), how many, and
/// the time now (claims that expired before it are taken again).
pub struct Claim {
    pub by: String,
    pub until: String,
    pub now: String,
    pub limit: i64,
}

type Reply = oneshot::Sender<Result<Written, sqlx::Error>>;

enum Job {
    Insert(Box<NewTrial>, Reply),
    Verdicts(Vec<TrialVerdict>, oneshot::Sender<Result<(), sqlx::Error>>),
    Claim(Claim, oneshot::Sender<Result<Vec<AnyRow>, sqlx::Error>>),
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
        let (reply, answer) = oneshot::channel();
        self.queue
            .send(Job::Insert(Box::new(trial), reply))
            .await
            .map_err(|_| sqlx::Error::PoolClosed)?;
        answer.await.map_err(|_| sqlx::Error::PoolClosed)?
    }

    /// Claims up to `claim.limit` pending trials that no server holds (in submission order)
    /// and returns them, with the columns a verification reads. Through the writer, so that
    /// SQLite still has one writing connection.
    pub async fn claim(&self, claim: Claim) -> Result<Vec<AnyRow>, sqlx::Error> {
        let (reply, answer) = oneshot::channel();
        self.queue
            .send(Job::Claim(claim, reply))
            .await
            .map_err(|_| sqlx::Error::PoolClosed)?;
        answer.await.map_err(|_| sqlx::Error::PoolClosed)?
    }

    /// Stores verdicts on pending trials (a trial already judged keeps its verdict); returns
    /// once they are committed.
    pub async fn record_verdicts(&self, verdicts: Vec<TrialVerdict>) -> Result<(), sqlx::Error> {
        let (reply, answer) = oneshot::channel();
        self.queue
            .send(Job::Verdicts(verdicts, reply))
            .await
            .map_err(|_| sqlx::Error::PoolClosed)?;
        answer.await.map_err(|_| sqlx::Error::PoolClosed)?
    }
}

/// What a job's statements gave, before the commit.
enum Done {
    Insert(Result<Written, sqlx::Error>),
    Verdicts(Result<(), sqlx::Error>),
    Claim(Result<Vec<AnyRow>, sqlx::Error>),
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
            Job::Insert(t, _) => Done::Insert(insert(&mut tx, t).await),
            Job::Verdicts(verdicts, _) => Done::Verdicts(judge(&mut tx, verdicts).await),
            Job::Claim(claim, _) => Done::Claim(take_claim(&mut tx, store.backend, claim).await),
        });
    }
    match tx.commit().await {
        Ok(()) => results,
        Err(e) => failed(&e),
    }
}

type Tx = sqlx::Transaction<'static, sqlx::Any>;

async fn insert(tx: &mut Tx, t: &NewTrial) -> Result<Written, sqlx::Error> {
    // ON CONFLICT: the primary key is the trial id, so the database decides which of two
    // racing submissions of one trial is stored; the other learns it is a repeat.
    let done = sqlx::query(
        "INSERT INTO trials (id, participant_id, game, variant, parameter, seed, outcome, completion_ticks, \
         input_log, user_agent, source, controller, status, created_at) \
         VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, 'pending', $13) ON CONFLICT (id) DO NOTHING",
    )
    .bind(&t.id)
    .bind(&t.participant_id)
    .bind(t.game)
    .bind(t.variant)
    .bind(&t.parameter)
    .bind(t.seed)
    .bind(t.outcome)
    .bind(t.completion_ticks)
    .bind(&t.input_log)
    .bind(&t.user_agent)
    .bind(t.source)
    .bind(&t.controller)
    .bind(&t.created_at)
    .execute(&mut **tx)
    .await?;
    Ok(if done.rows_affected() == 1 {
        Written::Inserted
    } else {
        Written::AlreadyStored
    })
}

async fn judge(tx: &mut Tx, verdicts: &[TrialVerdict]) -> Result<(), sqlx::Error> {
    for v in verdicts {
        // Only a pending row changes: a verdict is given once. A verified trial takes the
        // next `verified_seq`, by which the results pick it up; the numbers follow the commits
        // (SQLite's one writer; on PostgreSQL the advisory lock taken above, held to the
        // commit, orders the servers' verdict transactions). The `IS NOT NULL` lets the
        // maximum come off the partial index instead of a scan of every trial.
        sqlx::query(
            "UPDATE trials SET status = $1, rejection_reason = $2, verified_seq = CASE WHEN $1 = 'verified' \
             THEN (SELECT COALESCE(MAX(verified_seq), 0) + 1 FROM trials WHERE verified_seq IS NOT NULL) END WHERE id = $3 AND status = 'pending'",
        )
        .bind(v.status)
        .bind(&v.reason)
        .bind(&v.id)
        .execute(&mut **tx)
        .await?;
    }
    Ok(())
}

/// The claim's statement: pending trials nobody holds, oldest first, marked as this
/// server's until the lease ends. On PostgreSQL the rows another server's claim has locked
/// in a transaction not yet committed are skipped (`FOR UPDATE SKIP LOCKED`), so two
/// servers never claim one trial; the outer `status` test rechecks what the lock found.
async fn take_claim(tx: &mut Tx, backend: Backend, claim: &Claim) -> Result<Vec<AnyRow>, sqlx::Error> {
    let sql = format!(
        "UPDATE trials SET claimed_by = $1, claim_expires_at = $2 WHERE status = 'pending' AND id IN \
         (SELECT id FROM trials WHERE status = 'pending' AND (claim_expires_at IS NULL OR claim_expires_at < $3) \
         ORDER BY created_at, id LIMIT $4{}) \
         RETURNING id, game, variant, parameter, seed, input_log, outcome, completion_ticks",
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

/// sqlx errors are not `Clone`; every row of a failed transaction gets its text.
fn copy_error(e: &sqlx::Error) -> sqlx::Error {
    match e {
        // Overload stays overload (a 503 the client retries).
        sqlx::Error::PoolTimedOut => sqlx::Error::PoolTimedOut,
        e => sqlx::Error::Protocol(format!("the batch's transaction failed: {e}")),
    }
}
