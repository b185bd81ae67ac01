//! A trial counts only if a person could have played it: a person's trial that arrives
//! sooner than its simulated time after its start is stored rejected as implausible,
//! shown so to its sender only, and in no one else's view; the same win submitted after
//! its played time is verified and counted. A completion code is earned by playing: trials
//! without input, or abandoned with less than the minimum of control, earn none. With a
//! completion secret each participant is shown their own code, which `swarmcontrol
//! check-code` accepts for them and refuses for anyone else, and the researcher's
//! completions list says who earned theirs. Runs on SQLite and, with
//! SWARM_TEST_POSTGRES_URL, on PostgreSQL.

mod common;

use std::time::Duration;

use common::{analysed_n, end_screen, Browser, Server};
use reqwest::header::AUTHORIZATION;
use reqwest::StatusCode;
use serde_json::{json, Value};
use swarm_core::input::InputRun;

const CODE: &str = "C1A2B3C4";
const KEY: &str = "researcher-key-for-tests-0123456789";
const SECRET: &str = "completion-secret-for-tests-0123";
/// A win of 71 ticks (1.18 s): short enough to wait for.
const WIN: &str = "robot-positioning-n1";

/// A browser that arrived through a Prolific study link as `pid`.
async fn recruited(server: &Server, pid: &str) -> Browser {
    let browser = Browser::consented(server).await;
    let (status, _) = browser.get(server, &format!("/?PROLIFIC_PID={pid}")).await;
    assert_eq!(status, StatusCode::OK);
    browser
}

/// The won fixture's level handed to `browser` now (the test-only assignment path, started
/// at this moment as a start through the API would be); its assignment.
async fn assign_now(server: &Server, browser: &Browser) -> Value {
    let record = common::won_fixture(WIN);
    let a = server
        .assign_level(browser, record["game"].as_str().unwrap(), &record["parameter"])
        .await;
    let now = time::OffsetDateTime::now_utc()
        .format(&time::format_description::well_known::Rfc3339)
        .unwrap();
    let pool = server.db_writer().await;
    sqlx::query("UPDATE trial_assignments SET created_at = $1 WHERE trial_id = $2")
        .bind(now)
        .bind(a["trial_id"].as_str().unwrap())
        .execute(&pool)
        .await
        .unwrap();
    pool.close().await;
    a
}

/// Submits the won fixture for `a`; the receipt's status and the trial id.
async fn submit_win(server: &Server, browser: &Browser, a: &Value) -> (String, String) {
    let mut record = common::won_fixture(WIN);
    record["seed"] = a["seed"].clone();
    let receipt = browser
        .post_json(
            server,
            "/api/trials",
            &json!({ "trial_id": a["trial_id"], "record": record }),
        )
        .await;
    (
        receipt["status"].as_str().expect("a receipt").to_owned(),
        receipt["id"].as_str().unwrap().to_owned(),
    )
}

