//! Experiments as files: a file dropped into the `--experiments` folder, with no Rust
//! change, is served, assigned with its version, verified by replay (a forgery rejected),
//! analysed and downloaded like a built-in game; a trial is verified under the version of
//! the file it was assigned under after the file is edited. A bad file (or a misnamed one,
//! or one with a built-in game's name) stops the start before the store opens, with a
//! message naming the file and the field. `swarmcontrol check-experiment` draws a file's
//! sampled start scenes and refuses a bad file.

mod common;

use std::path::Path;
use std::process::Command;

use common::{submit_record, Browser, Server};
use serde_json::{json, Value};
use swarm_core::game::ParameterValue;
use swarm_core::input::{ControlInput, InputLog, Keys};
use swarm_core::outcome::Outcome;
use swarm_core::record::TrialRecord;
use swarm_core::sim::Simulation;

/// One robot two units left of a goal: holding right wins in about a second.
fn reach_the_goal(goal_x: f32) -> String {
    json!({
        "format": 1,
        "name": "reach-the-goal",
        "title": "Reach the goal",
        "how_to_play": ["Hold the right arrow."],
        "science": ["A test experiment."],
        "parameter": {"label": "Number of robots", "integers": {"min": 1, "max": 3, "step": 1}},
        "time_limit_s": 60,
        "setup": {
            "walls": [{"box": {"center": [10, 19.8], "half": [10, 0.2]}}],
            "robots": {"count": "level", "radius": 0.5, "force": 50,
                       "spawn": {"grid": {"per_row": 1, "x": "5", "y": "4 + 2 * row"}}},
            "goals": [{"shape": {"circle": {"radius": 0.5}}, "at": [goal_x, 4]}],
            "input": {"keys": {"ramp_ticks": 0}},
            "win": {"kind": "robots-on-goals", "capture_radius": 0.5}
        }
    })
    .to_string()
}

/// The won record of an assignment of `text`'s experiment: right held until the win.
fn won_record(text: &str, a: &Value) -> TrialRecord {
    let game = swarm_core::experiment::load(text).unwrap();
    let parameter: ParameterValue = serde_json::from_value(a["parameter"].clone()).unwrap();
    let seed = a["seed"].as_u64().unwrap();
    let mut sim = Simulation::new(game.scene(&parameter, None, seed).unwrap(), seed);
    let mut log = InputLog::new();
    loop {
        let input = ControlInput::keys(Keys::RIGHT);
        log.push(input);
        if sim.step(input) {
            break;
        }
        assert!(sim.tick() < 600, "holding right wins");
    }
    TrialRecord {
        game: game.name.to_owned(),
        variant: None,
        parameter,
        seed,
        completion_ticks: sim.tick(),
        input: log,
        outcome: Outcome::Won,
        end_reason: None,
    }
}

fn folder_with(files: &[(&str, &str)]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    dir
}

