//! The automatic controller end to end: VI+PF+OR delivers the hexagon in the journal maze
//! on at least 9 of the seeds 1–10 within the timeout, with exactly the outcomes, ticks and
//! final-state hashes the native build recorded (tests/fixtures/ai-vi-pf-or.json: 9
//! delivered, seed 8 times out). Runs natively and as wasm32 under Node, so the two targets
//! are proven to play the same trials; a trial's input log, stored as a record, replays to
//! the same win; the controller delivers in our Varying number maze too; and the journal
//! game driven through `for_scene` is the headless trial.

use swarm_core::controller::ai_trial::{run_journal, AiOutcome};
use swarm_core::controller::config::Preset;
use swarm_core::controller::hybrid::SolvedPlanner;
use swarm_core::controller::world::scene_for;
use swarm_core::game::ParameterValue;
use swarm_core::games::journal_maze;
use swarm_core::hash::format_hash;
use swarm_core::record::{replay, Outcome};
use swarm_tests::ai_fixtures::{ai_fixtures, SEEDS};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

#[test]
fn vi_pf_or_delivers_on_nine_of_ten_seeds_as_recorded() {
    let config = Preset::ViPfOr.config();
    let planner = SolvedPlanner::for_scene(&scene_for(&config), &config).expect("the maze has a goal");
    let fixtures = ai_fixtures();
    assert_eq!(
        fixtures.iter().map(|f| f.seed).collect::<Vec<_>>(),
        SEEDS.collect::<Vec<_>>()
    );
    let mut delivered = 0;
    for f in &fixtures {
        let t = run_journal(&config, &planner, f.seed);
        assert_eq!(t.outcome.as_str(), f.outcome, "seed {}: outcome", f.seed);
        assert_eq!(t.ticks, f.ticks, "seed {}: ticks", f.seed);
        assert_eq!(
            format_hash(t.final_hash),
            f.final_hash,
            "seed {}: final state differs on this target",
            f.seed
        );
        if t.outcome == AiOutcome::Delivered {
            delivered += 1;
            assert!(t.ticks < config.timeout_ticks);
        }
    }
    assert!(delivered >= 9, "delivered on {delivered} of 10 seeds");
}

#[test]
fn an_ai_trial_is_a_record_that_replays_to_the_same_win() {
    let config = Preset::ViPfOr.config();
    let planner = SolvedPlanner::for_scene(&scene_for(&config), &config).expect("the maze has a goal");
    let seed = 3;
    let t = run_journal(&config, &planner, seed);
    assert_eq!(t.outcome, AiOutcome::Delivered);
    let record = t.to_record(
        &journal_maze::GAME,
        Some("hexagon"),
        ParameterValue::Integer(journal_maze::DEFAULT_NOISE),
        seed,
    );
    let json = serde_json::to_string(&record).unwrap();
    assert!(
        json.contains(r#""u":["#),
        "the log holds control vectors: {}",
        &json[..200.min(json.len())]
    );
    let result = replay(&serde_json::from_str(&json).unwrap()).expect("the record is valid");
    assert_eq!((result.outcome, result.ticks), (Outcome::Won, t.ticks));
    assert_eq!(result.final_hash, t.final_hash);
}

#[test]
fn the_controller_delivers_in_our_varying_number_maze_too() {
    use swarm_core::controller::ai_trial::run;
    use swarm_core::controller::autopilot::Autopilot;
    use swarm_core::games::varying_number;
    // The maze's corners and regions come from its walls; 100 robots of radius 0.2.
    let game = &varying_number::GAME;
    let scene = game.scene(&ParameterValue::Integer(100), None, 1).unwrap();
    let pilot = Autopilot::for_scene(&scene, Preset::ViPfOr.config()).expect("the maze is an S-maze");
    let t = run(scene, pilot, 1, game.max_ticks);
    assert_eq!(t.outcome, AiOutcome::Delivered, "after {} ticks", t.ticks);
    let record = t.to_record(game, None, ParameterValue::Integer(100), 1);
    let result = replay(&record).expect("the record is valid");
    assert_eq!((result.outcome, result.ticks), (Outcome::Won, t.ticks));
}

#[test]
fn the_journal_game_driven_by_for_scene_is_the_headless_trial() {
    use swarm_core::controller::ai_trial::run;
    use swarm_core::controller::autopilot::Autopilot;
    // /watch drives the game's scene through `Autopilot::for_scene`; it must be the trial
    // the sweeps and the fixtures run (seed 1: delivered after 3111 ticks).
    let game = &journal_maze::GAME;
    let scene = game.scene(&ParameterValue::Integer(5), Some("hexagon"), 1).unwrap();
    let pilot = Autopilot::for_scene(&scene, Preset::ViPfOr.config()).unwrap();
    let watched = run(scene, pilot, 1, game.max_ticks);
    let fixture = &ai_fixtures()[0];
    assert_eq!(
        (watched.outcome.as_str(), watched.ticks),
        (fixture.outcome.as_str(), fixture.ticks)
    );
    assert_eq!(format_hash(watched.final_hash), fixture.final_hash);
}
