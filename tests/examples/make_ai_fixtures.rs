//! Writes tests/fixtures/ai-vi-pf-or.json: the VI+PF+OR controller's outcome, ticks and
//! final-state hash on each fixed seed, run natively.
//!   cargo run --release -p swarm-tests --example make_ai_fixtures

use swarm_core::controller::ai_trial::run_journal;
use swarm_core::controller::config::Preset;
use swarm_core::controller::hybrid::SolvedPlanner;
use swarm_core::controller::world::scene_for;
use swarm_core::hash::format_hash;
use swarm_tests::ai_fixtures::{AiFixture, SEEDS};

fn main() {
    let config = Preset::ViPfOr.config();
    let planner = SolvedPlanner::for_scene(&scene_for(&config), &config).expect("the maze has a goal");
    let fixtures: Vec<AiFixture> = SEEDS
        .map(|seed| {
            let t = run_journal(&config, &planner, seed);
            println!(
                "seed {seed}: {} after {} ticks ({:.1} s)",
                t.outcome.as_str(),
                t.ticks,
                t.seconds()
            );
            AiFixture {
                seed,
                outcome: t.outcome.as_str().to_owned(),
                ticks: t.ticks,
                final_hash: format_hash(t.final_hash),
            }
        })
        .collect();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/ai-vi-pf-or.json");
    std::fs::write(path, serde_json::to_string_pretty(&fixtures).unwrap() + "\n")
        .expect("the fixtures folder is writable");
    println!("wrote {path}");
}
