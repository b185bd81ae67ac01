//! The players' "The science" texts (`science` of shared/experiments/*.json) state figures
//! of two sources: the original site's 2013 data
//! (datasets/swarmcontrol-2013/show_results1014.csv) and the original team's paper, S.
//! Shahrokhi, L. Lin, C. Ertel, M. Wan and A. T. Becker, "Steering a Swarm of Particles
//! Using Global Inputs and Swarm Statistics", IEEE Transactions on Robotics 34(1), 2018
//! ([J] of docs/original.md). Each test reads every number out of a game's text (from
//! `swarm_core::games`, so editing the text alone fails here) and checks it against the
//! 2013 export imported by the real binary (`serve --import-legacy`) and read back from
//! `/api/results/<game>?source=imported`: medians per level as the results page shows them
//! (won trials within the default 300 s cutoff, the paper's rule), rounded as written.
//! Figures of the paper, which this repository cannot recompute, are constants below naming
//! the paper's section. docs/results.md ("The science texts and their sources") lists them.

mod common;

use common::{Browser, Server};
use serde_json::Value;
use swarm_core::game::{GameDefinition, ParameterValue};
use swarm_core::games;

/// How a text names the 2013 export.
const DATA: &str = "original site's 2013 data";
/// How a text names the paper [J].
const PAPER: &str = "original team's 2018 paper";

/// [J] §III "Varying noise" (on Fig. "ResVaryNoisePosition" a): "only a 40% increase in
/// completion time for the maximum noise" (read from its plot; not recomputable here).
const PAPER_NOISE_INCREASE_PERCENT: f64 = 40.0;

/// [J] §III "Varying visualization": "the levels of feedback arranged by increasing
/// completion time are [mean, mean + variance, full-state, convex-hull]" (our names).
const PAPER_VISUALIZATION_ORDER: [&str; 4] = ["mean", "mean-variance", "full-state", "convex-hull"];

/// [J] Fig. "ResVaryNoisePosition" (right, robot positioning): "For more than 4 particles the
/// goal pattern contained a void, which may have caused the jump in completion times."
const PAPER_FIRST_HOLLOW_PATTERN: u32 = 5;

fn game(name: &str) -> &'static GameDefinition {
    games::find(name).unwrap_or_else(|| panic!("no game {name}"))
}

/// The one science sentence of `game` naming `source`.
fn sentence_naming(game: &GameDefinition, source: &str) -> &'static str {
    let found: Vec<&'static str> = game.science.iter().copied().filter(|s| s.contains(source)).collect();
    assert_eq!(
        found.len(),
        1,
        "{}: one science sentence names {source:?}: {:?}",
        game.name,
        game.science
    );
    found[0]
}

/// A number as a text writes it: its value and the decimals it shows.
#[derive(Clone, Copy, Debug)]
struct Written {
    value: f64,
    decimals: i32,
}

/// Every number of a sentence in order, but the years naming the sources ("2013 data",
/// "2018 paper"). "2–4" is two numbers; a full stop after a number is no decimal point.
fn written_numbers(sentence: &str) -> Vec<Written> {
    let text = sentence.replace("2013 data", "").replace("2018 paper", "");
    let chars: Vec<char> = text.chars().collect();
    let mut numbers = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        if !chars[i].is_ascii_digit() {
            i += 1;
            continue;
        }
        let start = i;
        while i < chars.len() && chars[i].is_ascii_digit() {
            i += 1;
        }
        let mut decimals = 0;
        if i + 1 < chars.len() && chars[i] == '.' && chars[i + 1].is_ascii_digit() {
            i += 1;
            while i < chars.len() && chars[i].is_ascii_digit() {
                i += 1;
                decimals += 1;
            }
        }
        let digits: String = chars[start..i].iter().collect();
        numbers.push(Written {
            value: digits.parse().unwrap(),
            decimals,
        });
    }
    numbers
}

