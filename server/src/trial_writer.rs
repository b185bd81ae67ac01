//! Group commit of submitted trials and of verification verdicts. SQLite has one writer and,
//! with `synchronous=FULL`, one fsync per commit, so a transaction per submission caps the
//! site at the disk's fsyncs per second (about a thousand here), and writers that wait for
//! each other's lock sleep in SQLite's busy handler (up to 100 ms a time). Instead one task
//! does these writes: it takes every job waiting at that moment (submitted trials, batches
//! of verdicts), runs them in one transaction and commits once; each submission is answered
//! only after the commit that holds its row, so an acknowledged trial is still on disk before
//! its acknowledgement. Under light load a batch is one job (no waiting for company); under
//! heavy load it grows while the previous commit runs.

use sqlx::SqlitePool;
use tokio::sync::{mpsc, oneshot};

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

type Reply = oneshot::Sender<Result<Written, sqlx::Error>>;

enum Job {
    Insert(Box<NewTrial>, Reply),
    Verdicts(Vec<TrialVerdict>, oneshot::Sender<Result<(), sqlx::Error>>),
}

/// The handle the submissions and the verification hold.
#[derive(Clone)]
pub struct TrialWriter {
    queue: mpsc::Sender<Job>,
}

impl TrialWriter {
    /// Starts the writer task on `pool`. It ends when the last handle is dropped, after
    /// committing what it holds.
    pub fn spawn(pool: SqlitePool) -> Self {
        let (queue, jobs) = mpsc::channel(QUEUE);
        tokio::spawn(write_batches(pool, jobs));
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
}

async fn write_batches(pool: SqlitePool, mut jobs: mpsc::Receiver<Job>) {
    let mut batch = Vec::with_capacity(MAX_BATCH);
    while jobs.recv_many(&mut batch, MAX_BATCH).await > 0 {
        let done = write(&pool, &batch).await;
        for (job, result) in batch.drain(..).zip(done) {
            // A submitter that gave up (its request timed out) no longer listens.
            match (job, result) {
                (Job::Insert(_, reply), Done::Insert(r)) => {
                    let _ = reply.send(r);
                }
                (Job::Verdicts(_, reply), Done::Verdicts(r)) => {
                    let _ = reply.send(r);
                }
                _ => unreachable!("results are in the order of the jobs"),
            }
        }
    }
}

/// Runs `batch` in one transaction; the result of each job, all errors when the
/// transaction itself fails (then nothing of it is stored).
async fn write(pool: &SqlitePool, batch: &[Job]) -> Vec<Done> {
    let failed = |e: &sqlx::Error| -> Vec<Done> {
        batch
            .iter()
            .map(|job| match job {
                Job::Insert(..) => Done::Insert(Err(copy_error(e))),
                Job::Verdicts(..) => Done::Verdicts(Err(copy_error(e))),
            })
            .collect()
    };
    let mut tx = match pool.begin().await {
        Ok(tx) => tx,
        Err(e) => return failed(&e),
    };
    let mut results = Vec::with_capacity(batch.len());
    for job in batch {
        results.push(match job {
            Job::Insert(t, _) => Done::Insert(insert(&mut tx, t).await),
            Job::Verdicts(verdicts, _) => Done::Verdicts(judge(&mut tx, verdicts).await),
        });
    }
    match tx.commit().await {
        Ok(()) => results,
        Err(e) => failed(&e),
    }
}

type Tx = sqlx::Transaction<'static, sqlx::Sqlite>;

async fn insert(tx: &mut Tx, t: &NewTrial) -> Result<Written, sqlx::Error> {
    // ON CONFLICT: the primary key is the trial id, so the database decides which of two
    // racing submissions of one trial is stored; the other learns it is a repeat. A failing
    // row (a constraint) fails alone: SQLite rolls back that statement only.
    let done = sqlx::query(
        "INSERT INTO trials (id, participant_id, game, variant, parameter, seed, outcome, completion_ticks, \
         input_log, user_agent, source, controller, status, created_at) \
         VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, 'pending', ?) ON CONFLICT (id) DO NOTHING",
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
        // next `verified_seq`, by which the results pick it up (one writer, so the numbers
        // follow the commits). The `IS NOT NULL` lets SQLite read the maximum off the partial
        // index instead of scanning every trial.
        sqlx::query(
            "UPDATE trials SET status = ?1, rejection_reason = ?2, verified_seq = CASE WHEN ?1 = 'verified' \
             THEN (SELECT COALESCE(MAX(verified_seq), 0) + 1 FROM trials WHERE verified_seq IS NOT NULL) END WHERE id = ?3 AND status = 'pending'",
        )
        .bind(v.status)
        .bind(&v.reason)
        .bind(&v.id)
        .execute(&mut **tx)
        .await?;
    }
    Ok(())
}

/// sqlx errors are not `Clone`; every row of a failed transaction gets its text.
fn copy_error(e: &sqlx::Error) -> sqlx::Error {
    match e {
        // Overload stays overload (a 503 the client retries).
        sqlx::Error::PoolTimedOut => sqlx::Error::PoolTimedOut,
        e => sqlx::Error::Protocol(format!("the batch's transaction failed: {e}")),
    }
}
