//! Our preset (docs/controller.md, "A controller of ours") delivers the hexagon on seeds
//! where VI+PF+OR does not: 23 and 66, where VI+PF+OR's active region empties as the object
//! falls back down the left transfer column and its NaN guard ends the trial (about 61 s and
//! 51 s; docs/controller/tail.md), and 35, where its re-gather waits for minutes on a
//! corner count that the stranded robots never make up (358 s). Ours takes 102.2, 80.5 and
//! 96.3 s on them (docs/controller/ours-100.csv); the bounds leave about 10 % over those.

use swarm_core::controller::ai_trial::{run_journal, AiOutcome};
use swarm_core::controller::config::Preset;
use swarm_core::controller::hybrid::SolvedPlanner;
use swarm_core::controller::world::scene_for;
use swarm_core::time::TICK_HZ;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

#[test]
fn ours_delivers_where_vi_pf_or_fails_or_crawls() {
    let config = Preset::Ours.config();
    let planner = SolvedPlanner::for_scene(&scene_for(&config), &config).expect("the maze has a goal");
    for (seed, within_s) in [(23, 110), (66, 90), (35, 105)] {
        let t = run_journal(&config, &planner, seed);
        assert_eq!(
            t.outcome,
            AiOutcome::Delivered,
            "seed {seed}: {:?} at {:.1} s",
            t.outcome,
            t.seconds()
        );
        assert!(t.ticks < within_s * TICK_HZ, "seed {seed}: {:.1} s", t.seconds());
    }
}