/// `value` rounded (half away from zero) to `decimals`.
fn rounded(value: f64, decimals: i32) -> f64 {
    let scale = 10f64.powi(decimals);
    (value * scale).round() / scale
}

/// The sentence's numbers are, in order, `expected` (what, value) rounded as written: no
/// more, no fewer.
fn assert_numbers(game: &str, sentence: &str, expected: &[(&str, f64)]) {
    let written = written_numbers(sentence);
    assert_eq!(
        written.len(),
        expected.len(),
        "{game}: the text {sentence:?} writes {written:?}; the sources give {expected:?}"
    );
    for (w, (what, value)) in written.iter().zip(expected) {
        let want = rounded(*value, w.decimals);
        assert!(
            (w.value - want).abs() < 1e-9,
            "{game}: the text writes {} for {what}; the source gives {value} (rounded: {want}).\n\
             Text: {sentence:?}",
            w.value
        );
    }
}

/// A server holding the original site's 2013 export, imported at start.
fn server_with_2013_data() -> Server {
    Server::start_with_args(&["--import-legacy", &common::legacy_file().display().to_string()])
}

/// The results of the 2013 data, every trial: the texts quote the original data as a whole.
async fn imported_results(browser: &Browser, server: &Server, game: &str, filter: &str) -> Value {
    let report = browser
        .get_json(
            server,
            &format!("/api/results/{game}?source=imported&trials=all{filter}"),
        )
        .await;
    assert!(report["levels"].is_array(), "{game}: {report}");
    assert_eq!(report["counts"]["live"], 0, "{game}: only the 2013 data");
    report
}

fn level<'a>(report: &'a Value, label: &str) -> &'a Value {
    report["levels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["label"] == label)
        .unwrap_or_else(|| panic!("no level {label:?} in {}", report["levels"]))
}

/// The median completion time of a level, in seconds.
fn median(report: &Value, label: &str) -> f64 {
    level(report, label)["median"]
        .as_f64()
        .unwrap_or_else(|| panic!("level {label:?} has no trials"))
}

/// The levels that have trials: (label, median).
fn medians(report: &Value) -> Vec<(String, f64)> {
    report["levels"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|l| l["n"].as_u64().unwrap() > 0)
        .map(|l| (l["label"].as_str().unwrap().to_owned(), l["median"].as_f64().unwrap()))
        .collect()
}

/// The bounds of a bin label such as "180–200".
fn bin_bounds(label: &str) -> (f64, f64) {
    let (low, high) = label.split_once('–').unwrap_or_else(|| panic!("{label:?} is no bin"));
    (low.parse().unwrap(), high.parse().unwrap())
}

#[test]
fn every_number_in_these_texts_is_in_a_sentence_naming_its_source() {
    for name in [
        "varying-control",
        "varying-noise",
        "varying-number",
        "varying-visualization",
        "robot-positioning",
        "foraging",
    ] {
        for sentence in game(name).science {
            if sentence.chars().any(|c| c.is_ascii_digit()) {
                assert!(
                    sentence.contains(DATA) || sentence.contains(PAPER),
                    "{name}: a figure without its source (say {DATA:?} or {PAPER:?} and add \
                     its check here): {sentence:?}"
                );
            }
        }
    }
    // The parser itself.
    let numbers = written_numbers("In the original site's 2013 data, 2.6 times (197 s); 2–4 and 500.");
    let values: Vec<(f64, i32)> = numbers.iter().map(|n| (n.value, n.decimals)).collect();
    assert_eq!(values, [(2.6, 1), (197.0, 0), (2.0, 0), (4.0, 0), (500.0, 0)]);
}

