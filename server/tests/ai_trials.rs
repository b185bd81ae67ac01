//! Trials of the automatic controller (`/watch`) against the real binary: started with a
//! controller and the viewer's world, stored with source "ai" and the preset, and left out
//! of the default results, downloads, stars and the end screen, there alone with
//! `source=ai`; bad AI starts are 422 JSON errors that store nothing. And the `/watch` page
//! itself: it carries its settings and answers bad ones with a 400.

mod common;

use common::{Browser, Server};
use reqwest::StatusCode;
use serde_json::{json, Value};
use swarm_core::controller::ai_trial::{self, AiOutcome};
use swarm_core::controller::autopilot::Autopilot;
use swarm_core::controller::config::Preset;
use swarm_core::game::ParameterValue;
use swarm_core::games::journal_maze;
use swarm_core::input::{InputLog, InputRun};
use swarm_core::record::{Outcome, TrialRecord};

async fn post(browser: &Browser, server: &Server, path: &str, body: &Value) -> reqwest::Response {
    browser.http.post(server.url(path)).json(body).send().await.unwrap()
}

async fn started(browser: &Browser, server: &Server, body: Value) -> Value {
    let response = post(browser, server, "/api/trials/start", &body).await;
    assert_eq!(response.status(), StatusCode::CREATED, "{body}");
    response.json().await.unwrap()
}

async fn submitted(browser: &Browser, server: &Server, assignment: &Value, record: &TrialRecord) -> String {
    let body = json!({ "trial_id": assignment["trial_id"], "record": record });
    let response = post(browser, server, "/api/trials", &body).await;
    assert_eq!(response.status(), StatusCode::CREATED);
    let receipt: Value = response.json().await.unwrap();
    receipt["id"].as_str().unwrap().to_owned()
}

async fn error(response: reqwest::Response, needle: &str) {
    assert_eq!(response.status(), StatusCode::UNPROCESSABLE_ENTITY);
    let body: Value = response.json().await.unwrap();
    let message = body["error"].as_str().expect("a JSON error");
    assert!(message.contains(needle), "{message:?} should mention {needle:?}");
}

/// A real run of the controller on the journal maze (noise 5, hexagon, seed 3), as the
/// watch page would store it.
fn journal_run() -> TrialRecord {
    let scene = journal_maze::GAME
        .scene(&ParameterValue::Integer(5), Some("hexagon"), 3)
        .unwrap();
    let pilot = Autopilot::for_scene(&scene, Preset::ViPfOr.config()).unwrap();
    let trial = ai_trial::run(scene, pilot, 3, journal_maze::GAME.max_ticks);
    assert_eq!(trial.outcome, AiOutcome::Delivered);
    trial.to_record(&journal_maze::GAME, Some("hexagon"), ParameterValue::Integer(5), 3)
}

/// The won "Varying number" fixture at 30 robots (its layout has no randomness, so it wins
/// on any seed) with `seed`: the results count verified trials only, so these must be real.
fn won_n30(seed: u64) -> TrialRecord {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/fixtures/won-varying-number-n30.json"
    );
    let mut record: TrialRecord = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    record.seed = seed;
    record
}

/// A person's trial of "Varying number" at 30 robots (the test-only assignment path).
async fn human_n30(browser: &Browser, server: &Server) -> Value {
    server.assign_level(browser, "varying-number", &json!(30)).await
}

async fn results(browser: &Browser, server: &Server, query: &str) -> Value {
    let (status, body) = browser
        .get(server, &format!("/api/results/varying-number{query}"))
        .await;
    assert_eq!(status, StatusCode::OK, "{body}");
    serde_json::from_str(&body).unwrap()
}

