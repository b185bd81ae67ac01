//! The verification queue under a flood, against the real binary: a participant's pending
//! trials are bounded (`--pending-per-participant`) and an address's replay work is
//! budgeted (`--replay-ticks-per-address`), each answered beyond with 429, `Retry-After`
//! and a JSON message, nothing stored; a person's trial submitted after a flood of long AI
//! trials has its verdict in seconds (people first, a worker kept for them); a log longer
//! than its game's time limit is refused before it is stored; `/healthz` says whether
//! verification runs and how many trials wait; an address's pending trials are bounded
//! whichever participants send them; a replay that panics rejects its trial and the
//! verifier goes on.

mod common;

use std::time::{Duration, Instant};

use common::{abandoned_record, Browser, Server};
use reqwest::StatusCode;
use serde_json::{json, Value};
use swarm_core::controller::config::Preset;
use swarm_core::input::{InputLog, InputRun};
use swarm_core::record::{Outcome, TrialRecord};

/// The attack's unit: an AI start of "Varying number" at its most robots.
const ROBOTS: u32 = 500;

async fn post(browser: &Browser, server: &Server, path: &str, body: &Value) -> reqwest::Response {
    browser.http.post(server.url(path)).json(body).send().await.unwrap()
}

async fn ai_start(browser: &Browser, server: &Server) -> Value {
    let body = json!({
        "game": "varying-number",
        "controller": Preset::NAMES[0],
        "parameter": ROBOTS,
        "seed": common::fresh_seed(),
    });
    let response = post(browser, server, "/api/trials/start", &body).await;
    assert_eq!(response.status(), StatusCode::CREATED);
    response.json().await.unwrap()
}

/// An idle log of `ticks` for the AI trial `a`: a few bytes that replay `ticks` ticks.
fn idle_log(a: &Value, ticks: u32) -> TrialRecord {
    TrialRecord {
        game: a["game"].as_str().unwrap().to_owned(),
        variant: None,
        parameter: serde_json::from_value(a["parameter"].clone()).unwrap(),
        seed: a["seed"].as_u64().unwrap(),
        completion_ticks: ticks,
        input: InputLog::from_runs(vec![InputRun::keys(ticks, 0)]),
        outcome: Outcome::Abandoned,
        end_reason: None,
    }
}

/// The time limit of "Varying number", in ticks (its file's `time_limit_s` × 60).
fn time_limit_ticks() -> u32 {
    swarm_core::games::find("varying-number").unwrap().max_ticks
}

async fn submit(browser: &Browser, server: &Server, a: &Value, record: &TrialRecord) -> reqwest::Response {
    post(
        browser,
        server,
        "/api/trials",
        &json!({"trial_id": a["trial_id"], "record": record}),
    )
    .await
}

/// A 429 with a whole number of seconds to wait and a JSON message containing `needle`.
async fn assert_too_many(response: reqwest::Response, needle: &str) {
    assert_eq!(response.status(), StatusCode::TOO_MANY_REQUESTS);
    let wait: u64 = response.headers()["retry-after"].to_str().unwrap().parse().unwrap();
    assert!(wait >= 1, "{wait}");
    let body: Value = response.json().await.unwrap();
    let message = body["error"].as_str().expect("a JSON error");
    assert!(message.contains(needle), "{message:?} should mention {needle:?}");
}

/// The trial `id` as its participant sees it: 404 when nothing was stored.
async fn trial(browser: &Browser, server: &Server, id: &Value) -> (StatusCode, Value) {
    let (status, body) = browser
        .get(server, &format!("/api/trials/{}", id.as_str().unwrap()))
        .await;
    (status, serde_json::from_str(&body).unwrap_or(Value::Null))
}

async fn health(server: &Server) -> Value {
    reqwest::get(server.url("/healthz"))
        .await
        .unwrap()
        .json()
        .await
        .unwrap()
}