fn arg(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[tokio::test]
async fn a_dropped_file_is_played_verified_and_analysed_like_a_built_in_game() {
    let text = reach_the_goal(7.0);
    let folder = folder_with(&[("reach-the-goal.json", &text)]);
    let server = Server::start_with_args(&["--experiments", arg(folder.path())]);
    let browser = Browser::consented(&server).await;

    // Its pages: the landing card, /play and /sandbox, with the definition for the client.
    let (status, landing) = browser.get(&server, "/").await;
    assert!(status.is_success() && landing.contains("Reach the goal"), "{status}");
    let (status, play) = browser.get(&server, "/play/reach-the-goal").await;
    assert!(status.is_success(), "{status}");
    assert!(play.contains("id=\"experiment-definitions\"") && play.contains("reach-the-goal"));
    let (status, _) = browser.get(&server, "/sandbox/reach-the-goal?parameter=2").await;
    assert!(status.is_success(), "{status}");

    // Server-side assignment, stored with the definition's version.
    let a = browser
        .post_json(&server, "/api/trials/start", &json!({"game": "reach-the-goal"}))
        .await;
    assert_eq!(a["game"], "reach-the-goal", "{a}");
    let version = swarm_core::experiment::load(&text).unwrap().version.unwrap();
    let pool = server.db().await;
    let (stored,): (String,) = sqlx::query_as("SELECT definition_version FROM trial_assignments WHERE trial_id = $1")
        .bind(a["trial_id"].as_str().unwrap())
        .fetch_one(&pool)
        .await
        .unwrap();
    assert_eq!(stored, version);

    // A genuine win, verified by the server's replay; a forged one rejected.
    let record = won_record(&text, &a);
    let id = submit_record(&browser, &server, &a, &serde_json::to_value(&record).unwrap()).await;
    let verdict = browser.await_verdict(&server, &id).await;
    assert_eq!(verdict["status"], "verified", "{verdict}");
    let b = browser
        .post_json(&server, "/api/trials/start", &json!({"game": "reach-the-goal"}))
        .await;
    let mut forged = won_record(&text, &b);
    forged.completion_ticks -= 1;
    let id = submit_record(&browser, &server, &b, &serde_json::to_value(&forged).unwrap()).await;
    assert_eq!(browser.await_verdict(&server, &id).await["status"], "rejected");

    // Its results and downloads.
    let results = browser.get_json(&server, "/api/results/reach-the-goal").await;
    assert!(results.to_string().contains("\"won\""), "{results}");
    let (status, page) = browser.get(&server, "/results/reach-the-goal").await;
    assert!(status.is_success() && page.contains("Reach the goal"), "{status}");
    let (status, csv) = browser.get(&server, "/results/reach-the-goal/trials.csv").await;
    assert!(status.is_success(), "{status}");
    // The download holds the verified trial (the rejected one is not analysed).
    assert_eq!(csv.lines().filter(|l| l.contains("reach-the-goal")).count(), 1, "{csv}");
    assert!(
        csv.contains(&format!(",reach-the-goal,original,{version},{},won,", a["parameter"])),
        "the row names the definition's version: {csv}"
    );
    pool.close().await;
}

#[tokio::test]
async fn a_trial_is_verified_under_the_version_it_was_assigned_under() {
    let first = reach_the_goal(7.0);
    let folder = folder_with(&[("reach-the-goal.json", &first)]);
    // No verification workers: the trial stays pending across the edit.
    let server = Server::start_with_args(&["--experiments", arg(folder.path()), "--verify-workers", "0"]);
    let browser = Browser::consented(&server).await;
    let a = browser
        .post_json(&server, "/api/trials/start", &json!({"game": "reach-the-goal"}))
        .await;
    let id = submit_record(
        &browser,
        &server,
        &a,
        &serde_json::to_value(won_record(&first, &a)).unwrap(),
    )
    .await;

    // The researcher moves the goal: under the new file that log no longer wins.
    let edited = reach_the_goal(12.0);
    std::fs::write(folder.path().join("reach-the-goal.json"), &edited).unwrap();
    let server = server.restart_with_args(&["--experiments", arg(folder.path())]);
    let verdict = browser.await_verdict(&server, &id).await;
    assert_eq!(
        verdict["status"], "verified",
        "verified under the version it was played under: {verdict}"
    );
    // Its replay page hands the browser that version too, not the file as it is now.
    let (status, page) = browser.get(&server, &format!("/trials/{id}/replay")).await;
    assert_eq!(status, reqwest::StatusCode::OK, "{page}");
    let from = page.find(r#"id="experiment-definitions">"#).unwrap() + r#"id="experiment-definitions">"#.len();
    let sources: Vec<String> =
        serde_json::from_str(&page[from..from + page[from..].find("</script>").unwrap()]).unwrap();
    let carried = swarm_core::experiment::load_checked_source(&sources[0]).unwrap();
    assert_eq!(carried.version, swarm_core::experiment::load(&first).unwrap().version);
    // New trials get the new version.
    let b = browser
        .post_json(&server, "/api/trials/start", &json!({"game": "reach-the-goal"}))
        .await;
    let id = submit_record(
        &browser,
        &server,
        &b,
        &serde_json::to_value(won_record(&edited, &b)).unwrap(),
    )
    .await;
    assert_eq!(browser.await_verdict(&server, &id).await["status"], "verified");
}

#[tokio::test]
async fn a_record_is_accepted_under_its_version_when_the_file_narrowed_since_its_start() {
    let first = reach_the_goal(7.0);
    let folder = folder_with(&[("reach-the-goal.json", &first)]);
    let server = Server::start_with_args(&["--experiments", arg(folder.path())]);
    // A start at level 2 or 3 (each participant's level is held: a new one per try).
    let mut found = None;
    for _ in 0..40 {
        let browser = Browser::consented(&server).await;
        let a = browser
            .post_json(&server, "/api/trials/start", &json!({"game": "reach-the-goal"}))
            .await;
        if a["parameter"].as_u64().unwrap() >= 2 {
            found = Some((browser, a));
            break;
        }
    }
    let (browser, a) = found.expect("a level above 1 in 40 draws of three levels");
    let record = serde_json::to_value(won_record(&first, &a)).unwrap();

    // The researcher narrows the domain to one robot and restarts before the trial is sent.
    let mut narrowed: Value = serde_json::from_str(&first).unwrap();
    narrowed["parameter"]["integers"]["max"] = json!(1);
    std::fs::write(folder.path().join("reach-the-goal.json"), narrowed.to_string()).unwrap();
    let server = server.restart_with_args(&["--experiments", arg(folder.path())]);
    let id = submit_record(&browser, &server, &a, &record).await;
    assert_eq!(browser.await_verdict(&server, &id).await["status"], "verified");
    // A record of no trial still gets its own error.
    let response = browser
        .http
        .post(server.url("/api/trials"))
        .json(&json!({"trial_id": uuid::Uuid::new_v4(), "record": record}))
        .send()
        .await
        .unwrap();
    assert_eq!(response.status(), reqwest::StatusCode::UNPROCESSABLE_ENTITY);
}

/// Starts the server binary on `folder` and returns its exit status and stderr; it must not
/// get as far as listening.
fn start_fails(folder: &Path, database: &Path) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_swarmcontrol"))
        .args(["serve", "--addr", "127.0.0.1:0", "--experiments", arg(folder)])
        .arg("--database-url")
        .arg(format!("sqlite://{}", database.display()))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        !stdout.contains("listening"),
        "a bad folder must not be served: {stdout}"
    );
    (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn a_bad_file_stops_the_start_with_its_message_and_nothing_is_served() {
    let good = reach_the_goal(7.0);
    let mut bad: Value = serde_json::from_str(&good).unwrap();
    bad["name"] = json!("zz-bad");
    bad["setup"]["robots"]["count"] = json!(100000);
    bad["setup"]["robots"]["spawn"] = json!({"uniform": {"min": [1, 1], "max": [5, 5]}});
    let folder = folder_with(&[("reach-the-goal.json", &good), ("zz-bad.json", &bad.to_string())]);
    let db = tempfile::tempdir().unwrap();
    let database = db.path().join("store.db");
    let (ok, stderr) = start_fails(folder.path(), &database);
    assert!(!ok);
    assert!(
        stderr.contains("zz-bad.json: setup.robots.count")
            && stderr.contains("100000 robots; an experiment has 1 to 1000"),
        "{stderr}"
    );
    assert!(!database.exists(), "nothing was started: not even the store");

    let folder = folder_with(&[("wrong-name.json", &good)]);
    let (ok, stderr) = start_fails(folder.path(), &database);
    assert!(!ok && stderr.contains("must be called reach-the-goal.json"), "{stderr}");
    let folder = folder_with(&[(
        "varying-number.json",
        include_str!("../../shared/experiments/varying-number.json"),
    )]);
    let (ok, stderr) = start_fails(folder.path(), &database);
    assert!(
        !ok && stderr.contains("\"varying-number\" is the name of a built-in game"),
        "{stderr}"
    );
}

#[tokio::test]
async fn the_repository_experiments_folder_loads_and_is_served() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments");
    let loaded = std::fs::read_dir(&folder).unwrap().count();
    assert!(loaded >= 1);
    let server = Server::start_with_args(&["--experiments", arg(&folder)]);
    let browser = Browser::consented(&server).await;
    for entry in std::fs::read_dir(&folder).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_stem().unwrap().to_str().unwrap().to_owned();
        for page in [format!("/play/{name}"), format!("/results/{name}")] {
            let (status, _) = browser.get(&server, &page).await;
            assert!(status.is_success(), "{page}: {status}");
        }
        let a = browser
            .post_json(&server, "/api/trials/start", &json!({"game": name}))
            .await;
        assert_eq!(a["game"], name.as_str(), "{a}");
    }
}

