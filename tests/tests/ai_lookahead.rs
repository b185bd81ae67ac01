//! The lookahead preset (docs/controller.md, "The lookahead preset") delivers the hexagon on
//! seed 8, where ours and VI+PF+OR push it back into the start's dead end and time out
//! (docs/controller/tail.md, cause 1), and does so deterministically: the same trial twice,
//! and the same final hash as the native build recorded (the look-ahead simulates clones,
//! so a platform difference in them would change the trial). One trial of about 27 s
//! simulated with its look-ahead: a few seconds of test time.

use swarm_core::controller::ai_trial::{run_journal, AiOutcome};
use swarm_core::controller::config::Preset;
use swarm_core::controller::hybrid::SolvedPlanner;
use swarm_core::controller::world::scene_for;
use swarm_core::hash::format_hash;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

/// Seed 8's trial as the native release build ran it (`ours_steps`, PRESET=lookahead).
const SEED: u64 = 8;
const TICKS: u32 = 1648;
const FINAL_HASH: &str = "2db1276f1285fc5f";

#[test]
fn lookahead_delivers_where_ours_times_out_and_repeats_itself() {
    let config = Preset::Lookahead.config();
    let planner = SolvedPlanner::for_scene(&scene_for(&config), &config).expect("the maze has a goal");
    let first = run_journal(&config, &planner, SEED);
    assert_eq!(first.outcome, AiOutcome::Delivered, "{:.1} s", first.seconds());
    assert_eq!(
        (first.ticks, format_hash(first.final_hash).as_str()),
        (TICKS, FINAL_HASH)
    );
    let again = run_journal(&config, &planner, SEED);
    assert_eq!(again, first, "the same seed gives the same trial");
}
