//! `swarmcontrol replay` against a real server's download: an untouched JSON Lines download
//! with input logs replays to every row's outcome, time and final-state hash; a row whose
//! time, outcome or hash is changed, or whose log is cut, fails the run naming the row; a
//! download without logs is refused saying how to make one; a file experiment's trial needs
//! its file (`--experiments`), or from its dataset (`dataset.zip`), which carries it; `--measures` gives the derived measures a hand count gives. Runs on SQLite and, with SWARM_TEST_POSTGRES_URL, on
//! PostgreSQL.

mod common;

use std::path::Path;
use std::process::Command;

use common::{abandoned_record, fresh_seed, submit_record, Browser, Server};
use serde_json::{json, Value};
use swarm_core::input::InputRun;

/// A download of a few verified trials with input logs: wins of three games, and one
/// abandoned trial of a known log (60 ticks of right, then idle into the pause). Returns
/// its rows and the abandoned trial's id.
async fn verified_download(server: &Server) -> (Vec<Value>, String) {
    let player = Browser::consented(server).await;
    server.genuine_win(&player, "varying-number-n30", Some(11)).await;
    server.genuine_win(&player, "robot-positioning-n1", None).await;
    server.genuine_win(&player, "varying-visualization-mean", None).await;
    let a = server.assign(&player, "varying-number", &json!(30), fresh_seed()).await;
    let record = abandoned_record(&a, vec![InputRun::keys(60, 2)]);
    let abandoned = submit_record(&player, server, &a, &serde_json::to_value(&record).unwrap()).await;
    assert_eq!(player.await_verdict(server, &abandoned).await["status"], "verified");
    let rows = download_with_logs(server).await;
    assert_eq!(rows.len(), 4, "{rows:?}");
    for row in &rows {
        assert!(row["final_hash"].as_str().is_some_and(|h| h.len() == 16), "{row}");
    }
    (rows, abandoned)
}

/// The server's download of every verified trial with input logs, as JSON rows.
async fn download_with_logs(server: &Server) -> Vec<Value> {
    let text = reqwest::get(server.url("/results/trials.jsonl?input_logs=true"))
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    text.lines().map(|l| serde_json::from_str(l).unwrap()).collect()
}

fn write_rows(path: &Path, rows: &[Value]) {
    let text: String = rows.iter().map(|r| format!("{r}\n")).collect();
    std::fs::write(path, text).unwrap();
}

/// Runs `swarmcontrol replay` over `rows`; whether it succeeded and what it printed.
fn replay(dir: &Path, rows: &[Value], extra: &[&str]) -> (bool, String) {
    let file = dir.join("trials.jsonl");
    write_rows(&file, rows);
    replay_file(&file, extra)
}

/// Runs `swarmcontrol replay FILE`; whether it succeeded and what it printed.
fn replay_file(file: &Path, extra: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_swarmcontrol"))
        .arg("replay")
        .arg(file)
        .args(extra)
        .output()
        .unwrap();
    // The rows' lines and the summary on stdout, a failure's reason on stderr.
    let mut text = String::from_utf8(out.stdout).unwrap();
    text += &String::from_utf8(out.stderr).unwrap();
    (out.status.success(), text)
}

/// The `DIFFERS` line of the run's output, which must name `id`.
fn differs_line(text: &str, id: &str) -> String {
    let line = text
        .lines()
        .find(|l| l.starts_with("DIFFERS"))
        .unwrap_or_else(|| panic!("no differing row in:\n{text}"));
    assert!(line.contains(id), "{line}");
    line.to_owned()
}

#[tokio::test]
async fn an_untouched_download_replays_and_a_changed_row_is_named() {
    let server = Server::start();
    let (rows, _) = verified_download(&server).await;
    let dir = tempfile::tempdir().unwrap();

    // Untouched, with an imported row beside (no input log: skipped and counted).
    let mut with_imported = rows.clone();
    with_imported.push(json!({"trial_id": "imported-1", "origin": "imported", "status": "imported"}));
    let (ok, text) = replay(dir.path(), &with_imported, &[]);
    assert!(ok, "{text}");
    assert_eq!(text.lines().filter(|l| l.starts_with("ok ")).count(), 4, "{text}");
    assert!(
        text.contains("4 agree (4 with their final hash compared), 0 differ; skipped: 1 imported"),
        "{text}"
    );

    let won = rows.iter().position(|r| r["outcome"] == "won").unwrap();
    let id = rows[won]["trial_id"].as_str().unwrap().to_owned();
    let changed = |f: &dyn Fn(&mut Value)| {
        let mut rows = rows.clone();
        f(&mut rows[won]);
        replay(dir.path(), &rows, &[])
    };

    let ticks = rows[won]["completion_ticks"].as_u64().unwrap();
    let (ok, text) = changed(&|r| r["completion_ticks"] = json!(ticks - 1));
    assert!(!ok);
    let line = differs_line(&text, &id);
    assert!(
        line.contains(&format!(
            "claims completion after {} ticks but its input log replays to {ticks}",
            ticks - 1
        )),
        "{line}"
    );
    assert!(text.contains("1 of 4 trials differ"), "{text}");

    let (ok, text) = changed(&|r| r["outcome"] = json!("abandoned"));
    assert!(!ok);
    let line = differs_line(&text, &id);
    assert!(
        line.contains("claims abandoned but its input log replays to won"),
        "{line}"
    );

    let (ok, text) = changed(&|r| r["final_hash"] = json!("0123456789abcdef"));
    assert!(!ok);
    let line = differs_line(&text, &id);
    assert!(
        line.contains("final_hash: the row has 0123456789abcdef, the replay gives"),
        "{line}"
    );

    // The log cut before its winning tick.
    let (ok, text) = changed(&|r| {
        let log = r["input_log"].as_array_mut().unwrap();
        log.pop();
    });
    assert!(!ok);
    let line = differs_line(&text, &id);
    assert!(
        line.contains("claims won but its input log replays to abandoned"),
        "{line}"
    );

    // A download made without input logs.
    let mut without: Vec<Value> = rows.clone();
    for r in &mut without {
        r.as_object_mut().unwrap().remove("input_log");
    }
    let (ok, text) = replay(dir.path(), &without, &[]);
    assert!(!ok);
    assert!(
        text.contains("download with input logs (/results/trials.jsonl?input_logs=true)"),
        "{text}"
    );
}

