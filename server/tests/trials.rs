//! The trial API against the real binary: assignments (a uniform parameter inside each
//! game's domain, reaching every choice, and a fresh seed; balanced assignment filling the
//! levels evenly, with left trials not making a level look played), submissions read back
//! over HTTP and from the store, a trial readable by its own participant only, and every
//! kind of bad submission refused with a JSON error without storing anything; unknown API
//! routes answer JSON.

mod common;

use common::{Browser, Server};
use reqwest::header::CONTENT_TYPE;
use reqwest::StatusCode;
use serde_json::{json, Value};
use swarm_core::game::ParameterValue;
use swarm_core::input::{InputLog, InputRun, Keys};
use swarm_core::record::TrialRecord;
use swarm_core::rng::MAX_SEED;
use uuid::Uuid;

async fn start(browser: &Browser, server: &Server, body: Value) -> reqwest::Response {
    browser
        .http
        .post(server.url("/api/trials/start"))
        .json(&body)
        .send()
        .await
        .unwrap()
}

/// Starts a varying-number trial and returns the assignment JSON.
async fn assignment(browser: &Browser, server: &Server) -> Value {
    let response = start(browser, server, json!({ "game": "varying-number" })).await;
    assert_eq!(response.status(), StatusCode::CREATED);
    response.json().await.unwrap()
}

fn record_for(assignment: &Value) -> TrialRecord {
    common::abandoned_record(
        assignment,
        vec![
            InputRun::keys(30, Keys::RIGHT),
            InputRun::keys(12, Keys::RIGHT | Keys::UP),
            InputRun::keys(18, 0),
        ],
    )
}

async fn submit(browser: &Browser, server: &Server, body: &Value) -> reqwest::Response {
    browser
        .http
        .post(server.url("/api/trials"))
        .json(body)
        .send()
        .await
        .unwrap()
}

/// Asserts a 4xx JSON error whose message contains `needle`, and returns the message.
async fn expect_error(response: reqwest::Response, status: StatusCode, needle: &str) -> String {
    assert_eq!(response.status(), status);
    assert!(response.headers()[CONTENT_TYPE]
        .to_str()
        .unwrap()
        .starts_with("application/json"));
    let body: Value = response.json().await.unwrap();
    let object = body.as_object().expect("an error is a JSON object");
    assert_eq!(object.len(), 1, "only an error field: {body}");
    let message = body["error"].as_str().expect("error is a string").to_owned();
    assert!(message.contains(needle), "{message:?} should mention {needle:?}");
    message
}

#[tokio::test]
async fn start_hands_out_a_uniform_parameter_and_a_fresh_seed() {
    let server = Server::start();
    let browser = Browser::new(&server);
    let a = assignment(&browser, &server).await;
    assert_eq!(a["game"], "varying-number");
    assert_eq!(a["variant"], "constant-total-force");
    let n = a["parameter"].as_u64().unwrap();
    assert!((1..=500).contains(&n));
    assert!(a["seed"].as_u64().unwrap() <= MAX_SEED);
    Uuid::parse_str(a["trial_id"].as_str().unwrap()).unwrap();
    let b = assignment(&browser, &server).await;
    assert_ne!(a["trial_id"], b["trial_id"]);
    assert_ne!(a["seed"], b["seed"]);

    let variant = start(
        &browser,
        &server,
        json!({ "game": "varying-number", "variant": "diameter-force" }),
    )
    .await;
    assert_eq!(variant.status(), StatusCode::CREATED);
    assert_eq!(variant.json::<Value>().await.unwrap()["variant"], "diameter-force");

    let before = server.count("trial_assignments").await;
    expect_error(
        start(&browser, &server, json!({ "game": "chess" })).await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "chess",
    )
    .await;
    expect_error(
        start(
            &browser,
            &server,
            json!({ "game": "varying-number", "variant": "turbo" }),
        )
        .await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "turbo",
    )
    .await;
    expect_error(
        start(&browser, &server, json!({ "game": "varying-number", "seed": 1 })).await,
        StatusCode::UNPROCESSABLE_ENTITY,
        // Only the automatic controller's trials (with "controller") may choose a seed.
        "seed are assigned by the server",
    )
    .await;
    assert_eq!(server.count("trial_assignments").await, before);
}