#[test]
fn check_experiment_checks_a_file_and_draws_its_start_scenes() {
    let out_dir = tempfile::tempdir().unwrap();
    let picture = out_dir.path().join("scenes.svg");
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments/block-pushing-by-number.json");
    let out = Command::new(env!("CARGO_BIN_EXE_swarmcontrol"))
        .args(["check-experiment", arg(&file), "--picture", arg(&picture)])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.starts_with("ok: block-pushing-by-number"), "{stdout}");
    assert!(
        stdout.contains("robots at the sampled levels: 1, 4, 8, 12, 16"),
        "{stdout}"
    );
    let svg = std::fs::read_to_string(&picture).unwrap();
    assert!(svg.starts_with("<svg"), "{svg}");
    for level in [1, 4, 8, 12, 16] {
        assert!(svg.contains(&format!("Number of robots = {level}<")), "panel {level}");
    }
    // 16 robots drawn in the last panel, with the six blocks and three goals of every panel.
    assert_eq!(svg.matches("class=\"robot\"").count(), 1 + 4 + 8 + 12 + 16);

    let bad = out_dir.path().join("bad.json");
    std::fs::write(
        &bad,
        reach_the_goal(7.0).replace("\"robots-on-goals\"", "\"robots-in-goals\""),
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_swarmcontrol"))
        .args(["check-experiment", arg(&bad)])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && stderr.contains("bad.json: setup.win.kind: unknown variant `robots-in-goals`"),
        "{stderr}"
    );
}