#[tokio::test]
async fn varying_control_repulsive_takes_its_stated_multiple_of_attractive() {
    let sentence = sentence_naming(game("varying-control"), DATA);
    assert!(sentence.contains("median"), "{sentence}");
    let server = server_with_2013_data();
    let browser = Browser::consented(&server).await;
    let report = imported_results(&browser, &server, "varying-control", "").await;
    let (attractive, global, repulsive) = (
        median(&report, "attractive"),
        median(&report, "global"),
        median(&report, "repulsive"),
    );
    assert!(
        attractive < global && global < repulsive,
        "attractive fastest, repulsive slowest: {attractive} {global} {repulsive}"
    );
    assert_numbers(
        "varying-control",
        sentence,
        &[
            ("median repulsive / median attractive", repulsive / attractive),
            ("median repulsive (s)", repulsive),
            ("median attractive (s)", attractive),
        ],
    );
}

#[tokio::test]
async fn varying_noise_raises_the_median_by_the_stated_share() {
    let sentence = sentence_naming(game("varying-noise"), DATA);
    assert!(sentence.contains("median") && sentence.contains(PAPER), "{sentence}");
    let server = server_with_2013_data();
    let browser = Browser::consented(&server).await;
    let report = imported_results(&browser, &server, "varying-noise", "").await;
    let levels = report["levels"].as_array().unwrap();
    let (least, most) = (
        levels.first().unwrap()["label"].as_str().unwrap(),
        levels.last().unwrap()["label"].as_str().unwrap(),
    );
    let ((least_low, least_high), (most_low, most_high)) = (bin_bounds(least), bin_bounds(most));
    assert_eq!((least_low, most_high), (0.0, 200.0), "the bins span the whole domain");
    let increase = (median(&report, most) / median(&report, least) - 1.0) * 100.0;
    assert_numbers(
        "varying-noise",
        sentence,
        &[
            ("the most-noise bin's low end (%)", most_low),
            ("the most-noise bin's high end (%)", most_high),
            ("the rise of the median from the first bin to the last (%)", increase),
            ("the least-noise bin's low end (%)", least_low),
            ("the least-noise bin's high end (%)", least_high),
            ("the paper's increase at 200 % noise (%)", PAPER_NOISE_INCREASE_PERCENT),
        ],
    );
}

/// The variant of every imported "Varying number" trial the download with `filter` lists.
async fn variants(browser: &Browser, server: &Server, filter: &str) -> Vec<String> {
    let path = format!("/results/varying-number/trials.jsonl?source=imported{filter}");
    let (status, body) = browser.get(server, &path).await;
    assert!(status.is_success(), "{path}: {status}: {body}");
    body.lines()
        .map(|line| {
            let trial: Value = serde_json::from_str(line).unwrap();
            trial["variant"].as_str().unwrap().to_owned()
        })
        .collect()
}

#[tokio::test]
async fn varying_number_medians_are_those_of_the_diameter_force_trials() {
    let definition = game("varying-number");
    let sentence = sentence_naming(definition, DATA);
    assert!(sentence.contains("median"), "{sentence}");
    // "this site's default keeps it constant".
    assert_eq!(definition.variants[0], "constant-total-force");

    let server = server_with_2013_data();
    let browser = Browser::consented(&server).await;
    // The results pool the variants; the 2013 rows got theirs by date (docs/legacy-import.md):
    // from 2013-08-23 on, every row and only those are `diameter-force`.
    let all = variants(&browser, &server, "").await;
    let from_the_switch = variants(&browser, &server, "&from=2013-08-23").await;
    let diameter_force = all.iter().filter(|v| *v == "diameter-force").count();
    assert!(diameter_force > 3000, "{diameter_force}");
    assert!(
        from_the_switch.iter().all(|v| v == "diameter-force") && from_the_switch.len() == diameter_force,
        "the date filter selects exactly the diameter-force rows"
    );

    let report = imported_results(&browser, &server, "varying-number", "&from=2013-08-23").await;
    assert_eq!(report["counts"]["completed"], diameter_force as u64);
    let with_trials = medians(&report);
    let fewest = &with_trials.first().unwrap().0;
    let most = &with_trials.last().unwrap().0;
    let fastest = &with_trials.iter().min_by(|a, b| a.1.total_cmp(&b.1)).unwrap().0;
    // The text names the fewest robots with trials, the fastest group and the most robots.
    let mut expected = Vec::new();
    for label in [fewest, fastest, most] {
        let (low, high) = bin_bounds(label);
        expected.extend([
            ("a median (s)", median(&report, label)),
            ("a bin's low end", low),
            ("a bin's high end", high),
        ]);
    }
    assert_numbers("varying-number", sentence, &expected);
}