#[tokio::test]
async fn measures_are_those_a_hand_count_gives() {
    let server = Server::start();
    let (rows, abandoned) = verified_download(&server).await;
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("measures.csv");
    let (ok, text) = replay(dir.path(), &rows, &["--measures", out.to_str().unwrap()]);
    assert!(ok, "{text}");
    let csv = std::fs::read_to_string(&out).unwrap();
    println!("{csv}");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let by_id: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(by_id.len(), 4, "{csv}");
    let value = |id: &str, column: &str| -> String {
        let c = header
            .iter()
            .position(|h| *h == column)
            .unwrap_or_else(|| panic!("no {column}"));
        by_id.iter().find(|r| r[0] == id).unwrap()[c].to_owned()
    };
    let number = |id: &str, column: &str| value(id, column).parse::<f64>().unwrap();

    // The abandoned log: 60 ticks of right, then 600 idle into the pause. 60 of 660 ticks
    // had input; two changes (nothing → right → nothing) in 11 simulated seconds; one pause.
    assert!((number(&abandoned, "input_share") - 60.0 / 660.0).abs() < 1e-12);
    assert!((number(&abandoned, "input_changes_per_minute") - 2.0 / (660.0 / 3600.0)).abs() < 1e-9);
    assert_eq!(number(&abandoned, "idle_pauses"), 1.0);
    assert_eq!(value(&abandoned, "goals_held_best"), "", "not robot positioning");

    for row in &rows {
        let id = row["trial_id"].as_str().unwrap();
        assert!(number(id, "largest_spread") >= number(id, "mean_spread"));
        assert!(number(id, "swarm_mean_path_length") > 0.0);
        match row["game"].as_str().unwrap() {
            "robot-positioning" => {
                assert_eq!(number(id, "goals_held_best"), 1.0, "won: every goal held");
                assert_eq!(number(id, "largest_spread"), 0.0, "one robot has no spread");
            }
            _ if row["outcome"] == "won" => {
                assert!(number(id, "mean_spread") > 0.0, "thirty robots or more");
                assert!(number(id, "object_path_length") > 0.0);
                assert!(number(id, "ticks_to_object_motion") >= 1.0);
            }
            _ => {}
        }
    }
}

#[tokio::test]
async fn a_file_experiment_replays_under_its_file_given_with_experiments() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments");
    let server = Server::start_with_args(&["--experiments", folder.to_str().unwrap()]);
    let player = Browser::consented(&server).await;
    let a = player
        .post_json(&server, "/api/trials/start", &json!({"game": "peg-in-hole"}))
        .await;
    let record = abandoned_record(&a, vec![InputRun::keys(30, 4)]);
    let id = submit_record(&player, &server, &a, &serde_json::to_value(&record).unwrap()).await;
    assert_eq!(player.await_verdict(&server, &id).await["status"], "verified");
    let rows = download_with_logs(&server).await;
    let dir = tempfile::tempdir().unwrap();

    let (ok, text) = replay(dir.path(), &rows, &[]);
    assert!(!ok);
    let line = differs_line(&text, &id);
    assert!(
        line.contains("of \"peg-in-hole\" is not at hand: give its experiment file with --experiments DIR"),
        "{line}"
    );
    let (ok, text) = replay(dir.path(), &rows, &["--experiments", folder.to_str().unwrap()]);
    assert!(ok, "{text}");
    assert!(text.contains(&format!("ok      {id}")), "{text}");

    // Its dataset carries the definition: the zip itself replays, with no --experiments.
    let zip = player
        .http
        .get(server.url("/results/peg-in-hole/dataset.zip"))
        .send()
        .await
        .unwrap();
    assert_eq!(zip.status(), reqwest::StatusCode::OK);
    let dataset = dir.path().join("peg-in-hole.zip");
    std::fs::write(&dataset, zip.bytes().await.unwrap()).unwrap();
    let (ok, text) = replay_file(&dataset, &[]);
    assert!(ok, "{text}");
    assert!(
        text.contains(&format!("ok      {id}")) && text.contains("1 trials replayed"),
        "{text}"
    );
}
