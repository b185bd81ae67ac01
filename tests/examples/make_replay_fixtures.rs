//! Regenerates `tests/fixtures/replays.json`, the records whose native replay hashes the
//! determinism tests compare every target against. Run it after a deliberate change to the
//! simulation, and say in the commit why the hashes changed:
//! `cargo run --release -p swarm-tests --example make_replay_fixtures > tests/fixtures/replays.json`

use swarm_core::game::ParameterValue;
use swarm_core::games::varying_number;
use swarm_core::hash::format_hash;
use swarm_core::input::{ControlInput, InputLog};
use swarm_core::record::{replay, Outcome, TrialRecord};
use swarm_core::sim::Simulation;
use swarm_tests::maze_driver::{swarm_mean, MazeDriver};
use swarm_tests::ReplayFixture;

/// Plays `ticks` ticks with the scripted driver (so the swarm hits walls and the hexagon).
fn scripted_record(n: u32, variant: Option<&str>, seed: u64, ticks: u32) -> TrialRecord {
    let game = &varying_number::GAME;
    let parameter = ParameterValue::Integer(n);
    let mut sim = Simulation::for_trial(game, &parameter, variant, seed).unwrap();
    let mut driver = MazeDriver::default();
    let mut input = InputLog::new();
    let mut won = false;
    while sim.tick() < ticks && !won {
        let mean = swarm_mean(&sim);
        let tick_input = ControlInput {
            keys: driver.keys(sim.workpiece_pose(0).0, mean),
            ..Default::default()
        };
        input.push(tick_input);
        won = sim.step(tick_input);
    }
    TrialRecord {
        game: game.name.into(),
        variant: variant.map(str::to_owned),
        parameter,
        seed,
        input,
        outcome: if won { Outcome::Won } else { Outcome::Abandoned },
        completion_ticks: sim.tick(),
        end_reason: None,
    }
}

fn main() {
    let cases = [
        ("n100-constant-force", scripted_record(100, None, 42, 1800)),
        (
            "n500-diameter-force",
            scripted_record(500, Some(varying_number::DIAMETER_FORCE), 7, 900),
        ),
        ("n1-constant-force", scripted_record(1, None, 3, 1200)),
        // A won trial, found by the since removed plan_maze example (beam search); kept as its own file.
        (
            "n30-won",
            serde_json::from_str(include_str!("../fixtures/won-varying-number-n30.json")).unwrap(),
        ),
        // Brownian noise on: the noise draws (libm sincos) must agree across targets too.
        (
            "visualization-mean-won",
            serde_json::from_str(include_str!("../fixtures/won-varying-visualization-mean.json")).unwrap(),
        ),
    ];
    let fixtures: Vec<ReplayFixture> = cases
        .into_iter()
        .map(|(name, record)| {
            let result = replay(&record).unwrap();
            ReplayFixture {
                name: name.into(),
                expected_hash: format_hash(result.final_hash),
                expected_ticks: result.ticks,
                expected_outcome: result.outcome,
                record,
            }
        })
        .collect();
    println!("{}", serde_json::to_string_pretty(&fixtures).unwrap());
}
