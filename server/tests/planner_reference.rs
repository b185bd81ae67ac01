//! The planner's reference on the results pages (`serve --references DIR`): a reference
//! file of the served definition version puts each group's planner median and the people's
//! median over it on the page and in the JSON; without one, or with one of another version
//! (ignored with a log line), the page and JSON have none. And `swarmcontrol plan
//! --reference` writes that file for an experiment file it has never seen, which a server
//! serving that file then draws. Runs on SQLite and, with SWARM_TEST_POSTGRES_URL, on
//! PostgreSQL.

mod common;

use std::path::Path;
use std::process::Command;

use common::{Browser, Server};
use serde_json::Value;

const HEADER: &str =
    "experiment,definition_version,variant,level,seed,won,ticks,seconds,candidates,budget,budget_seconds\n";

/// A reference for varying number of `version`: three seeds won at N = 3 (10, 12, 14 s,
/// median 12 s) and at N = 14 one of three won (no median).
fn varying_number_reference(version: &str) -> String {
    let mut text = HEADER.to_owned();
    for (level, seed, won, ticks) in [
        (3, 1, true, 600),
        (3, 2, true, 720),
        (3, 3, true, 840),
        (14, 1, false, 54000),
        (14, 2, true, 3000),
        (14, 3, false, 54000),
    ] {
        let seconds = f64::from(ticks) / 60.0;
        text += &format!("varying-number,{version},,{level},{seed},{won},{ticks},{seconds},5000,15000,\n");
    }
    text
}

fn served_version() -> &'static str {
    swarm_core::games::varying_number::GAME
        .version
        .expect("a built-in has a version")
}

fn server_with(references: Option<&Path>) -> Server {
    let legacy = common::legacy_file().display().to_string();
    let mut args = vec!["--import-legacy".to_owned(), legacy];
    if let Some(dir) = references {
        args.extend(["--references".to_owned(), dir.display().to_string()]);
    }
    Server::start_with_args(&args.iter().map(String::as_str).collect::<Vec<_>>())
}

fn level<'a>(report: &'a Value, label: &str) -> &'a Value {
    report["levels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["label"] == label)
        .unwrap_or_else(|| panic!("no level {label}"))
}

#[tokio::test]
async fn a_reference_of_the_served_version_shows_the_planners_median_and_the_ratio() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("varying-number.csv"),
        varying_number_reference(served_version()),
    )
    .unwrap();
    let server = server_with(Some(dir.path()));
    let browser = Browser::consented(&server).await;
    let report = browser
        .get_json(&server, "/api/results/varying-number?source=imported")
        .await;
    assert_eq!(report["reference"]["definition_version"], served_version());
    assert_eq!(report["reference"]["file"], "varying-number.csv");
    assert_eq!(report["reference"]["budget_candidates"], 15000);
    assert_eq!(
        report["reference"]["variant"], "constant-total-force",
        "the default, named"
    );
    assert!(report["reference"]["what"]
        .as_str()
        .unwrap()
        .contains("full knowledge of the simulation, not the optimum"));

    let small = level(&report, "2–4");
    let people = small["median"].as_f64().expect("the 2013 players won at N = 2–4");
    assert_eq!(small["planner"]["levels"], serde_json::json!(["3"]));
    assert_eq!(small["planner"]["seeds"], 3);
    assert_eq!(small["planner"]["won"], 3);
    assert_eq!(small["planner"]["median"], 12.0);
    let ratio = small["planner"]["ratio"].as_f64().unwrap();
    assert!((ratio - people / 12.0).abs() < 1e-12, "{ratio} against {people} / 12");

    // Won on one seed of three: no median, no ratio.
    let ten = level(&report, "10–19");
    assert_eq!(ten["planner"]["won"], 1);
    assert!(ten["planner"]["median"].is_null() && ten["planner"]["ratio"].is_null());
    // A group the file has no level in has no planner entry.
    assert!(level(&report, "1").get("planner").is_none());

    let (_, page) = browser.get(&server, "/results/varying-number?source=imported").await;
    assert!(page.contains("planner&#39;s best") || page.contains("planner's best"));
    assert!(page.contains("full knowledge of the simulation, not the optimum"));
    let said = format!("people's median is <strong>{ratio:.1} times</strong> the planner's");
    assert!(
        common::unhashed(&page).contains(&said) || page.contains(&said.replace('\'', "&#39;")),
        "the page says {said:?}"
    );
    assert!(page.contains(" s against 12.0 s)"), "the planner's median in the note");
    assert!(page.contains("class=\"planner\""), "a planner bar on the plots");
    assert!(page.contains("not won by the planner on most of its 3 seeds"));

    // Other bins group the same seeds by the page's bins.
    let custom = browser
        .get_json(&server, "/api/results/varying-number?source=imported&bins=1,10,500")
        .await;
    assert_eq!(level(&custom, "1–9")["planner"]["median"], 12.0);
    assert_eq!(level(&custom, "10–500")["planner"]["seeds"], 3);
}

