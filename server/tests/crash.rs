//! Faults under load against the real binary: 32 clients submit trials at once; the server
//! is killed with SIGKILL in the middle (and, separately, stopped with SIGTERM with a queue
//! of verifications); a new server on the same database must hold every trial that had been
//! acknowledged, byte for byte, and verify every one of them, none rejected. No 5xx but the
//! overload answer (503 "busy", which clients retry; counted and reported). A trial whose
//! answer never arrived may or may not be stored (the client retries it, and the retry is
//! idempotent); an acknowledged one is never lost. The server runs with a 3 s verification
//! lease, so the restarted one retakes the killed one's claims quickly.

mod common;

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use common::{Browser, Server};
use reqwest::StatusCode;
use serde_json::{json, Value};
use swarm_core::input::{InputRun, Keys};
use swarm_core::record::TrialRecord;

/// Concurrent clients, each a participant of its own.
const CLIENTS: usize = 32;
/// Acknowledged trials before the fault.
const BEFORE_FAULT: usize = 300;

/// What the clients saw.
#[derive(Default)]
struct Load {
    /// Acknowledged submissions: trial id → the record sent.
    acknowledged: Mutex<HashMap<String, TrialRecord>>,
    /// Submissions sent (acknowledged or not).
    sent: AtomicUsize,
    /// Requests that got no answer (the server went away mid-request).
    unanswered: AtomicUsize,
    /// Answers "busy" (503: every database connection stayed taken for the pool's timeout),
    /// the overload answer a client retries later; nothing was stored.
    busy: AtomicUsize,
    /// Answers with any other 5xx status (there must be none).
    server_errors: AtomicUsize,
    stop: AtomicBool,
}

impl Load {
    /// A 5xx answer: busy (retried later, as clients do) or a fault.
    fn count_refusal(&self, status: StatusCode) {
        if status == StatusCode::SERVICE_UNAVAILABLE {
            self.busy.fetch_add(1, Ordering::Relaxed);
        } else if status.is_server_error() {
            self.server_errors.fetch_add(1, Ordering::Relaxed);
        } else {
            panic!("an honest request was refused: {status}");
        }
    }
}

/// An honest record of `a` that the player abandoned after a few keys (client `c`, round
/// `r`: the logs differ, so a mixed-up row would show).
fn record(a: &Value, c: usize, r: usize) -> TrialRecord {
    let keys = [Keys::RIGHT, Keys::UP, Keys::LEFT | Keys::DOWN, 0];
    common::abandoned_record(
        a,
        vec![
            InputRun::keys(10 + (c % 7) as u32, keys[c % 4]),
            InputRun::keys(5 + (r % 11) as u32, keys[(c + r) % 4]),
            InputRun::keys(20, 0),
        ],
    )
}

/// One client: start, submit, again, until told to stop or the server is gone.
async fn client(browser: Browser, base: String, c: usize, load: Arc<Load>) {
    let mut round = 0;
    while !load.stop.load(Ordering::Relaxed) {
        round += 1;
        let started = browser
            .http
            .post(format!("{base}/api/trials/start"))
            .json(&json!({ "game": "robot-positioning" }))
            .send()
            .await;
        let Ok(started) = started else {
            load.unanswered.fetch_add(1, Ordering::Relaxed);
            tokio::time::sleep(Duration::from_millis(20)).await;
            continue;
        };
        if started.status() != StatusCode::CREATED {
            load.count_refusal(started.status());
            continue;
        }
        let Ok(a) = started.json::<Value>().await else {
            load.unanswered.fetch_add(1, Ordering::Relaxed);
            continue;
        };
        let record = record(&a, c, round);
        let body = json!({ "trial_id": a["trial_id"], "record": record });
        load.sent.fetch_add(1, Ordering::Relaxed);
        match browser.http.post(format!("{base}/api/trials")).json(&body).send().await {
            Ok(answer) if answer.status() == StatusCode::CREATED => {
                let id = a["trial_id"].as_str().unwrap().to_owned();
                load.acknowledged.lock().unwrap().insert(id, record);
            }
            Ok(answer) if answer.status().is_server_error() => load.count_refusal(answer.status()),
            Ok(answer) => panic!("an honest submission was refused: {}", answer.status()),
            Err(_) => {
                load.unanswered.fetch_add(1, Ordering::Relaxed);
            }
        }
    }
}

