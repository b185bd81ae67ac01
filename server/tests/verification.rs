//! Replay verification through the server: a submission is acknowledged at once as pending;
//! the server then re-simulates it and marks it verified, or rejected with the reason when
//! the claimed outcome or time is not what the log gives (a forged time; a win claimed for
//! an idle log, rejected because the log stays idle through the pause). The results count
//! only verified trials and say how many are pending or rejected; downloads list the
//! rejected ones with `status=all`. A record cannot be reused for another trial (each seed
//! is issued for one), and a log claimed for another seed than it was played on is
//! rejected. The queue is the database: trials left pending by a server that does not
//! verify survive a SIGKILL and are verified (and counted) by the next server at its start.

mod common;

use std::time::Duration;

use common::{Browser, Server};
use reqwest::StatusCode;
use serde_json::{json, Value};

/// A trial of "Varying number" at N = 30, the won fixture's level, handed out by the
/// test-only assignment path (the layout does not depend on the seed, so the fixture's log
/// wins on any seed).
async fn start_n30(browser: &Browser, server: &Server) -> Value {
    server.assign_level(browser, "varying-number", &json!(30)).await
}

fn won_fixture() -> Value {
    serde_json::from_str(include_str!("../../tests/fixtures/won-varying-number-n30.json")).unwrap()
}

/// Submits `record` (the fixture's, edited by `edit`) for assignment `a`; returns its id.
async fn submit(browser: &Browser, server: &Server, a: &Value, edit: impl FnOnce(&mut Value)) -> String {
    let mut record = won_fixture();
    record["seed"] = a["seed"].clone();
    edit(&mut record);
    let response = browser
        .http
        .post(server.url("/api/trials"))
        .json(&json!({"trial_id": a["trial_id"], "record": record}))
        .send()
        .await
        .unwrap();
    assert_eq!(response.status(), StatusCode::CREATED);
    let body: Value = response.json().await.unwrap();
    assert_eq!(body["status"], "pending", "acknowledged before verification");
    body["id"].as_str().unwrap().to_owned()
}

async fn view(browser: &Browser, server: &Server, id: &str) -> Value {
    browser.get_json(server, &format!("/api/trials/{id}")).await
}

#[tokio::test]
async fn honest_trials_verify_and_forged_ones_are_rejected_with_the_reason() {
    let server = Server::start();
    let browser = Browser::consented(&server).await;
    let honest = start_n30(&browser, &server).await;
    let faster = start_n30(&browser, &server).await;
    let won_by_idling = start_n30(&browser, &server).await;
    let honest = submit(&browser, &server, &honest, |_| {}).await;
    let faster = submit(&browser, &server, &faster, |r| {
        r["completion_ticks"] = json!(r["completion_ticks"].as_u64().unwrap() - 600);
    })
    .await;
    let idle = submit(&browser, &server, &won_by_idling, |r| {
        r["input"] = json!([{"n": 3000, "k": 0}]);
        r["completion_ticks"] = json!(3000);
    })
    .await;

    let v = browser.await_verdict(&server, &honest).await;
    assert_eq!(v["status"], "verified", "{v}");
    assert!(v.get("rejection_reason").is_none());
    let v = browser.await_verdict(&server, &faster).await;
    assert_eq!(v["status"], "rejected");
    assert!(
        v["rejection_reason"].as_str().unwrap().contains("replays to 3103"),
        "{v}"
    );
    let v = browser.await_verdict(&server, &idle).await;
    assert_eq!(v["status"], "rejected");
    // The replay runs under the player's rules: ten idle seconds open the pause, which only
    // an input ends, so a log idle past it cannot have gone on to win.
    assert!(
        v["rejection_reason"]
            .as_str()
            .unwrap()
            .contains("stays idle through the pause"),
        "{v}"
    );

    // The results count the honest win only, and say what they leave out.
    let results = browser
        .get_json(&server, "/api/results/varying-number?source=live")
        .await;
    let n: u64 = results["levels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["n"].as_u64().unwrap())
        .sum();
    assert_eq!(n, 1, "{}", results["levels"]);
    assert_eq!(
        (&results["counts"]["pending"], &results["counts"]["rejected"]),
        (&json!(0), &json!(2))
    );
    let (_, page) = browser.get(&server, "/results/varying-number").await;
    assert!(
        page.contains("Not counted: 0 awaiting replay verification, 2 rejected by it"),
        "{page}"
    );

    // Downloads: the verified trial; with status=all the rejected ones too, with the reason.
    let (_, csv) = browser.get(&server, "/results/varying-number/trials.csv").await;
    assert_eq!(csv.lines().count(), 2, "{csv}");
    assert!(csv.contains(&honest) && !csv.contains(&faster));
    let (status, all) = browser
        .get(&server, "/results/varying-number/trials.jsonl?status=all")
        .await;
    assert_eq!(status, StatusCode::OK);
    let lines: Vec<Value> = all.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 3);
    let line = |id: &str| lines.iter().find(|l| l["trial_id"] == id).unwrap().clone();
    assert_eq!(
        (&line(&honest)["status"], &line(&honest)["rejection_reason"]),
        (&json!("verified"), &Value::Null)
    );
    assert_eq!(line(&faster)["status"], "rejected");
    assert!(line(&faster)["rejection_reason"]
        .as_str()
        .unwrap()
        .contains("replays to 3103"));
    let (status, bad) = browser
        .get(&server, "/results/varying-number/trials.csv?status=everything")
        .await;
    assert_eq!(status, StatusCode::BAD_REQUEST);
    assert!(bad.contains("status must be analysed or all"), "{bad}");
}