#[tokio::test]
async fn assignment_stays_inside_each_games_domain_and_reaches_every_choice() {
    let server = Server::start();
    for game in swarm_core::games::all() {
        let mut seen = std::collections::HashSet::new();
        // Until every choice has been drawn (a few dozen starts; the bound only stops a
        // server that never draws one: (3/4)^10000 is no chance).
        let wanted = match game.domain {
            swarm_core::game::ParameterDomain::Choice(names) => names.len(),
            swarm_core::game::ParameterDomain::Integer { .. } => 0,
        };
        for draw in 0..10_000 {
            if draw >= 60 && seen.len() >= wanted {
                break;
            }
            // A participant's level is held until won, so each draw is a new participant's.
            let browser = Browser::new(&server);
            let response = start(&browser, &server, json!({ "game": game.name })).await;
            assert_eq!(response.status(), StatusCode::CREATED, "{}", game.name);
            let a: Value = response.json().await.unwrap();
            let value: ParameterValue = serde_json::from_value(a["parameter"].clone()).unwrap();
            assert!(
                game.domain.contains(&value),
                "{}: {value} is outside the domain",
                game.name
            );
            seen.insert(value);
        }
        if let swarm_core::game::ParameterDomain::Choice(names) = game.domain {
            assert_eq!(seen.len(), names.len(), "{}: every choice is assigned", game.name);
        }
    }
}

#[tokio::test]
async fn a_submitted_trial_is_stored_and_read_back() {
    let server = Server::start();
    let browser = Browser::new(&server);
    let a = assignment(&browser, &server).await;
    let trial_id = a["trial_id"].as_str().unwrap().to_owned();
    let record = record_for(&a);

    let response = submit(&browser, &server, &json!({ "trial_id": trial_id, "record": record })).await;
    assert_eq!(response.status(), StatusCode::CREATED);
    assert_eq!(
        response.json::<Value>().await.unwrap(),
        json!({ "id": trial_id, "status": "pending" })
    );

    let participant = browser.cookie("participant").expect("the API set a participant cookie");
    let got: Value = browser
        .http
        .get(server.url(&format!("/api/trials/{trial_id}")))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    assert_eq!(got["id"], trial_id.as_str());
    assert_eq!(got["participant_id"], participant.as_str());
    assert_eq!(got["game"], "varying-number");
    assert_eq!(got["variant"], "constant-total-force");
    assert_eq!(got["parameter"], a["parameter"]);
    assert_eq!(got["seed"], a["seed"]);
    assert_eq!(got["outcome"], "abandoned");
    // A second of play, then the ten idle seconds of the pause nobody came back from.
    assert_eq!(got["completion_ticks"], 642);
    assert_eq!(got["completion_seconds"], 10.7);
    assert_eq!(got["input"], serde_json::to_value(&record.input).unwrap());
    assert_eq!(got["user_agent"], "swarm-server-tests/1.0");
    assert_eq!(got["source"], "live");
    // Verification runs off the request path: pending, or already verified (the log is honest).
    assert!(
        matches!(got["status"].as_str(), Some("pending" | "verified")),
        "{}",
        got["status"]
    );
    let created_at = got["created_at"].as_str().unwrap();
    assert!(
        created_at.len() == 24 && created_at.ends_with('Z') && created_at.as_bytes()[10] == b'T',
        "{created_at}"
    );
    assert_eq!(
        got["replay_url"],
        format!("/trials/{}/replay", got["id"].as_str().unwrap())
    );
    // Once verified, the replay's end reason (the idle pause) joins them.
    let verified = got["status"] == "verified";
    assert_eq!(got.get("end_reason").is_some(), verified, "{got}");
    assert_eq!(
        got.as_object().unwrap().len(),
        15 + usize::from(verified),
        "no unexpected fields: {got}"
    );

    // What the database holds, read independently of the server.
    let pool = server.db().await;
    let row: (String, String, String, String, i64, String, i64, String, String, String) = sqlx::query_as(
        "SELECT participant_id, game, variant, parameter, seed, outcome, completion_ticks, input_log, source, status \
         FROM trials WHERE id = $1",
    )
    .bind(&trial_id)
    .fetch_one(&pool)
    .await
    .unwrap();
    assert_eq!(row.0, participant);
    assert_eq!(row.1, "varying-number");
    assert_eq!(row.2, "constant-total-force");
    assert_eq!(
        serde_json::from_str::<ParameterValue>(&row.3).unwrap(),
        record.parameter
    );
    assert_eq!(row.4 as u64, record.seed);
    assert_eq!(row.5, "abandoned");
    assert_eq!(row.6, 642);
    assert_eq!(serde_json::from_str::<InputLog>(&row.7).unwrap(), record.input);
    assert_eq!(row.8, "live");
    assert!(matches!(row.9.as_str(), "pending" | "verified"), "{}", row.9);
}