#[tokio::test]
async fn ai_trials_are_stored_as_ai_and_kept_out_of_the_human_results() {
    let server = Server::start();
    let browser = Browser::new(&server);

    // The journal maze, with the viewer's world and the controller's real run.
    let a = started(
        &browser,
        &server,
        json!({ "game": "journal-maze", "controller": "vi-pf-or", "variant": "hexagon", "parameter": 5, "seed": 3 }),
    )
    .await;
    assert_eq!(
        (&a["game"], &a["variant"], &a["parameter"], &a["seed"], &a["controller"]),
        (
            &json!("journal-maze"),
            &json!("hexagon"),
            &json!(5),
            &json!(3),
            &json!("vi-pf-or")
        )
    );
    let record = journal_run();
    let journal_id = submitted(&browser, &server, &a, &record).await;
    let (status, body) = browser.get(&server, &format!("/api/trials/{journal_id}")).await;
    assert_eq!(status, StatusCode::OK);
    let view: Value = serde_json::from_str(&body).unwrap();
    assert_eq!(
        (&view["source"], &view["controller"]),
        (&json!("ai"), &json!("vi-pf-or"))
    );
    assert_eq!(view["completion_ticks"], record.completion_ticks);
    assert!(
        view["input"][0]["u"].is_array(),
        "the controller's force runs are stored"
    );

    // Varying number: a person's trial and the controller's, at 30 robots.
    let human = human_n30(&browser, &server).await;
    assert!(human.get("controller").is_none(), "a human assignment is as before");
    let seed = human["seed"].as_u64().unwrap();
    let human_id = submitted(&browser, &server, &human, &won_n30(seed)).await;
    let ai = started(
        &browser,
        &server,
        json!({ "game": "varying-number", "controller": "bfs-pf-or", "parameter": 30, "seed": 7 }),
    )
    .await;
    assert_eq!(
        (&ai["parameter"], &ai["variant"]),
        (&json!(30), &json!("constant-total-force"))
    );
    let ai_id = submitted(&browser, &server, &ai, &won_n30(7)).await;
    for id in [&journal_id, &human_id, &ai_id] {
        assert_eq!(browser.await_verdict(&server, id).await["status"], "verified");
    }

    let pool = server.db().await;
    let rows: Vec<(String, String, Option<String>)> =
        sqlx::query_as("SELECT id, source, controller FROM trials ORDER BY created_at, id")
            .fetch_all(&pool)
            .await
            .unwrap();
    let find = |id: &str| rows.iter().find(|r| r.0 == id).cloned().unwrap();
    assert_eq!(
        find(&journal_id),
        (journal_id.clone(), "ai".into(), Some("vi-pf-or".into()))
    );
    assert_eq!(find(&ai_id), (ai_id.clone(), "ai".into(), Some("bfs-pf-or".into())));
    assert_eq!(find(&human_id), (human_id.clone(), "live".into(), None));

    // The default ("all": every human trial) and "live" leave the AI out, in memory and
    // through SQL (a date range); "ai" has only it. Twice, so the in-memory table is read
    // from scratch and then incrementally.
    for _ in 0..2 {
        for query in ["", "?source=all", "?source=live", "?from=2000-01-01", "?mine=true"] {
            let r = results(&browser, &server, query).await;
            assert_eq!(
                (&r["counts"]["completed"], &r["counts"]["live"], &r["counts"]["ai"]),
                (&json!(1), &json!(1), &json!(0)),
                "{query}: {}",
                r["counts"]
            );
        }
        for query in ["?source=ai", "?source=ai&from=2000-01-01", "?source=ai&mine=true"] {
            let r = results(&browser, &server, query).await;
            assert_eq!(
                (&r["counts"]["completed"], &r["counts"]["live"], &r["counts"]["ai"]),
                (&json!(1), &json!(0), &json!(1)),
                "{query}: {}",
                r["counts"]
            );
            let level: Vec<&Value> = r["levels"].as_array().unwrap().iter().filter(|l| l["n"] == 1).collect();
            assert_eq!(level.len(), 1, "the AI's one trial in its group");
        }
    }
    let (_, page) = browser.get(&server, "/results/varying-number?source=ai").await;
    assert!(page.contains("1 played by the automatic controller"));
    assert!(page.contains("<a href=\"/watch?world=varying-number\">Watch the AI play it</a>"));
    assert!(page.contains("<option value=\"ai\" selected>ai</option>"));

    // Downloads: the same split, with the origin and the controller in the columns.
    let (_, csv) = browser.get(&server, "/results/varying-number/trials.csv").await;
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert_eq!(header[17..19], ["controller", "rejection_reason"]);
    assert_eq!(csv.lines().count(), 2, "the header and the human trial: {csv}");
    assert!(csv.contains(&human_id) && !csv.contains(&ai_id));
    let (_, jsonl) = browser.get(&server, "/results/trials.jsonl?source=ai").await;
    let lines: Vec<Value> = jsonl.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 2, "both AI trials, of both games");
    for line in &lines {
        assert_eq!(line["origin"], "ai");
        // The watcher, as a pseudonym (their id is their cookie).
        let watcher = browser.cookie("participant").unwrap();
        assert_eq!(line["participant"], common::published_participant("ai", &watcher));
    }
    assert!(lines
        .iter()
        .any(|l| l["controller"] == "vi-pf-or" && l["game"] == "journal-maze"));

    // Watching the AI win earns no stars and is not in the end screen's plot.
    let (_, end) = browser.get(&server, &format!("/trials/{human_id}/end")).await;
    assert!(end.contains("1 game won"), "the human win only: {end}");
}