#[tokio::test]
async fn varying_visualization_medians_follow_the_papers_order() {
    let sentence = sentence_naming(game("varying-visualization"), DATA);
    assert!(sentence.contains("median"), "{sentence}");
    let server = server_with_2013_data();
    let browser = Browser::consented(&server).await;
    let report = imported_results(&browser, &server, "varying-visualization", "").await;
    let mut by_time = medians(&report);
    by_time.sort_by(|a, b| a.1.total_cmp(&b.1));
    let order: Vec<&str> = by_time.iter().map(|(label, _)| label.as_str()).collect();
    assert_eq!(
        order, PAPER_VISUALIZATION_ORDER,
        "the 2013 data agree with the paper: {by_time:?}"
    );
    assert_numbers(
        "varying-visualization",
        sentence,
        &[
            ("median of mean (s)", median(&report, "mean")),
            ("median of mean-variance (s)", median(&report, "mean-variance")),
            ("median of full-state (s)", median(&report, "full-state")),
        ],
    );
}

/// Whether the first `n` goals of robot positioning leave a hole: a free grid point whose
/// four neighbours (one unit away) are all goals.
fn has_hole(n: u32) -> bool {
    let scene = game("robot-positioning")
        .scene(&ParameterValue::Integer(n), None, 1)
        .unwrap();
    let goals: Vec<(i32, i32)> = scene
        .goals
        .iter()
        .map(|g| (g.position.x.round() as i32, g.position.y.round() as i32))
        .collect();
    let (min_x, max_x) = (
        goals.iter().map(|g| g.0).min().unwrap(),
        goals.iter().map(|g| g.0).max().unwrap(),
    );
    let (min_y, max_y) = (
        goals.iter().map(|g| g.1).min().unwrap(),
        goals.iter().map(|g| g.1).max().unwrap(),
    );
    (min_x..=max_x).any(|x| {
        (min_y..=max_y).any(|y| {
            !goals.contains(&(x, y))
                && [(x - 1, y), (x + 1, y), (x, y - 1), (x, y + 1)]
                    .iter()
                    .all(|p| goals.contains(p))
        })
    })
}

#[tokio::test]
async fn robot_positioning_jumps_where_the_pattern_first_has_a_hole() {
    let sentence = sentence_naming(game("robot-positioning"), DATA);
    assert!(sentence.contains("median") && sentence.contains(PAPER), "{sentence}");
    let first_hollow = (1..=10).find(|n| has_hole(*n)).expect("some pattern has a hole");
    assert_eq!(
        first_hollow, PAPER_FIRST_HOLLOW_PATTERN,
        "the goals agree with the paper"
    );

    let server = server_with_2013_data();
    let browser = Browser::consented(&server).await;
    let report = imported_results(&browser, &server, "robot-positioning", "").await;
    let times = medians(&report);
    let biggest_jump = times
        .windows(2)
        .max_by(|a, b| (a[1].1 - a[0].1).total_cmp(&(b[1].1 - b[0].1)))
        .unwrap();
    let before = (first_hollow - 1).to_string();
    let after = first_hollow.to_string();
    assert_eq!(
        (biggest_jump[0].0.as_str(), biggest_jump[1].0.as_str()),
        (before.as_str(), after.as_str()),
        "the medians rise most into the first hollow pattern: {times:?}"
    );
    assert_numbers(
        "robot-positioning",
        sentence,
        &[
            ("the median before the hole (s)", median(&report, &before)),
            ("the robots before the hole", f64::from(first_hollow - 1)),
            ("the median with the hole (s)", median(&report, &after)),
            ("the robots of the first hollow pattern", f64::from(first_hollow)),
        ],
    );
}