#[tokio::test]
async fn reading_trials_needs_a_uuid_of_ones_own_trial() {
    let server = Server::start();
    let owner = Browser::new(&server);
    let a = assignment(&owner, &server).await;
    let trial_id = a["trial_id"].as_str().unwrap();
    let stored = submit(
        &owner,
        &server,
        &json!({ "trial_id": trial_id, "record": record_for(&a) }),
    )
    .await;
    assert_eq!(stored.status(), StatusCode::CREATED);

    let get = |b: &Browser, id: String| b.http.get(server.url(&format!("/api/trials/{id}"))).send();
    expect_error(
        get(&owner, "not-a-uuid".into()).await.unwrap(),
        StatusCode::BAD_REQUEST,
        "not a UUID",
    )
    .await;
    expect_error(
        get(&owner, Uuid::new_v4().to_string()).await.unwrap(),
        StatusCode::NOT_FOUND,
        "no trial",
    )
    .await;
    let other = Browser::new(&server);
    expect_error(
        get(&other, trial_id.to_owned()).await.unwrap(),
        StatusCode::NOT_FOUND,
        "no trial",
    )
    .await;
    assert_eq!(get(&owner, trial_id.to_owned()).await.unwrap().status(), StatusCode::OK);
}

#[tokio::test]
async fn bad_submissions_are_refused_and_change_nothing() {
    let server = Server::start();
    let browser = Browser::new(&server);
    let a = assignment(&browser, &server).await;
    let trial_id = a["trial_id"].as_str().unwrap().to_owned();
    let good = json!({ "trial_id": trial_id, "record": record_for(&a) });
    let assignments = server.count("trial_assignments").await;

    let raw = |body: String, content_type: &'static str| {
        browser
            .http
            .post(server.url("/api/trials"))
            .header(CONTENT_TYPE, content_type)
            .body(body)
            .send()
    };

    // Not JSON at all, and JSON under the wrong content type.
    expect_error(
        raw("{not json".into(), "application/json").await.unwrap(),
        StatusCode::BAD_REQUEST,
        "as JSON",
    )
    .await;
    expect_error(
        raw(good.to_string(), "text/plain").await.unwrap(),
        StatusCode::UNSUPPORTED_MEDIA_TYPE,
        "application/json",
    )
    .await;

    // Unknown fields, at the top and inside the record.
    let mut extra = good.clone();
    extra["participant_id"] = json!(Uuid::new_v4());
    expect_error(
        submit(&browser, &server, &extra).await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "unknown field `participant_id`",
    )
    .await;
    let mut extra = good.clone();
    extra["record"]["time"] = json!(12.5);
    expect_error(
        submit(&browser, &server, &extra).await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "unknown field `time`",
    )
    .await;

    // The browser's frame report: a rate out of range, an unknown key in it.
    let mut slow = good.clone();
    slow["diagnostics"] = json!({ "ticks_per_second": -3.0, "frames_per_second": 20.0 });
    expect_error(
        submit(&browser, &server, &slow).await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "diagnostics.ticks_per_second must be between 0 and 1000, not -3",
    )
    .await;
    let mut odd = good.clone();
    odd["diagnostics"] = json!({ "gpu": "none" });
    expect_error(
        submit(&browser, &server, &odd).await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "unknown field `gpu`",
    )
    .await;

    // Missing record and malformed trial id.
    expect_error(
        submit(&browser, &server, &json!({ "trial_id": trial_id })).await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "missing field `record`",
    )
    .await;
    let mut bad_id = good.clone();
    bad_id["trial_id"] = json!("1234");
    expect_error(
        submit(&browser, &server, &bad_id).await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "trial_id",
    )
    .await;

    // Records that swarm-core rejects.
    let mut unknown_game = good.clone();
    unknown_game["record"]["game"] = json!("chess");
    expect_error(
        submit(&browser, &server, &unknown_game).await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "unknown game \"chess\"",
    )
    .await;
    let mut outside = good.clone();
    outside["record"]["parameter"] = json!(501);
    expect_error(
        submit(&browser, &server, &outside).await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "outside the domain",
    )
    .await;
    let mut empty_run = good.clone();
    empty_run["record"]["input"] = json!([{ "n": 0, "k": 1 }]);
    expect_error(
        submit(&browser, &server, &empty_run).await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "n = 0",
    )
    .await;

    // Valid records that do not match the assignment.
    let n = a["parameter"].as_u64().unwrap();
    let mut other_parameter = good.clone();
    other_parameter["record"]["parameter"] = json!(if n == 500 { 1 } else { n + 1 });
    expect_error(
        submit(&browser, &server, &other_parameter).await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "record.parameter",
    )
    .await;
    let mut other_seed = good.clone();
    other_seed["record"]["seed"] = json!(a["seed"].as_u64().unwrap() ^ 1);
    expect_error(
        submit(&browser, &server, &other_seed).await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "record.seed",
    )
    .await;
    let mut other_variant = good.clone();
    other_variant["record"]["variant"] = json!("diameter-force");
    expect_error(
        submit(&browser, &server, &other_variant).await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "record.variant",
    )
    .await;

    // A trial id never handed out, and one handed out to someone else.
    let mut made_up = good.clone();
    made_up["trial_id"] = json!(Uuid::new_v4());
    expect_error(
        submit(&browser, &server, &made_up).await,
        StatusCode::NOT_FOUND,
        "no trial",
    )
    .await;
    let other = Browser::new(&server);
    let theirs = assignment(&other, &server).await;
    let stolen = json!({ "trial_id": theirs["trial_id"], "record": record_for(&theirs) });
    expect_error(
        submit(&browser, &server, &stolen).await,
        StatusCode::NOT_FOUND,
        "no trial",
    )
    .await;

    // A body over the 2 MiB limit.
    let oversized = format!(
        r#"{{"trial_id":"{trial_id}","record":{{"game":"{}"}}}}"#,
        "x".repeat(2 * 1024 * 1024 + 100)
    );
    expect_error(
        raw(oversized, "application/json").await.unwrap(),
        StatusCode::PAYLOAD_TOO_LARGE,
        "limit",
    )
    .await;

    assert_eq!(server.count("trials").await, 0, "no refused submission was stored");
    assert_eq!(
        server.count("trial_assignments").await,
        assignments + 1,
        "only the other participant's start"
    );

    // The good submission still goes through once, and only once.
    assert_eq!(submit(&browser, &server, &good).await.status(), StatusCode::CREATED);
    // Sent again (a retry after a lost answer): the same receipt, nothing new stored.
    let again = submit(&browser, &server, &good).await;
    assert_eq!(again.status(), StatusCode::OK, "a resubmission is acknowledged");
    let receipt: Value = again.json().await.unwrap();
    assert_eq!(receipt["id"], good["trial_id"]);
    assert!(
        ["pending", "verified"].contains(&receipt["status"].as_str().unwrap()),
        "{receipt}"
    );
    // The same trial id with another record is refused: the first record stays.
    let mut changed = good.clone();
    changed["record"]["completion_ticks"] = json!(good["record"]["completion_ticks"].as_u64().unwrap() + 1);
    expect_error(
        submit(&browser, &server, &changed).await,
        StatusCode::CONFLICT,
        "already submitted with a different record",
    )
    .await;
    assert_eq!(server.count("trials").await, 1);
}