#[tokio::test]
async fn bad_ai_starts_are_refused_and_store_nothing() {
    let server = Server::start();
    let browser = Browser::new(&server);
    let start = |body: Value| {
        let (browser, server) = (&browser, &server);
        async move { post(browser, server, "/api/trials/start", &body).await }
    };
    error(
        start(json!({ "game": "journal-maze", "controller": "vi-pf-or-turbo" })).await,
        "unknown controller \"vi-pf-or-turbo\"; the controllers are vi, vi-pf, vi-or, bfs-pf-or, vi-pf-or, ours",
    )
    .await;
    error(
        start(json!({ "game": "foraging", "controller": "vi" })).await,
        "cannot play foraging",
    )
    .await;
    error(
        start(json!({ "game": "varying-noise", "controller": "vi" })).await,
        "cannot play varying-noise",
    )
    .await;
    error(
        start(json!({ "game": "varying-number", "parameter": 30 })).await,
        "only an AI trial",
    )
    .await;
    error(
        start(json!({ "game": "varying-number", "seed": 4 })).await,
        "only an AI trial",
    )
    .await;
    error(
        start(json!({ "game": "journal-maze", "controller": "vi", "parameter": 500 })).await,
        "500",
    )
    .await;
    error(
        start(json!({ "game": "journal-maze", "controller": "vi", "variant": "octagon" })).await,
        "octagon",
    )
    .await;
    error(
        start(json!({ "game": "journal-maze", "controller": "vi", "seed": 9007199254740992u64 })).await,
        "seed",
    )
    .await;
    assert_eq!(server.count("trial_assignments").await, 0);

    // An AI assignment takes only its own world's record.
    let a = started(
        &browser,
        &server,
        json!({ "game": "journal-maze", "controller": "vi", "parameter": 25, "seed": 2 }),
    )
    .await;
    let mut record = TrialRecord {
        game: "journal-maze".into(),
        variant: None,
        parameter: ParameterValue::Integer(5),
        seed: 2,
        input: InputLog::from_runs(vec![InputRun::keys(10, 0)]),
        outcome: Outcome::Abandoned,
        completion_ticks: 10,
        end_reason: None,
    };
    let body = |r: &TrialRecord| json!({ "trial_id": a["trial_id"], "record": r });
    error(
        post(&browser, &server, "/api/trials", &body(&record)).await,
        "parameter",
    )
    .await;
    record.parameter = ParameterValue::Integer(25);
    let response = post(&browser, &server, "/api/trials", &body(&record)).await;
    assert_eq!(response.status(), StatusCode::CREATED);
    assert_eq!(server.count("trials").await, 1);
}

