//! No rerolls: a participant's level in an experiment is held until a trial at it is won or
//! reaches the time limit (verified by replay), or a day has passed since it was drawn.
//! Twenty starts of one experiment without finishing give one level (20 trials, 20 seeds);
//! another experiment and another participant hold their own; a forged win, rejected,
//! releases nothing, while a verified win draws afresh, and so do a verified trial at the
//! time limit and a hold older than a day. Reloading, a second tab, leaving or idling out
//! start a new trial at the same level. Runs on SQLite and, with SWARM_TEST_POSTGRES_URL,
//! on PostgreSQL.

mod common;

use std::collections::HashSet;

use common::{submit_record, won_fixture, Browser, Server};
use serde_json::{json, Value};

async fn start(browser: &Browser, server: &Server, game: &str) -> Value {
    browser
        .post_json(server, "/api/trials/start", &json!({"game": game}))
        .await
}

/// The hold id of the assignment `a` (a test-only read of the store).
async fn hold_of(server: &Server, a: &Value) -> String {
    let pool = server.db().await;
    let (hold,): (String,) = sqlx::query_as("SELECT hold_id FROM trial_assignments WHERE trial_id = $1")
        .bind(a["trial_id"].as_str().unwrap())
        .fetch_one(&pool)
        .await
        .unwrap();
    pool.close().await;
    hold
}

/// Test-only: moves hold `hold` to "Varying number" N = 30 (the won fixture's level), or
/// back in time, by writing the store as a start would have.
async fn edit_hold(server: &Server, hold: &str, set: &str) {
    let pool = server.db_writer().await;
    sqlx::query(sqlx::AssertSqlSafe(format!(
        "UPDATE trial_assignments SET {set} WHERE hold_id = $1"
    )))
    .bind(hold)
    .execute(&pool)
    .await
    .unwrap();
    pool.close().await;
}

#[tokio::test]
async fn twenty_starts_without_finishing_give_one_level_until_a_win() {
    let server = Server::start();
    let browser = Browser::consented(&server).await;
    let starts: Vec<Value> = {
        let mut v = Vec::new();
        for _ in 0..20 {
            v.push(start(&browser, &server, "varying-number").await);
        }
        v
    };
    let levels: HashSet<String> = starts.iter().map(|a| a["parameter"].to_string()).collect();
    let trials: HashSet<&str> = starts.iter().map(|a| a["trial_id"].as_str().unwrap()).collect();
    let seeds: HashSet<u64> = starts.iter().map(|a| a["seed"].as_u64().unwrap()).collect();
    assert_eq!(levels.len(), 1, "20 starts, one level: {levels:?}");
    assert_eq!(
        (trials.len(), seeds.len()),
        (20, 20),
        "each start is a new trial on a new seed"
    );
    let hold = hold_of(&server, &starts[0]).await;
    assert_eq!(
        hold, starts[0]["trial_id"],
        "a hold is named by the trial that drew its level"
    );

    // Another experiment has a hold of its own; another participant too.
    let other_game = start(&browser, &server, "robot-positioning").await;
    assert_ne!(hold_of(&server, &other_game).await, hold);
    let stranger = Browser::consented(&server).await;
    let theirs = start(&stranger, &server, "varying-number").await;
    assert_ne!(hold_of(&server, &theirs).await, hold);

    // A forged win (rejected by the replay) releases nothing.
    edit_hold(&server, &hold, "parameter = '30'").await;
    let a = start(&browser, &server, "varying-number").await;
    assert_eq!(
        (a["parameter"].clone(), hold_of(&server, &a).await),
        (json!(30), hold.clone())
    );
    let mut forged = won_fixture("varying-number-n30");
    forged["seed"] = a["seed"].clone();
    forged["completion_ticks"] = json!(forged["completion_ticks"].as_u64().unwrap() - 60);
    let id = submit_record(&browser, &server, &a, &forged).await;
    assert_eq!(browser.await_verdict(&server, &id).await["status"], "rejected");
    let a = start(&browser, &server, "varying-number").await;
    assert_eq!(hold_of(&server, &a).await, hold, "a rejected win leaves the level held");

    // A verified win at the held level releases it: the next start draws afresh.
    let mut won = won_fixture("varying-number-n30");
    won["seed"] = a["seed"].clone();
    let id = submit_record(&browser, &server, &a, &won).await;
    assert_eq!(browser.await_verdict(&server, &id).await["status"], "verified");
    let next = start(&browser, &server, "varying-number").await;
    let fresh = hold_of(&server, &next).await;
    assert_ne!(fresh, hold, "after a win the level is drawn again");
    assert_eq!(fresh, next["trial_id"]);
    let again = start(&browser, &server, "varying-number").await;
    assert_eq!(
        (again["parameter"].clone(), hold_of(&server, &again).await),
        (next["parameter"].clone(), fresh.clone())
    );

    // A hold ends a day after its level was drawn.
    edit_hold(&server, &fresh, "held_since = '2026-01-01T00:00:00.000Z'").await;
    let later = start(&browser, &server, "varying-number").await;
    assert_ne!(hold_of(&server, &later).await, fresh, "an expired hold draws afresh");
}

