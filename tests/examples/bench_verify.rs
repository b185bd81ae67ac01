//! Replay verification throughput on one core: each won fixture verified repeatedly,
//! reported as ticks per second and as trials per second for that trial's length; then the
//! 200 honest trials the wasm build generated (tests/fixtures/honest-wasm-trials.json, a mix
//! of every game as browsers end them), the figure for a realistic queue.
//!   cargo run --release -p swarm-tests --example bench_verify   (bench/verify-throughput.sh)

use std::time::Instant;

use swarm_core::verify::{verify, PlayedBy, Verdict};
use swarm_tests::{played_by, won_records};

fn main() {
    println!("| game | ticks per trial | trials verified per second | ticks per second |");
    println!("|---|---|---|---|");
    for record in won_records() {
        // At least a second of work per fixture, whole trials only.
        let started = Instant::now();
        let mut trials = 0u32;
        while trials < 3 || started.elapsed().as_secs_f64() < 1.0 {
            assert_eq!(verify(&record, PlayedBy::Person).unwrap(), Verdict::Verified);
            trials += 1;
        }
        let seconds = started.elapsed().as_secs_f64();
        let ticks = u64::from(record.completion_ticks) * u64::from(trials);
        println!(
            "| {} | {} | {:.1} | {:.0} |",
            record.game,
            record.completion_ticks,
            f64::from(trials) / seconds,
            ticks as f64 / seconds
        );
    }
    // No single average over the fixtures: a tick costs from one robot's worth (robot
    // positioning) to a hundred robots' and fifty food items' (foraging), so each game is its
    // own row. The honest mix is the average a server would see from such players.
    let honest: Vec<swarm_core::record::TrialRecord> = include_str!("../fixtures/honest-wasm-trials.json")
        .lines()
        .map(|line| serde_json::from_str(line).expect("a fixture record"))
        .collect();
    let ticks: u64 = honest.iter().map(|r| u64::from(r.completion_ticks)).sum();
    let started = Instant::now();
    for record in &honest {
        assert_eq!(verify(record, played_by(record)).unwrap(), Verdict::Verified);
    }
    let seconds = started.elapsed().as_secs_f64();
    println!(
        "\nThe {} honest trials of tests/fixtures/honest-wasm-trials.json ({ticks} ticks, every game): \
         {seconds:.2} s on one core, {:.1} trials per second, {:.0} ticks per second",
        honest.len(),
        honest.len() as f64 / seconds,
        ticks as f64 / seconds
    );
}