#[tokio::test]
async fn balanced_assignment_fills_the_levels_evenly() {
    let server = Server::start_with_args(&["--balanced", "varying-visualization"]);
    let mut counts = std::collections::HashMap::new();
    for round in 0..12 {
        // Each round a new participant: one's own level is held until won (held_levels.rs).
        let browser = Browser::new(&server);
        let response = start(&browser, &server, json!({ "game": "varying-visualization" })).await;
        assert_eq!(response.status(), StatusCode::CREATED);
        let assigned: Value = response.json().await.unwrap();
        let mode = assigned["parameter"].as_str().unwrap().to_owned();
        // Before this trial every mode had been played round / 4 times or one more: the
        // assigned mode must be one of the least played.
        let least = counts
            .values()
            .copied()
            .min()
            .filter(|_| counts.len() == 4)
            .unwrap_or(0);
        assert_eq!(
            *counts.get(&mode).unwrap_or(&0),
            least,
            "round {round}: {mode} in {counts:?}"
        );
        let record = common::abandoned_record(&assigned, vec![InputRun::keys(5, Keys::RIGHT)]);
        let body = json!({ "trial_id": assigned["trial_id"], "record": record });
        assert_eq!(submit(&browser, &server, &body).await.status(), StatusCode::CREATED);
        // The assignment balances analysable trials: this one counts once verified.
        let id = assigned["trial_id"].as_str().unwrap();
        assert_eq!(browser.await_verdict(&server, id).await["status"], "verified");
        *counts.entry(mode).or_insert(0) += 1;
    }
    assert_eq!(counts.len(), 4);
    assert!(counts.values().all(|c| *c == 3), "{counts:?}");

    // The flag refuses names that are no game.
    let unknown = std::process::Command::new(env!("CARGO_BIN_EXE_swarmcontrol"))
        .args([
            "serve",
            "--addr",
            "127.0.0.1:0",
            "--database-url",
            "sqlite::memory:",
            "--balanced",
            "chess",
        ])
        .output()
        .unwrap();
    assert!(!unknown.status.success());
    let stderr = String::from_utf8_lossy(&unknown.stderr);
    assert!(
        stderr.contains("--balanced: unknown game") && stderr.contains("chess"),
        "{stderr}"
    );
}