#[tokio::test]
async fn leaving_or_idling_out_keeps_the_level_and_the_time_limit_releases_it() {
    use swarm_core::input::{InputLog, InputRun, Keys};
    use swarm_core::record::{EndReason, Outcome, TrialRecord};
    let server = Server::start();
    let browser = Browser::consented(&server).await;
    let first = start(&browser, &server, "varying-number").await;
    let hold = hold_of(&server, &first).await;
    let record = |a: &Value, runs: Vec<InputRun>, reason| {
        let input = InputLog::from_runs(runs);
        TrialRecord {
            game: "varying-number".into(),
            variant: None,
            parameter: serde_json::from_value(a["parameter"].clone()).unwrap(),
            seed: a["seed"].as_u64().unwrap(),
            completion_ticks: input.ticks() as u32,
            input,
            outcome: Outcome::Abandoned,
            end_reason: Some(reason),
        }
    };
    let submit = |a: Value, r: TrialRecord| {
        let (browser, server) = (&browser, &server);
        async move {
            let id = submit_record(browser, server, &a, &serde_json::to_value(&r).unwrap()).await;
            browser.await_verdict(server, &id).await
        }
    };
    // Left after a second of play; idled out after another.
    let v = submit(
        first.clone(),
        record(&first, vec![InputRun::keys(60, Keys::UP)], EndReason::Left),
    )
    .await;
    assert_eq!(
        (v["status"].clone(), v["end_reason"].clone()),
        (json!("verified"), json!("left")),
        "{v}"
    );
    let a = start(&browser, &server, "varying-number").await;
    assert_eq!(hold_of(&server, &a).await, hold, "leaving keeps the level");
    let runs = vec![InputRun::keys(60, Keys::UP), InputRun::keys(600, 0)];
    let v = submit(a.clone(), record(&a, runs, EndReason::Idle)).await;
    assert_eq!(
        (v["status"].clone(), v["end_reason"].clone()),
        (json!("verified"), json!("idle")),
        "{v}"
    );
    let a = start(&browser, &server, "varying-number").await;
    assert_eq!(hold_of(&server, &a).await, hold, "idling out keeps the level");

    // The whole length limit, pushing up against the wall (no N wins that way), with one
    // robot so that replaying 15 minutes is quick.
    edit_hold(&server, &hold, "parameter = '1'").await;
    let a = start(&browser, &server, "varying-number").await;
    assert_eq!(
        (a["parameter"].clone(), hold_of(&server, &a).await),
        (json!(1), hold.clone())
    );
    let limit = swarm_core::games::find("varying-number").unwrap().max_ticks;
    let v = submit(
        a.clone(),
        record(&a, vec![InputRun::keys(limit, Keys::UP)], EndReason::TimeLimit),
    )
    .await;
    assert_eq!(
        (v["status"].clone(), v["end_reason"].clone()),
        (json!("verified"), json!("time-limit")),
        "{v}"
    );
    let next = start(&browser, &server, "varying-number").await;
    assert_ne!(hold_of(&server, &next).await, hold, "the time limit releases the level");
}
