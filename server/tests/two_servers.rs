//! Two server processes on one store: what a request needs lives in the database, not in
//! one process's memory. 24 clients interleave their requests between the two servers (each
//! client's 12 trials are started on one and submitted to the other: 288 trials); then
//! every trial is stored once, every drawn seed was issued once, every trial is verified,
//! the two servers' verification counts (`/healthz`) add up to exactly the trials and each
//! trial is claimed by the server that verified it, and both results pages agree. Run on
//! the store the suite runs on: PostgreSQL in CI's second pass (`SWARM_TEST_POSTGRES_URL`),
//! and SQLite too, where two processes on one file are also safe (one writer at a time).
//! The rate limits are shared through PostgreSQL and kept per process on SQLite: one
//! participant's requests alternating between the servers pass 5 of 16 on PostgreSQL (one
//! bucket) and 10 on SQLite (one per server), plus what refilled in the time the requests
//! took.

mod common;

use std::collections::HashSet;
use std::sync::Arc;
use std::time::{Duration, Instant};

use common::{Browser, Server};
use reqwest::StatusCode;
use serde_json::{json, Value};
use swarm_core::input::{InputRun, Keys};
use swarm_core::record::TrialRecord;

const CLIENTS: usize = 24;
const TRIALS_PER_CLIENT: usize = 12;

/// An honest abandoned record of assignment `a` (the logs differ per client and round).
fn record(a: &Value, c: usize, r: usize) -> TrialRecord {
    let keys = [Keys::RIGHT, Keys::UP, Keys::LEFT | Keys::DOWN, 0];
    common::abandoned_record(
        a,
        vec![
            InputRun::keys(8 + (c % 5) as u32, keys[c % 4]),
            InputRun::keys(3 + (r % 7) as u32, keys[(c + r) % 4]),
            InputRun::keys(12, 0),
        ],
    )
}

/// One client: consents on one server, then starts each trial on one server and submits it
/// to the other, alternating. Returns the ids and seeds of its acknowledged trials.
async fn client(servers: Arc<[Server; 2]>, c: usize) -> Vec<(String, u64)> {
    let browser = Browser::consented(&servers[c % 2]).await;
    let mut done = Vec::new();
    for r in 0..TRIALS_PER_CLIENT {
        let (start_on, submit_to) = (&servers[(c + r) % 2], &servers[(c + r + 1) % 2]);
        let game = if r % 2 == 0 {
            "robot-positioning"
        } else {
            "varying-number"
        };
        let response = browser
            .http
            .post(start_on.url("/api/trials/start"))
            .json(&json!({ "game": game }))
            .send()
            .await
            .unwrap();
        assert_eq!(response.status(), StatusCode::CREATED, "start on {}", start_on.base);
        let a: Value = response.json().await.unwrap();
        let body = json!({ "trial_id": a["trial_id"], "record": record(&a, c, r) });
        let response = browser
            .http
            .post(submit_to.url("/api/trials"))
            .json(&body)
            .send()
            .await
            .unwrap();
        let status = response.status();
        assert_eq!(
            status,
            StatusCode::CREATED,
            "submit to {}: {}",
            submit_to.base,
            response.text().await.unwrap()
        );
        done.push((a["trial_id"].as_str().unwrap().to_owned(), a["seed"].as_u64().unwrap()));
    }
    done
}

/// Started with it, so /healthz names the server in its claims.
const RESEARCHER_KEY: &str = "two-servers-researcher-key";