#[tokio::test]
async fn a_flood_of_long_ai_trials_is_bounded_and_a_persons_trial_is_verified_in_seconds() {
    let server = Server::start_with_args(&["--pending-per-participant", "3", "--verify-workers", "2"]);
    let attacker = Browser::new(&server);
    let mut refused = Vec::new();
    for i in 0..30 {
        let a = ai_start(&attacker, &server).await;
        let response = submit(&attacker, &server, &a, &idle_log(&a, time_limit_ticks())).await;
        if i < 3 {
            assert_eq!(response.status(), StatusCode::CREATED, "trial {i} within the bound");
        } else {
            assert_too_many(response, "awaiting verification (at most 3)").await;
            refused.push(a["trial_id"].clone());
        }
    }
    for id in &refused {
        assert_eq!(
            trial(&attacker, &server, id).await.0,
            StatusCode::NOT_FOUND,
            "nothing stored"
        );
    }

    let person = Browser::new(&server);
    let response = post(
        &person,
        &server,
        "/api/trials/start",
        &json!({"game": "varying-number"}),
    )
    .await;
    let a: Value = response.json().await.unwrap();
    let submitted = Instant::now();
    let response = submit(&person, &server, &a, &abandoned_record(&a, vec![])).await;
    assert_eq!(response.status(), StatusCode::CREATED);
    loop {
        let (status, view) = trial(&person, &server, &a["trial_id"]).await;
        assert_eq!(status, StatusCode::OK, "{view}");
        if view["status"] != "pending" {
            assert_eq!(view["status"], "verified", "{view}");
            break;
        }
        assert!(
            submitted.elapsed() < Duration::from_secs(15),
            "a person's trial waits behind the AI flood: {view}"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    eprintln!("a person's verdict during the flood came in {:?}", submitted.elapsed());
}

#[tokio::test]
async fn an_address_has_a_budget_of_replayed_ticks_a_minute_shared_by_its_participants() {
    let budget = 100_000;
    let server = Server::start_with_args(&[
        "--replay-ticks-per-address",
        &budget.to_string(),
        "--verify-workers",
        "0",
    ]);
    let (first, second) = (Browser::new(&server), Browser::new(&server));
    let a = ai_start(&first, &server).await;
    let response = submit(&first, &server, &a, &idle_log(&a, time_limit_ticks())).await;
    assert_eq!(response.status(), StatusCode::CREATED, "a full trial fits the budget");
    // Another participant behind the same address: 46,000 ticks are left, not 54,000.
    let b = ai_start(&second, &server).await;
    let response = submit(&second, &server, &b, &idle_log(&b, time_limit_ticks())).await;
    assert_too_many(response, "at most 100000 simulated ticks of trials a minute").await;
    assert_eq!(trial(&second, &server, &b["trial_id"]).await.0, StatusCode::NOT_FOUND);
    // What is left still takes a short trial.
    let c = ai_start(&second, &server).await;
    let response = submit(&second, &server, &c, &idle_log(&c, 600)).await;
    assert_eq!(response.status(), StatusCode::CREATED);
}

#[tokio::test]
async fn a_log_longer_than_the_games_time_limit_is_refused_before_it_is_stored() {
    let server = Server::start();
    let browser = Browser::new(&server);
    let a = ai_start(&browser, &server).await;
    let response = submit(&browser, &server, &a, &idle_log(&a, time_limit_ticks() + 1)).await;
    assert_eq!(response.status(), StatusCode::UNPROCESSABLE_ENTITY);
    let body: Value = response.json().await.unwrap();
    assert!(
        body["error"]
            .as_str()
            .unwrap()
            .contains(&time_limit_ticks().to_string()),
        "{body}"
    );
    assert_eq!(trial(&browser, &server, &a["trial_id"]).await.0, StatusCode::NOT_FOUND);
}

#[tokio::test]
async fn health_shows_whether_verification_runs_and_how_many_trials_wait() {
    let server = Server::start_with_args(&["--verify-workers", "0"]);
    let browser = Browser::new(&server);
    for _ in 0..2 {
        let a = ai_start(&browser, &server).await;
        assert_eq!(
            submit(&browser, &server, &a, &idle_log(&a, 600)).await.status(),
            StatusCode::CREATED
        );
    }
    let body = health(&server).await;
    assert_eq!(body["verification"], json!({"alive": false, "pending": 2}), "{body}");

    let server = server.restart_with_args(&[]);
    let wait = Instant::now();
    loop {
        let body = health(&server).await;
        assert_eq!(body["verification"]["alive"], true, "{body}");
        if body["verification"]["pending"] == 0 {
            assert!(body.get("server").is_none(), "{body}");
            break;
        }
        assert!(wait.elapsed() < Duration::from_secs(120), "{body}");
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
}

#[tokio::test]
async fn a_stored_trial_sent_again_gets_its_receipt_whatever_the_bounds() {
    // No workers: the first trial stays pending, filling both bounds (one pending trial, one
    // trial's worth of ticks). Its retry (an acknowledgement lost on the way) adds nothing
    // to the queue: it gets its receipt, while a new trial is refused.
    let limit = time_limit_ticks().to_string();
    let server = Server::start_with_args(&[
        "--verify-workers",
        "0",
        "--pending-per-participant",
        "1",
        "--replay-ticks-per-address",
        &limit,
    ]);
    let browser = Browser::new(&server);
    let a = ai_start(&browser, &server).await;
    let record = idle_log(&a, time_limit_ticks());
    assert_eq!(
        submit(&browser, &server, &a, &record).await.status(),
        StatusCode::CREATED
    );
    for _ in 0..2 {
        let again = submit(&browser, &server, &a, &record).await;
        assert_eq!(again.status(), StatusCode::OK, "the retry gets the stored receipt");
        let receipt: Value = again.json().await.unwrap();
        assert_eq!(receipt["status"], "pending");
    }
    let b = ai_start(&browser, &server).await;
    let refused = submit(&browser, &server, &b, &idle_log(&b, 60)).await;
    assert_too_many(refused, "awaiting verification (at most 1)").await;
}

#[tokio::test]
async fn an_address_has_a_bound_on_its_pending_trials_whoever_sends_them() {
    // No workers: what is submitted stays pending. Three participants behind one address
    // (a script's fresh cookies): the third trial is beyond the address's bound, although
    // each participant has only one.
    let server = Server::start_with_args(&["--verify-workers", "0", "--pending-per-address", "2"]);
    let mut sent = Vec::new();
    for i in 0..3 {
        let browser = Browser::new(&server);
        let a = ai_start(&browser, &server).await;
        let response = submit(&browser, &server, &a, &idle_log(&a, 600)).await;
        if i < 2 {
            assert_eq!(response.status(), StatusCode::CREATED, "trial {i} within the bound");
        } else {
            assert_too_many(
                response,
                "from this address: 2 trials are awaiting verification (at most 2)",
            )
            .await;
            assert_eq!(trial(&browser, &server, &a["trial_id"]).await.0, StatusCode::NOT_FOUND);
        }
        sent.push(a["trial_id"].as_str().unwrap().to_owned());
    }
    // Verdicts make room: another server's verifier (servers sharing a store) judged the two.
    let db = server.db_writer().await;
    for (seq, id) in sent[..2].iter().enumerate() {
        sqlx::query("UPDATE trials SET status = 'verified', verified_seq = $1 WHERE id = $2")
            .bind(seq as i64 + 1)
            .bind(id)
            .execute(&db)
            .await
            .unwrap();
    }
    let browser = Browser::new(&server);
    let a = ai_start(&browser, &server).await;
    let response = submit(&browser, &server, &a, &idle_log(&a, 600)).await;
    assert_eq!(response.status(), StatusCode::CREATED, "room again once judged");
}

#[tokio::test]
async fn a_replay_that_panics_rejects_its_trial_and_the_next_is_verified() {
    // The test build's failpoint (docs/testing.md): the replay of the trial with this seed
    // panics.
    let seed = common::fresh_seed();
    let server = Server::start_with_env(&[], &[("SWARMCONTROL_TEST_PANIC_ON_SEED", &seed.to_string())]);
    let browser = Browser::new(&server);
    let body = json!({"game": "varying-number", "controller": Preset::NAMES[0], "parameter": 10, "seed": seed});
    let a: Value = post(&browser, &server, "/api/trials/start", &body)
        .await
        .json()
        .await
        .unwrap();
    let response = submit(&browser, &server, &a, &idle_log(&a, 600)).await;
    assert_eq!(response.status(), StatusCode::CREATED);
    let id = a["trial_id"].as_str().unwrap();
    let view = browser.await_verdict(&server, id).await;
    assert_eq!(view["status"], "rejected", "{view}");
    let reason = view["rejection_reason"].as_str().unwrap_or_default();
    assert!(
        reason
            .starts_with("the replay failed (the server's error, not the record's): SWARMCONTROL_TEST_PANIC_ON_SEED="),
        "{view}"
    );

    // The verifier goes on: a person's trial after it is verified, and it says it is alive.
    let person = Browser::new(&server);
    let b: Value = post(
        &person,
        &server,
        "/api/trials/start",
        &json!({"game": "varying-number"}),
    )
    .await
    .json()
    .await
    .unwrap();
    let response = submit(&person, &server, &b, &abandoned_record(&b, vec![])).await;
    assert_eq!(response.status(), StatusCode::CREATED);
    let view = person.await_verdict(&server, b["trial_id"].as_str().unwrap()).await;
    assert_eq!(view["status"], "verified", "{view}");
    assert_eq!(health(&server).await["verification"]["alive"], true);
}