#[tokio::test]
async fn a_win_sooner_than_it_could_be_played_is_rejected_and_one_in_time_counts() {
    let server = Server::start_with_args(&[
        "--plausibility-slack-seconds",
        "0",
        "--completion-code",
        CODE,
        "--completion-trials",
        "1",
    ]);
    let other = Browser::consented(&server).await;
    let other_win = server.genuine_win(&other, WIN, Some(common::fresh_seed())).await;
    let player = recruited(&server, "5f1e2d3c4b5a69788796a5b4").await;

    // At once after its start: 1.18 s of play in a few milliseconds.
    let a = assign_now(&server, &player).await;
    let (status, hurried) = submit_win(&server, &player, &a).await;
    assert_eq!(status, "rejected", "stored rejected at once, no replay");
    let view = player.get_json(&server, &format!("/api/trials/{hurried}")).await;
    assert_eq!(view["status"], "rejected", "{view}");
    let reason = view["rejection_reason"].as_str().unwrap();
    assert!(
        reason.starts_with("implausible: the record covers 1.2 s of play but arrived 0.")
            && reason.ends_with("after the trial's start (a trial cannot be played faster than real time; slack 0 s)"),
        "{reason}"
    );
    let status = player.get_json(&server, &format!("/api/trials/{hurried}/status")).await;
    assert_eq!(status["status"], "rejected", "{status}");
    let mine = end_screen(&player, &server, &hurried).await;
    assert!(
        mine.contains("This game was not counted") && mine.contains("implausible: the record covers"),
        "{mine}"
    );
    assert_eq!(mine.matches("star filled").count(), 0, "{mine}");
    assert!(
        !mine.contains(CODE) && mine.contains("Study progress: 0 of 1 game played"),
        "{mine}"
    );

    // Nobody else's: not the other's end screen, the results, the download, the trial itself.
    let theirs = end_screen(&other, &server, &other_win).await;
    assert!(!theirs.contains("faster than"), "no other finished game: {theirs}");
    let results = other.get_json(&server, "/api/results/robot-positioning").await;
    assert_eq!(analysed_n(&results), 1, "{results}");
    let (_, csv) = other.get(&server, "/results/robot-positioning/trials.csv").await;
    assert!(!csv.contains(&hurried), "{csv}");
    let (status, _) = other.get(&server, &format!("/api/trials/{hurried}")).await;
    assert_eq!(status, StatusCode::NOT_FOUND);
    let (status, _) = other.get(&server, &format!("/trials/{hurried}/end")).await;
    assert_eq!(status, StatusCode::NOT_FOUND);

    // The same win submitted once its played time has passed: verified and counted.
    let a = assign_now(&server, &player).await;
    tokio::time::sleep(Duration::from_millis(1400)).await;
    let (status, in_time) = submit_win(&server, &player, &a).await;
    assert_eq!(status, "pending");
    let verdict = player.await_verdict(&server, &in_time).await;
    assert_eq!(verdict["status"], "verified", "{verdict}");
    let mine = end_screen(&player, &server, &in_time).await;
    assert!(
        mine.contains(&format!("<strong class=\"completion-code\">{CODE}</strong>")),
        "{mine}"
    );
    let theirs = end_screen(&other, &server, &other_win).await;
    assert!(theirs.contains("1 other finished game"), "{theirs}");
    let results = other.get_json(&server, "/api/results/robot-positioning").await;
    assert_eq!(analysed_n(&results), 2, "{results}");
}

/// Starts a trial through the API and submits an honest abandoned record of it with `runs`
/// (then idle into the pause); its id once verified.
async fn abandoned(server: &Server, browser: &Browser, runs: Vec<InputRun>) -> String {
    let a = browser
        .post_json(server, "/api/trials/start", &json!({ "game": "robot-positioning" }))
        .await;
    let record = common::abandoned_record(&a, runs);
    let id = common::submit_record(browser, server, &a, &serde_json::to_value(&record).unwrap()).await;
    let verdict = browser.await_verdict(server, &id).await;
    assert_eq!(
        (&verdict["status"], &verdict["outcome"]),
        (&json!("verified"), &json!("abandoned")),
        "{verdict}"
    );
    id
}

/// One key tapped, 178 idle ticks, another tapped: 3 s from the first input to the last.
fn three_seconds_of_control() -> Vec<InputRun> {
    vec![InputRun::keys(1, 1), InputRun::keys(178, 0), InputRun::keys(1, 2)]
}

#[tokio::test]
async fn trials_without_input_or_control_earn_no_completion_code() {
    let server = Server::start_with_args(&[
        "--completion-code",
        CODE,
        "--completion-trials",
        "3",
        "--completion-min-control-seconds",
        "3",
    ]);
    let browser = recruited(&server, "W1NOINPUT").await;
    // Three trials of `[{"n": 600, "k": 0}]`: no key ever pressed, idled into the pause.
    let mut last = String::new();
    for _ in 0..3 {
        last = abandoned(&server, &browser, vec![]).await;
        let view = browser.get_json(&server, &format!("/api/trials/{last}")).await;
        assert_eq!(view["input"], json!([{"n": 600, "k": 0}]), "{view}");
        assert_eq!(view["end_reason"], "idle", "{view}");
    }
    let end = end_screen(&browser, &server, &last).await;
    assert!(end.contains("Study progress: 0 of 3 games played"), "{end}");
    assert!(!end.contains(CODE), "{end}");
    // Half a second of input is not 3 s under control.
    let short = abandoned(&server, &browser, vec![InputRun::keys(30, 1)]).await;
    assert!(end_screen(&browser, &server, &short)
        .await
        .contains("Study progress: 0 of 3"));
    // Three trials played for 3 s each earn it.
    for _ in 0..3 {
        last = abandoned(&server, &browser, three_seconds_of_control()).await;
    }
    let end = end_screen(&browser, &server, &last).await;
    assert!(
        end.contains(&format!("<strong class=\"completion-code\">{CODE}</strong>")),
        "{end}"
    );
}