async fn health(server: &Server) -> Value {
    reqwest::Client::new()
        .get(server.url("/healthz"))
        .bearer_auth(RESEARCHER_KEY)
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn two_servers_on_one_store_store_assign_and_verify_each_trial_once() {
    let key = ["--researcher-key", RESEARCHER_KEY];
    let first = Server::start_with_args(&key);
    let second = Server::start_on_database(&first.database_url, &key);
    let servers = Arc::new([first, second]);
    let started = Instant::now();
    let tasks: Vec<_> = (0..CLIENTS)
        .map(|c| tokio::spawn(client(Arc::clone(&servers), c)))
        .collect();
    let mut acknowledged = Vec::new();
    for t in tasks {
        acknowledged.extend(t.await.expect("a client does not panic"));
    }
    let load_took = started.elapsed();
    let total = CLIENTS * TRIALS_PER_CLIENT;
    assert_eq!(acknowledged.len(), total);

    // Every acknowledged trial stored, once; every drawn seed issued once.
    let pool = servers[0].db().await;
    let ids: Vec<(String,)> = sqlx::query_as("SELECT id FROM trials").fetch_all(&pool).await.unwrap();
    let stored: HashSet<&str> = ids.iter().map(|(id,)| id.as_str()).collect();
    assert_eq!(ids.len(), total, "one row per trial");
    assert!(
        acknowledged.iter().all(|(id, _)| stored.contains(id.as_str())),
        "every acknowledged trial is stored"
    );
    let seeds: HashSet<u64> = acknowledged.iter().map(|(_, seed)| *seed).collect();
    assert_eq!(seeds.len(), total, "no seed given out twice");
    let (assignments, distinct): (i64, i64) =
        sqlx::query_as("SELECT COUNT(*), COUNT(DISTINCT seed) FROM trial_assignments")
            .fetch_one(&pool)
            .await
            .unwrap();
    assert_eq!((assignments, distinct), (total as i64, total as i64));

    // Every trial verified; the two verifiers together ran exactly one verification each.
    let wait = Instant::now();
    loop {
        let (pending,): (i64,) = sqlx::query_as("SELECT COUNT(*) FROM trials WHERE status <> 'verified'")
            .fetch_one(&pool)
            .await
            .unwrap();
        if pending == 0 {
            break;
        }
        assert!(
            wait.elapsed() < Duration::from_secs(120),
            "{pending} trials not verified"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    let (a, b) = (health(&servers[0]).await, health(&servers[1]).await);
    let ran = |h: &Value| h["verifications"].as_u64().unwrap();
    assert_eq!(
        ran(&a) + ran(&b),
        total as u64,
        "each trial verified exactly once: {a} {b}"
    );
    assert!(
        ran(&a) > 0 && ran(&b) > 0,
        "both servers took verification work: {a} {b}"
    );
    let claimants: Vec<(String, i64)> =
        sqlx::query_as("SELECT claimed_by, COUNT(*) FROM trials GROUP BY claimed_by ORDER BY claimed_by")
            .fetch_all(&pool)
            .await
            .unwrap();
    let mut expected = vec![
        (a["server"].as_str().unwrap().to_owned(), ran(&a) as i64),
        (b["server"].as_str().unwrap().to_owned(), ran(&b) as i64),
    ];
    expected.sort();
    assert_eq!(claimants, expected, "each trial claimed by the server that verified it");
    pool.close().await;

    // Both servers show the same results.
    let browser = Browser::new(&servers[0]);
    let counts = |s: usize| {
        let browser = &browser;
        let servers = Arc::clone(&servers);
        async move {
            browser
                .get_json(&servers[s], "/api/results/varying-number?source=live&trials=all")
                .await["counts"]
                .clone()
        }
    };
    let (on_first, on_second) = (counts(0).await, counts(1).await);
    assert_eq!(on_first, on_second);
    assert_eq!(on_first["abandoned"], (total / 2) as u64, "{on_first}");
    eprintln!(
        "two servers on {}: {total} trials from {CLIENTS} clients in {load_took:?}; verifications {} + {}",
        common::store_name(),
        ran(&a),
        ran(&b)
    );
}

/// One participant's requests alternate between the servers. PostgreSQL: the two share
/// one bucket (a burst of 5 for 20 a minute, one spent on the consent form), so about 4 of
/// 16 pass; SQLite: each server keeps its own, so about 9 pass (documented: a SQLite store
/// is one server's).
#[tokio::test]
async fn rate_limits_are_shared_on_postgres_and_per_server_on_sqlite() {
    let limit = ["--rate-limit-participant", "20"];
    let first = Server::start_with_args(&limit);
    let second = Server::start_on_database(&first.database_url, &limit);
    let browser = Browser::consented(&first).await;
    let mut passed = 0;
    let t0 = Instant::now();
    for i in 0..16 {
        let server = if i % 2 == 0 { &first } else { &second };
        let status = browser
            .http
            .get(server.url("/api/results/varying-number"))
            .send()
            .await
            .unwrap()
            .status();
        match status {
            StatusCode::OK => passed += 1,
            StatusCode::TOO_MANY_REQUESTS => {}
            other => panic!("unexpected {other}"),
        }
    }
    // 20 a minute: bursts of 5, one more every 3 s (a slow machine may see refills). The
    // consent form, a request to the first server, took one of its bucket's.
    let refills = (t0.elapsed().as_secs_f64() / 3.0).floor() as usize;
    if common::store_name() == "postgres" {
        assert!(
            (4..=4 + refills).contains(&passed),
            "one shared bucket of 5: {passed} passed"
        );
    } else {
        assert!(
            (9..=9 + 2 * refills).contains(&passed),
            "a bucket of 5 per server: {passed} passed"
        );
    }
}
