//! `swarmcontrol lab`: the same files on 1 and 2 threads, and a summary whose rise,
//! overshoot, settling and variance response this file's own code recomputes from the
//! series CSV (the measures' definitions of docs/controller.md "The control-law lab",
//! written again here rather than imported, so a slip in either shows); bad options exit
//! with status 2. Small configurations: the file runs in seconds.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Output};

fn lab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_swarmcontrol"))
        .arg("lab")
        .args(args)
        .output()
        .expect("run swarmcontrol lab")
}

fn ok(out: Output) -> String {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect()
}

#[test]
fn one_thread_and_two_write_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let runs: [&[&str]; 2] = [
        &[
            "mean",
            "--gains",
            "4:1,8:1",
            "--seeds",
            "2",
            "--half-period",
            "80",
            "--steps",
            "1",
        ],
        &[
            "hybrid",
            "--variant",
            "paper",
            "--seeds",
            "3",
            "--ticks",
            "150",
            "--half-period",
            "50",
        ],
    ];
    let mut outputs = Vec::new();
    for threads in ["1", "2"] {
        let out = dir.path().join(threads);
        for args in runs {
            let mut args = args.to_vec();
            args.extend(["--threads", threads, "--out", out.to_str().unwrap()]);
            ok(lab(&args));
        }
        outputs.push(files(&out));
    }
    assert_eq!(outputs[0].len(), 8, "{:?}", outputs[0].keys());
    assert_eq!(outputs[0], outputs[1]);
}

/// The series CSV as (header → column) over its rows.
fn table(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_owned).collect();
    (
        header,
        lines.map(|l| l.split(',').map(str::to_owned).collect()).collect(),
    )
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

/// Segments of a series: runs of rows with the same value in column `key`, each with its
/// first row's value; the last is dropped when shorter than the one before (cut by the end).
fn segments(rows: &[Vec<String>], key: usize) -> Vec<(String, Vec<&Vec<String>>)> {
    let mut out: Vec<(String, Vec<&Vec<String>>)> = Vec::new();
    for row in rows {
        match out.last_mut() {
            Some((k, rows)) if *k == row[key] => rows.push(row),
            _ => out.push((row[key].clone(), vec![row])),
        }
    }
    out
}

/// The number a summary cell starts with ("25.21 ± 0.03" → 25.21).
fn lead(cell: &str) -> f64 {
    cell.split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap_or_else(|_| panic!("{cell:?}"))
}

/// The summary's table rows whose first cell is `first`, as trimmed cells.
fn summary_row(md: &str, first: &str, second: Option<&str>) -> Vec<String> {
    md.lines()
        .filter(|l| l.starts_with('|'))
        .map(|l| {
            l.trim_matches('|')
                .split('|')
                .map(|c| c.trim().to_owned())
                .collect::<Vec<_>>()
        })
        .find(|c| c[0] == first && second.is_none_or(|s| c[1] == s))
        .unwrap_or_else(|| panic!("no row {first} in\n{md}"))
}

/// Runs `lab args… --out <a new folder>` and returns the folder.
fn run_in(args: &[&str]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let mut args = args.to_vec();
    args.extend(["--out", dir.path().to_str().unwrap()]);
    ok(lab(&args));
    dir
}