fn shown_code(end: &str) -> String {
    let start = end.find("<strong class=\"completion-code\">").expect("a code") + 32;
    end[start..start + end[start..].find('<').unwrap()].to_owned()
}

fn check_code(participant: &str, code: &str) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_swarmcontrol"))
        .args(["check-code", "--secret", SECRET, "--participant", participant, code])
        .env_remove("SWARMCONTROL_COMPLETION_SECRET")
        .output()
        .unwrap()
}

#[tokio::test]
async fn each_participant_is_shown_their_own_code_which_checks_out_for_them_only() {
    let server = Server::start_with_args(&[
        "--completion-secret",
        SECRET,
        "--completion-trials",
        "1",
        "--researcher-key",
        KEY,
    ]);
    let first = recruited(&server, "WORKER-ONE").await;
    let second = recruited(&server, "WORKER-TWO").await;
    let _idle = recruited(&server, "WORKER-IDLE").await;
    let one = shown_code(
        &end_screen(
            &first,
            &server,
            &abandoned(&server, &first, three_seconds_of_control()).await,
        )
        .await,
    );
    let two = shown_code(
        &end_screen(
            &second,
            &server,
            &abandoned(&server, &second, three_seconds_of_control()).await,
        )
        .await,
    );
    assert_eq!(one.len(), 10);
    assert!(
        one.bytes()
            .all(|b| b.is_ascii_uppercase() || (b'2'..=b'7').contains(&b)),
        "{one}"
    );
    assert_ne!(one, two);

    let ok = check_code("WORKER-ONE", &one);
    assert!(ok.status.success(), "{ok:?}");
    assert_eq!(
        String::from_utf8_lossy(&ok.stdout),
        format!("{one} is the completion code of participant WORKER-ONE.\n")
    );
    assert!(
        check_code("WORKER-ONE", &one.to_lowercase()).status.success(),
        "typed in lower case"
    );
    let refused = check_code("WORKER-TWO", &one);
    assert_eq!(refused.status.code(), Some(1), "{refused:?}");
    assert!(
        String::from_utf8_lossy(&refused.stderr).contains("is not the completion code of participant WORKER-TWO"),
        "{refused:?}"
    );

    // The researcher's list: everyone recruited, whether they earned their code, which.
    let url = server.url("/results/completions.csv");
    let public = first.http.get(&url).send().await.unwrap();
    assert_eq!(public.status(), StatusCode::FORBIDDEN);
    let response = first
        .http
        .get(&url)
        .header(AUTHORIZATION, format!("Bearer {KEY}"))
        .send()
        .await
        .unwrap();
    assert_eq!(response.status(), StatusCode::OK);
    assert_eq!(response.headers()["cache-control"], "no-store");
    let csv = response.text().await.unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "service,participant,study,session,first_seen_at,trials_counted,trials_checking,earned,code"
    );
    let row = |pid: &str| {
        let line = lines
            .iter()
            .find(|l| l.starts_with(&format!("prolific,{pid},")))
            .unwrap();
        let cells: Vec<&str> = line.split(',').collect();
        (cells[5].to_owned(), cells[7].to_owned(), cells[8].to_owned())
    };
    assert_eq!(row("WORKER-ONE"), ("1".to_owned(), "yes".to_owned(), one));
    assert_eq!(row("WORKER-TWO"), ("1".to_owned(), "yes".to_owned(), two));
    assert_eq!(row("WORKER-IDLE").1, "no");
    assert_eq!(lines.len(), 4, "{csv}");
}