#[tokio::test]
async fn without_a_reference_or_with_one_of_another_version_the_page_is_as_before() {
    let stale = tempfile::tempdir().unwrap();
    std::fs::write(
        stale.path().join("varying-number.csv"),
        varying_number_reference("0000000000000000"),
    )
    .unwrap();
    for dir in [None, Some(stale.path())] {
        let server = server_with(dir);
        let browser = Browser::consented(&server).await;
        let report = browser.get_json(&server, "/api/results/varying-number").await;
        assert!(report.get("reference").is_none(), "{dir:?}");
        assert!(report["levels"]
            .as_array()
            .unwrap()
            .iter()
            .all(|l| l.get("planner").is_none()));
        let (_, page) = browser.get(&server, "/results/varying-number").await;
        assert!(!page.contains("planner"), "{dir:?}: no planner anywhere on the page");
    }
}

#[tokio::test]
async fn a_bad_reference_folder_stops_the_start() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("broken.csv"), "experiment,seed\nvarying-number,one\n").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_swarmcontrol"))
        .args(["serve", "--addr", "127.0.0.1:0", "--references"])
        .arg(dir.path())
        .args(["--database-url", "sqlite::memory:"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(said.contains("broken.csv"), "{said}");
}

/// The planner test's maze (tests/fixtures/tiny-maze.json) with two levels, 2 and 3 robots,
/// so the reference plans two.
fn tiny_maze() -> String {
    let text = include_str!("../../tests/fixtures/tiny-maze.json");
    let levels = r#""integers": {"min": 2, "max": 6, "step": 1}"#;
    assert!(text.contains(levels), "the fixture's levels changed");
    text.replace(levels, r#""integers": {"min": 2, "max": 3, "step": 1}"#)
}

fn plan(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_swarmcontrol"))
        .arg("plan")
        .args(args)
        .output()
        .unwrap();
    let mut text = String::from_utf8(out.stdout).unwrap();
    text += &String::from_utf8(out.stderr).unwrap();
    (out.status.success(), text)
}

#[tokio::test]
async fn plan_reference_writes_the_file_a_server_then_draws() {
    let experiments = tempfile::tempdir().unwrap();
    let references = tempfile::tempdir().unwrap();
    let maze = experiments.path().join("tiny-maze.json");
    std::fs::write(&maze, tiny_maze()).unwrap();
    let out = references.path().join("tiny-maze.csv");
    let (ok, said) = plan(&[
        maze.to_str().unwrap(),
        "--reference",
        out.to_str().unwrap(),
        "--seeds",
        "2",
        "--candidates",
        "6000",
    ]);
    assert!(ok, "{said}");
    let version = swarm_core::experiment::file::load_file("tiny-maze", &tiny_maze())
        .unwrap()
        .version
        .unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(HEADER.trim_end()));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let planned: Vec<(&str, &str)> = rows.iter().map(|r| (r[3], r[4])).collect();
    assert_eq!(planned, [("2", "1"), ("2", "2"), ("3", "1"), ("3", "2")]);
    for row in &rows {
        assert_eq!(
            (row[0], row[1], row[5], row[9]),
            ("tiny-maze", version, "true", "6000"),
            "{row:?}"
        );
        let (ticks, seconds): (u32, f64) = (row[6].parse().unwrap(), row[7].parse().unwrap());
        assert!(ticks > 0 && (seconds - f64::from(ticks) / 60.0).abs() < 1e-9);
        assert!(row[8].parse::<u64>().unwrap() <= 6000);
    }
    assert!(
        said.contains("2: median best time") && said.contains("won 2 of 2"),
        "{said}"
    );

    let server = Server::start_with_args(&[
        "--experiments",
        experiments.path().to_str().unwrap(),
        "--references",
        references.path().to_str().unwrap(),
    ]);
    let browser = Browser::consented(&server).await;
    let report = browser.get_json(&server, "/api/results/tiny-maze").await;
    let seconds_at_2: Vec<f64> = rows
        .iter()
        .filter(|r| r[3] == "2")
        .map(|r| r[7].parse().unwrap())
        .collect();
    let expected = (seconds_at_2[0] + seconds_at_2[1]) / 2.0;
    assert_eq!(level(&report, "2")["planner"]["median"].as_f64(), Some(expected));
    assert!(
        level(&report, "2")["planner"]["ratio"].is_null(),
        "no people's median, no ratio"
    );
}

#[test]
fn bad_reference_runs_are_refused_with_a_reason() {
    let (ok, said) = plan(&["varying-number", "--reference", "/tmp/never.csv", "--seeds", "0"]);
    assert!(!ok && said.contains("--seeds must be at least 1"), "{said}");
    let (ok, said) = plan(&["nonesuch", "--reference", "/tmp/never.csv", "--seeds", "2"]);
    assert!(!ok && said.contains("there is no experiment \"nonesuch\""), "{said}");
    assert!(!Path::new("/tmp/never.csv").exists());
}

/// The committed references (`references/`, `bench/planner-references.sh`) are of the
/// definitions the built-in games are today: a changed experiment file needs its reference
/// computed again, or its page silently loses it.
#[test]
fn the_committed_references_are_of_the_served_definitions() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../references");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|x| x != "csv") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some(HEADER.trim_end()), "{}", path.display());
        for line in lines {
            let row: Vec<&str> = line.split(',').collect();
            let game = swarm_core::games::find(row[0]).unwrap_or_else(|| panic!("{line}"));
            assert_eq!(
                game.version,
                Some(row[1]),
                "{}: rerun bench/planner-references.sh",
                path.display()
            );
        }
        seen += 1;
    }
    assert!(seen >= 1, "varying number's reference is committed");
}
