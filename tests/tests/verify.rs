//! Replay verification, natively and as wasm: every won fixture (the six games) and an AI
//! trial verify; a forged completion time, a forged outcome and the same log claimed for
//! another seed are each rejected with the mismatch named.

use swarm_core::controller::ai_trial::run_journal;
use swarm_core::controller::config::Preset;
use swarm_core::controller::hybrid::SolvedPlanner;
use swarm_core::game::ParameterValue;
use swarm_core::games::journal_maze;
use swarm_core::record::Outcome;
use swarm_core::verify::{verify, Mismatch, Verdict};
use swarm_tests::won_records;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

#[test]
fn honest_records_verify() {
    for r in won_records() {
        assert_eq!(verify(&r).unwrap(), Verdict::Verified, "{}", r.game);
    }
    let config = Preset::ViPfOr.config();
    let planner = SolvedPlanner::for_scene(&journal_maze::scene_for(&config), &config).unwrap();
    let t = run_journal(&config, &planner, 4);
    let ai = t.to_record(&journal_maze::GAME, None, ParameterValue::Integer(5), 4);
    assert_eq!(verify(&ai).unwrap(), Verdict::Verified);
}

#[test]
fn forgeries_are_rejected_with_the_mismatch() {
    for honest in won_records() {
        let mut faster = honest.clone();
        faster.completion_ticks -= 60;
        assert_eq!(
            verify(&faster).unwrap(),
            Verdict::Rejected(Mismatch::CompletionTicks {
                claimed: honest.completion_ticks - 60,
                replayed: honest.completion_ticks
            }),
            "{}: a forged time",
            honest.game
        );

        let mut lost = honest.clone();
        lost.outcome = Outcome::Abandoned;
        assert_eq!(
            verify(&lost).unwrap(),
            Verdict::Rejected(Mismatch::Outcome {
                claimed: Outcome::Abandoned,
                replayed: Outcome::Won
            }),
            "{}: a forged outcome",
            honest.game
        );

        let mut elsewhere = honest.clone();
        elsewhere.seed += 1;
        // A fixture without noise or random layout (the 0 % noise one, the maze without
        // noise) plays the same on every seed; those with them must not verify elsewhere.
        let verdict = verify(&elsewhere).unwrap();
        if matches!(honest.game.as_str(), "varying-visualization" | "foraging") {
            assert_ne!(verdict, Verdict::Verified, "{}: a log for another seed", honest.game);
        }
    }
    // The controller's trial in noise W = 5, claimed for the next seed.
    let config = Preset::ViPfOr.config();
    let planner = SolvedPlanner::for_scene(&journal_maze::scene_for(&config), &config).unwrap();
    let t = run_journal(&config, &planner, 4);
    let elsewhere = t.to_record(&journal_maze::GAME, None, ParameterValue::Integer(5), 5);
    assert!(matches!(verify(&elsewhere).unwrap(), Verdict::Rejected(_)));
}
