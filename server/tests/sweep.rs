//! `swarmcontrol sweep`: the headless controller sweeps as a user runs them. The CSV has a
//! row per trial with the documented columns, groups are the product of the list options,
//! the summary counts what the CSV holds, the result does not depend on the number of
//! threads, and bad options are refused with a message and exit status 2.

use std::path::Path;
use std::process::{Command, Output};

fn sweep(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_swarmcontrol"))
        .arg("sweep")
        .args(args)
        .env("RUST_LOG", "warn")
        .output()
        .expect("run swarmcontrol sweep")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8(bytes.to_vec()).unwrap()
}

fn run_to(dir: &Path, name: &str, threads: &str) -> (String, String, String) {
    let csv = dir.join(format!("{name}.csv"));
    let svg = dir.join(format!("{name}.svg"));
    let out = sweep(&[
        "--preset",
        "vi-pf-or",
        "--trials",
        "2",
        "--seed",
        "3",
        "--noise",
        "5,0",
        "--threads",
        threads,
        "--out",
        csv.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "sweep failed: {}", text(&out.stderr));
    (
        std::fs::read_to_string(csv).unwrap(),
        std::fs::read_to_string(svg).unwrap(),
        text(&out.stdout),
    )
}

#[test]
fn a_sweep_writes_a_row_per_trial_and_a_summary_per_group() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, svg, summary) = run_to(dir.path(), "two", "2");
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "preset,robots,noise,object_damping,shape,seed,outcome,seconds,ticks,push_ticks,variance_ticks,regather_ticks,stuck_ticks"
    );
    assert_eq!(lines.len(), 1 + 2 * 2, "two groups of two trials:\n{csv}");
    let rows: Vec<Vec<&str>> = lines[1..].iter().map(|l| l.split(',').collect()).collect();
    assert_eq!(
        rows.iter().map(|r| (r[2], r[5])).collect::<Vec<_>>(),
        [("5", "3"), ("5", "4"), ("0", "3"), ("0", "4")],
        "groups in option order, the same seeds in each"
    );
    for r in &rows {
        assert_eq!((r[0], r[1], r[3], r[4]), ("vi-pf-or", "100", "1", "hexagon"));
        let ticks: u32 = r[8].parse().unwrap();
        let seconds: f64 = r[7].parse().unwrap();
        assert!((seconds - ticks as f64 / 60.0).abs() < 1e-3, "{r:?}");
        let modes: u32 = r[9..].iter().map(|v| v.parse::<u32>().unwrap()).sum();
        assert!(modes < ticks, "every tick but the last has one mode: {r:?}");
    }
    // Seed 3 at W = 5 is a fixture: delivered after 1726 ticks (tests/fixtures/ai-vi-pf-or.json).
    assert_eq!((rows[0][6], rows[0][8]), ("delivered", "1726"));
    let delivered_at_5 = rows[..2].iter().filter(|r| r[6] == "delivered").count();
    let row = summary
        .lines()
        .find(|l| l.starts_with("| 5 |"))
        .expect("a summary row for W = 5");
    assert!(row.starts_with(&format!("| 5 | {delivered_at_5}/2 |")), "{summary}");
    assert!(
        summary.contains("| noise W | delivered | timeouts | NaN | mean ± SD (s) |"),
        "{summary}"
    );
    assert!(
        svg.starts_with("<svg") && svg.contains("Completion time by noise W"),
        "{svg}"
    );
}

#[test]
fn the_result_does_not_depend_on_the_threads() {
    let dir = tempfile::tempdir().unwrap();
    let (one, _, _) = run_to(dir.path(), "one", "1");
    let (two, _, _) = run_to(dir.path(), "two", "2");
    assert_eq!(one, two);
}

#[test]
fn bad_options_are_refused_with_a_message() {
    for (args, says) in [
        (
            vec!["--preset", "vi-pf-xx"],
            "--preset: \"vi-pf-xx\" is not one of all, vi, vi-pf",
        ),
        (vec!["--trials", "0"], "--trials must be at least 1"),
        (vec!["--robots", "100,zero"], "--robots: \"zero\" is not a whole number"),
        (vec!["--shape", "star"], "--shape: \"star\" is not one of hexagon"),
        (vec!["--noise=-1"], "--noise: \"-1\" is not a number in 0..=1000"),
    ] {
        let out = sweep(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(text(&out.stderr).contains(says), "{args:?}: {}", text(&out.stderr));
        assert!(out.stdout.is_empty(), "{args:?} ran anyway");
    }
}