#[tokio::test]
async fn pending_trials_survive_a_kill_and_are_verified_at_the_next_start() {
    // A server that does not verify: the trials stay pending, durably.
    let server = Server::start_with_args(&["--verify-workers", "0"]);
    let browser = Browser::consented(&server).await;
    let a = start_n30(&browser, &server).await;
    let b = start_n30(&browser, &server).await;
    let honest = submit(&browser, &server, &a, |_| {}).await;
    let forged = submit(&browser, &server, &b, |r| r["outcome"] = json!("abandoned")).await;
    tokio::time::sleep(Duration::from_millis(500)).await;
    assert_eq!(view(&browser, &server, &honest).await["status"], "pending");
    // Pending trials are in no statistic yet; the page says they wait.
    let results = browser.get_json(&server, "/api/results/varying-number").await;
    assert_eq!(results["counts"]["completed"], 0, "{}", results["counts"]);
    assert_eq!(results["counts"]["pending"], 2);
    let (_, page) = browser.get(&server, "/results/varying-number").await;
    assert!(page.contains("Not counted: 2 awaiting replay verification, 0 rejected by it"));

    // SIGKILL, then a server with workers on the same database.
    let server = server.restart_with_args(&[]);
    assert_eq!(browser.await_verdict(&server, &honest).await["status"], "verified");
    let v = browser.await_verdict(&server, &forged).await;
    assert_eq!(v["status"], "rejected");
    assert!(
        v["rejection_reason"].as_str().unwrap().contains("claims abandoned"),
        "{v}"
    );
    // Verified now, so counted: the in-memory table picks a trial up at its verification.
    let results = browser.get_json(&server, "/api/results/varying-number").await;
    assert_eq!(
        (
            &results["counts"]["completed"],
            &results["counts"]["pending"],
            &results["counts"]["rejected"]
        ),
        (&json!(1), &json!(0), &json!(1))
    );
}

#[tokio::test]
async fn a_reused_seed_and_a_log_for_another_seed_are_rejected() {
    let server = Server::start();
    let browser = Browser::consented(&server).await;
    let first = start_n30(&browser, &server).await;
    let honest = submit(&browser, &server, &first, |_| {}).await;
    assert_eq!(browser.await_verdict(&server, &honest).await["status"], "verified");

    // The same winning record (its seed, the first trial's) sent as another trial: each
    // seed is issued for one trial only, so the record is refused and nothing is stored.
    let second = start_n30(&browser, &server).await;
    let mut reused = won_fixture();
    reused["seed"] = first["seed"].clone();
    let response = browser
        .http
        .post(server.url("/api/trials"))
        .json(&json!({"trial_id": second["trial_id"], "record": reused}))
        .send()
        .await
        .unwrap();
    assert_eq!(response.status(), StatusCode::UNPROCESSABLE_ENTITY);
    let body: Value = response.json().await.unwrap();
    assert!(
        body["error"].as_str().unwrap().contains("but trial was assigned seed"),
        "{body}"
    );
    assert_eq!(server.count("trials").await, 1);

    // A winning log of varying visualization, whose robots start where the seed puts them,
    // claimed for the seed the server assigned: the replay does not win as claimed.
    let fixture: Value =
        serde_json::from_str(include_str!("../../tests/fixtures/won-varying-visualization-mean.json")).unwrap();
    let assigned = server
        .assign_level(&browser, "varying-visualization", &fixture["parameter"])
        .await;
    assert_ne!(assigned["seed"], fixture["seed"]);
    let mut elsewhere = fixture.clone();
    elsewhere["seed"] = assigned["seed"].clone();
    let response = browser
        .http
        .post(server.url("/api/trials"))
        .json(&json!({"trial_id": assigned["trial_id"], "record": elsewhere}))
        .send()
        .await
        .unwrap();
    assert_eq!(
        response.status(),
        StatusCode::CREATED,
        "well-formed, so stored and verified"
    );
    let v = browser
        .await_verdict(&server, assigned["trial_id"].as_str().unwrap())
        .await;
    assert_eq!(v["status"], "rejected", "{v}");
    eprintln!("a log for another seed: {}", v["rejection_reason"]);
}