#[tokio::test]
async fn the_watch_page_carries_its_settings_and_refuses_bad_ones() {
    let server = Server::start();
    let browser = Browser::new(&server);
    let (status, html) = browser
        .get(
            &server,
            "/watch?world=journal-maze&preset=vi-pf-or&noise=5&shape=hexagon&seed=3",
        )
        .await;
    assert_eq!(status, StatusCode::OK);
    assert!(html.contains(
        r#"data-world="journal-maze" data-preset="vi-pf-or" data-robots="" data-noise="5" data-shape="hexagon" data-view="" data-seed="3""#
    ));
    let html = common::unhashed(&html);
    assert!(html.contains(r#"<script type="module" src="/static/js/watch.js"></script>"#));
    assert!(
        html.contains(r#"id="client-glue" href="/static/watch-pkg/swarm_client.js""#)
            && html.contains(r#"id="client-module" href="/static/watch-pkg/swarm_client_bg.wasm""#),
        "/watch runs the bundle with the controller"
    );
    assert!(
        html.contains(r#"role="img" aria-label="The field of journal-maze"#),
        "the canvas has an accessible name"
    );
    for world in ["journal-maze", "varying-number", "varying-visualization"] {
        assert!(html.contains(&format!("<option value=\"{world}\"")), "{world}");
    }
    assert!(
        !html.contains("<option value=\"varying-noise\""),
        "the pyramid is no S-maze"
    );
    for name in ["policy", "region", "statistics", "field", "control"] {
        assert!(html.contains(&format!("data-overlay=\"{name}\" checked")));
    }
    for speed in [1, 4, 16] {
        assert!(html.contains(&format!("data-watch=\"speed-{speed}\"")));
    }
    for lab in [
        "lab-mean",
        "lab-variance",
        "lab-hybrid-coded",
        "lab-hybrid-demo",
        "lab-hybrid-paper",
    ] {
        assert!(html.contains(&format!("<option value=\"{lab}\"")), "{lab} is offered");
    }
    let (status, html) = browser
        .get(&server, "/watch?world=lab-hybrid-coded&noise=2&seed=4&robots=300")
        .await;
    assert_eq!(status, StatusCode::OK, "a lab run ignores the maze's robot count");
    assert!(
        html.contains(r#"data-lab="lab-hybrid-coded" data-noise="2" data-seed="4""#),
        "{html}"
    );
    assert!(
        !html.contains("data-watch=\"hand-back\""),
        "nobody takes a lab run over"
    );
    assert!(!html.contains("data-overlay=\"policy\""), "a lab run has no plan");
    assert!(html.contains("data-overlay=\"statistics\" checked") && html.contains("data-overlay=\"control\" checked"));
    let (_, html) = browser.get(&server, "/watch?speed=16").await;
    assert!(
        html.contains(r#"data-watch="speed-16" aria-pressed="true""#)
            && html.contains(r#"data-watch="speed-1" aria-pressed="false""#),
        "a run watched again starts at the speed in its address"
    );
    let (status, html) = browser.get(&server, "/watch?world=lab-mean&noise=101").await;
    assert_eq!(status, StatusCode::BAD_REQUEST);
    assert!(html.contains("up to 100"), "{html}");

    let (status, _) = browser.get(&server, "/watch").await;
    assert_eq!(status, StatusCode::OK, "every setting has a default");
    let (status, _) = browser.get(&server, "/watch?clock=manual").await;
    assert_eq!(status, StatusCode::OK, "the test clock passes through to the client");

    for (query, needle) in [
        ("preset=vi-xx", "there is no preset"),
        (
            "world=foraging",
            "no world &quot;foraging&quot;; the worlds are journal-maze, varying-number",
        ),
        ("robots=0", "at least 1"),
        ("robots=501", "up to 500"),
        ("noise=-1", "noise"),
        ("shape=star", "no shape"),
        ("view=blurry", "no view"),
        ("seed=abc", "seed"),
        ("speed=3", "the speed must be 1, 4 or 16"),
    ] {
        let (status, html) = browser.get(&server, &format!("/watch?{query}")).await;
        assert_eq!(status, StatusCode::BAD_REQUEST, "{query}");
        assert!(html.contains(needle), "{query}: {html}");
    }
}