#[tokio::test]
async fn left_trials_do_not_make_a_level_look_played_for_the_balanced_assignment() {
    let server = Server::start_with_args(&["--balanced", "varying-visualization"]);
    let player = Browser::consented(&server).await;
    let play = |view: &'static str, left: bool| {
        let (server, player) = (&server, &player);
        async move {
            let a = server.assign_level(player, "varying-visualization", &json!(view)).await;
            let runs = vec![InputRun::keys(5, Keys::RIGHT)];
            let record = if left {
                common::left_record(&a, runs)
            } else {
                common::abandoned_record(&a, runs)
            };
            let body = json!({ "trial_id": a["trial_id"], "record": record });
            assert_eq!(submit(player, server, &body).await.status(), StatusCode::CREATED);
            let verdict = player.await_verdict(server, a["trial_id"].as_str().unwrap()).await;
            assert_eq!(verdict["status"], "verified", "{verdict}");
        }
    };
    // Two trials left at each of three views; one at "mean" played until the idle pause
    // ended it. Counting left trials, "mean" would be the least played view (1 against 2).
    for view in ["full-state", "convex-hull", "mean-variance"] {
        play(view, true).await;
        play(view, true).await;
    }
    play("mean", false).await;
    for round in 0..8 {
        // A new participant each time: nobody holds a level yet.
        let browser = Browser::new(&server);
        let response = start(&browser, &server, json!({ "game": "varying-visualization" })).await;
        assert_eq!(response.status(), StatusCode::CREATED);
        let assigned: Value = response.json().await.unwrap();
        assert_ne!(
            assigned["parameter"], "mean",
            "round {round}: the views whose trials were left count as unplayed"
        );
    }
}

#[tokio::test]
async fn unknown_api_routes_answer_json() {
    let server = Server::start();
    let browser = Browser::new(&server);
    expect_error(
        browser.http.get(server.url("/api/nothing")).send().await.unwrap(),
        StatusCode::NOT_FOUND,
        "no such",
    )
    .await;
    expect_error(
        browser.http.get(server.url("/api/trials/start")).send().await.unwrap(),
        StatusCode::METHOD_NOT_ALLOWED,
        "method",
    )
    .await;
}