/// Starts the clients against `server`; returns when `BEFORE_FAULT` trials are acknowledged.
async fn load_until_ready(server: &Server) -> (Arc<Load>, Vec<tokio::task::JoinHandle<()>>) {
    let load = Arc::new(Load::default());
    let tasks = (0..CLIENTS)
        .map(|c| tokio::spawn(client(Browser::new(server), server.base.clone(), c, Arc::clone(&load))))
        .collect();
    let started = Instant::now();
    while load.acknowledged.lock().unwrap().len() < BEFORE_FAULT {
        assert!(started.elapsed() < Duration::from_secs(120), "the load never got going");
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
    (load, tasks)
}

async fn stop_clients(load: &Load, tasks: Vec<tokio::task::JoinHandle<()>>) {
    load.stop.store(true, Ordering::Relaxed);
    for t in tasks {
        t.await.expect("a client does not panic");
    }
}

/// Every acknowledged trial is stored exactly as sent; returns how many trials are stored
/// (acknowledged or not).
async fn check_all_present(server: &Server, load: &Load) -> usize {
    let pool = server.db().await;
    let rows: Vec<(String, String, String, i64, String)> =
        sqlx::query_as("SELECT id, game, outcome, completion_ticks, input_log FROM trials")
            .fetch_all(&pool)
            .await
            .unwrap();
    pool.close().await;
    let stored: HashMap<&str, _> = rows.iter().map(|r| (r.0.as_str(), r)).collect();
    let acknowledged = load.acknowledged.lock().unwrap();
    let mut lost = Vec::new();
    for (id, record) in acknowledged.iter() {
        match stored.get(id.as_str()) {
            Some((_, game, outcome, ticks, log)) => {
                assert_eq!(game, &record.game, "{id}");
                assert_eq!(outcome, record.outcome.as_str(), "{id}");
                assert_eq!(*ticks, i64::from(record.completion_ticks), "{id}");
                assert_eq!(
                    log,
                    &serde_json::to_string(&record.input).unwrap(),
                    "{id}: the log intact"
                );
            }
            None => lost.push(id.clone()),
        }
    }
    assert!(lost.is_empty(), "{} acknowledged trials lost: {lost:?}", lost.len());
    rows.len()
}

/// Waits until the server has verified everything; asserts none was rejected.
async fn await_all_verified(server: &Server) -> usize {
    let pool = server.db().await;
    let started = Instant::now();
    loop {
        let counts: Vec<(String, i64)> = sqlx::query_as("SELECT status, COUNT(*) FROM trials GROUP BY status")
            .fetch_all(&pool)
            .await
            .unwrap();
        let count = |s: &str| counts.iter().find(|c| c.0 == s).map_or(0, |c| c.1 as usize);
        assert_eq!(count("rejected"), 0, "honest trials are never rejected: {counts:?}");
        if count("pending") == 0 {
            pool.close().await;
            return count("verified");
        }
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "still pending: {counts:?}"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
}

fn report(what: &str, load: &Load, stored: usize, verified: usize) {
    eprintln!(
        "{what}: {CLIENTS} clients sent {} trials, {} acknowledged, all present and intact after the \
         restart; {} requests unanswered by the dying server; {stored} stored, {verified} verified, \
         0 rejected; busy (503) answers: {}, other 5xx answers: {}",
        load.sent.load(Ordering::Relaxed),
        load.acknowledged.lock().unwrap().len(),
        load.unanswered.load(Ordering::Relaxed),
        load.busy.load(Ordering::Relaxed),
        load.server_errors.load(Ordering::Relaxed),
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn acknowledged_trials_survive_a_sigkill_mid_load() {
    // The killed server's claims on trials it was verifying hold until their lease ends,
    // then the new server takes them: a short lease keeps the test short.
    let server = Server::start_with_args(&["--verify-lease-seconds", "3"]);
    let (load, tasks) = load_until_ready(&server).await;
    // SIGKILL while the clients are still submitting, then a new server on the same database.
    let server = server.restart_with_args(&[]);
    stop_clients(&load, tasks).await;
    let stored = check_all_present(&server, &load).await;
    assert!(stored >= BEFORE_FAULT);
    let verified = await_all_verified(&server).await;
    assert_eq!(verified, stored, "every stored trial verified once the server is back");
    assert_eq!(load.server_errors.load(Ordering::Relaxed), 0, "no 5xx but busy");
    report("SIGKILL", &load, stored, verified);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn sigterm_answers_the_requests_in_flight_and_leaves_the_rest_queued() {
    // One verifier, so a queue builds up under load.
    let mut server = Server::start_with_args(&["--verify-workers", "1"]);
    let (load, tasks) = load_until_ready(&server).await;
    let status = server.terminate();
    assert!(status.success(), "a graceful stop exits 0: {status}");
    stop_clients(&load, tasks).await;
    let stored = check_all_present(&server, &load).await;
    let pool = server.db().await;
    let (pending,): (i64,) = sqlx::query_as("SELECT COUNT(*) FROM trials WHERE status = 'pending'")
        .fetch_one(&pool)
        .await
        .unwrap();
    pool.close().await;
    eprintln!("SIGTERM: {pending} of {stored} trials left pending for the next start");
    let server = server.restart_with_args(&[]);
    let verified = await_all_verified(&server).await;
    assert_eq!(verified, stored);
    assert_eq!(load.server_errors.load(Ordering::Relaxed), 0, "no 5xx but busy");
    report("SIGTERM", &load, stored, verified);
}
