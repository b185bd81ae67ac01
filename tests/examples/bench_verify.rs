//! Replay verification throughput on one core: each won fixture verified repeatedly,
//! reported as ticks per second and as trials per second for that trial's length.
//!   cargo run --release -p swarm-tests --example bench_verify   (bench/verify-throughput.sh)

use std::time::Instant;

use swarm_core::verify::{verify, Verdict};
use swarm_tests::won_records;

fn main() {
    println!("| game | ticks per trial | trials verified per second | ticks per second |");
    println!("|---|---|---|---|");
    for record in won_records() {
        // At least a second of work per fixture, whole trials only.
        let started = Instant::now();
        let mut trials = 0u32;
        while trials < 3 || started.elapsed().as_secs_f64() < 1.0 {
            assert_eq!(verify(&record).unwrap(), Verdict::Verified);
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
    // No single average: a tick costs from one robot's worth (robot positioning) to a
    // hundred robots' and fifty food items' (foraging), so each game is its own row.
}