#[test]
fn the_mean_summary_is_what_the_series_shows() {
    let dir = run_in(&[
        "mean",
        "--gains",
        "4:1,2:1",
        "--seeds",
        "1",
        "--seed",
        "5",
        "--half-period",
        "150",
        "--steps",
        "2",
    ]);
    let md = std::fs::read_to_string(dir.path().join("lab-mean.md")).unwrap();
    let (header, rows) = table(&std::fs::read_to_string(dir.path().join("lab-mean-series.csv")).unwrap());
    let (kp, goal) = (
        column(&header, "kp"),
        [column(&header, "goal_x"), column(&header, "goal_y")],
    );
    let mean = [column(&header, "mean_x"), column(&header, "mean_y")];
    for gain in ["4", "2"] {
        let rows: Vec<Vec<String>> = rows.iter().filter(|r| r[kp] == gain).cloned().collect();
        let (mut rise, mut overshoot, mut settling, mut n) = (0.0, 0.0, 0.0, 0.0);
        for axis in 0..2 {
            let segs = segments(&rows, goal[axis]);
            // The first segment starts from the grid, not from a goal.
            for w in segs.windows(2) {
                let (from, to): (f64, f64) = (w[0].0.parse().unwrap(), w[1].0.parse().unwrap());
                let f: Vec<f64> = w[1]
                    .1
                    .iter()
                    .map(|r| (r[mean[axis]].parse::<f64>().unwrap() - from) / (to - from))
                    .collect();
                let cross = |level: f64| {
                    let i = f.iter().position(|&v| v >= level).unwrap();
                    i as f64 - 1.0 + (level - f[i - 1]) / (f[i] - f[i - 1])
                };
                rise += cross(0.9) - cross(0.1);
                overshoot += 100.0 * (f.iter().cloned().fold(f64::MIN, f64::max) - 1.0);
                let last_off = f.iter().rposition(|v| (v - 1.0).abs() > 0.02).unwrap();
                assert!(last_off + 1 < f.len(), "Kp {gain} settles within its segment");
                settling += (last_off + 1) as f64;
                n += 1.0;
            }
        }
        assert_eq!(n, 4.0, "two steps on each axis");
        let row = summary_row(&md, gain, Some("1"));
        assert!(
            (lead(&row[3]) - rise / n).abs() < 0.01,
            "Kp {gain} rise: {row:?} vs {}",
            rise / n
        );
        assert!(
            (lead(&row[5]) - overshoot / n).abs() < 0.01,
            "Kp {gain} overshoot: {row:?} vs {}",
            overshoot / n
        );
        assert!(
            (lead(&row[7]) - settling / n).abs() < 0.06,
            "Kp {gain} settling: {row:?} vs {}",
            settling / n
        );
        assert!(
            (lead(&row[4]) - rise / n / 60.0).abs() < 0.001,
            "seconds are ticks / 60: {row:?}"
        );
    }
}

#[test]
fn the_variance_summary_is_what_the_series_shows() {
    let dir = run_in(&[
        "variance",
        "--noise",
        "5,2",
        "--seeds",
        "1",
        "--half-period",
        "200",
        "--cycles",
        "2",
    ]);
    let md = std::fs::read_to_string(dir.path().join("lab-variance.md")).unwrap();
    let (header, rows) = table(&std::fs::read_to_string(dir.path().join("lab-variance-series.csv")).unwrap());
    let (noise, reference, var) = (
        column(&header, "noise"),
        column(&header, "reference"),
        column(&header, "var_x"),
    );
    for w in ["5", "2"] {
        let rows: Vec<Vec<String>> = rows.iter().filter(|r| r[noise] == w).cloned().collect();
        let segs = segments(&rows, reference);
        assert_eq!(segs.len(), 4);
        let row = summary_row(&md, w, None);
        for (to, reached_cell, response_cell, plateau_cell) in [(1.5, 1, 2, 4), (0.5, 5, 6, 8)] {
            // Steps into `to` after the first segment: the reach and the second-half mean.
            let (mut reach, mut reached, mut steps, mut plateau) = (0.0, 0, 0, 0.0);
            for (r, seg) in segs.iter().skip(1).filter(|(r, _)| r.parse::<f64>().unwrap() == to) {
                let v: Vec<f64> = seg.iter().map(|s| s[var].parse().unwrap()).collect();
                assert_eq!(r.parse::<f64>().unwrap(), to);
                steps += 1;
                if let Some(i) = v.iter().position(|x| (x - to).abs() <= 0.1 * to) {
                    reach += i as f64;
                    reached += 1;
                }
                let half = &v[v.len() / 2..];
                plateau += half.iter().sum::<f64>() / half.len() as f64;
            }
            assert_eq!(row[reached_cell], format!("{reached}/{steps}"), "W {w} → {to}: {row:?}");
            if reached > 0 {
                let mean = reach / f64::from(reached);
                assert!(
                    (lead(&row[response_cell]) - mean).abs() < 0.06,
                    "W {w} → {to}: {row:?} vs {mean}"
                );
            }
            let p = plateau / f64::from(steps);
            assert!(
                (lead(&row[plateau_cell]) - p).abs() < 0.0006,
                "W {w} plateau {to}: {row:?} vs {p}"
            );
        }
    }
}

#[test]
fn bad_options_are_refused_with_status_2() {
    for args in [
        &["hybrid", "--variant", "wobbly"][..],
        &["mean", "--gains", "4"],
        &["variance", "--noise", "-1"],
        &["mean", "--seeds", "0"],
    ] {
        let out = lab(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(!out.stderr.is_empty());
    }
}
