//! The win tests of the 2017 games shipped as experiment files are real: a known winning
//! input log of each (found by the beam search of the since removed
//! `examples/plan_2017.rs`: peg-in-hole with 40 robots, 42.5 s; assembly at noise 0, 33.9 s; assembly-and-delivery at 1000 g/m²,
//! 279.0 s; puzzle at 200 %, 51.4 s; tests/fixtures/won-*.json) wins, on exactly its last
//! tick, and neither the same log cut 30 ticks short nor doing nothing as long does; and
//! its replay ends in the final state the native build recorded, bit for bit. Predator,
//! which has no position to win, has an ended trial (`examples/play_predator.rs`, global,
//! seed 3; tests/fixtures/ended-predator-global.json): it ends with no robot left on its
//! last tick, 41 % saved and 59 caught, with its hash, and not 30 ticks sooner. Runs
//! natively and as wasm under Node, so a wasm simulation that drifts by one bit from the
//! native one fails here.

use swarm_core::game::Measure;
use swarm_core::hash::format_hash;
use swarm_core::input::{InputLog, InputRun, Keys};
use swarm_core::record::{replay, Outcome, TrialRecord};
use swarm_core::sim::Simulation;
use swarm_core::trial_run::{play_log, End, TrialRules};
use swarm_tests::{ended_predator_record, register_2017_experiments, won_2017_records};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

/// The final-state hash of each fixture's replay, as the native build computed it
/// (`swarm_core::record::replay(..).final_hash`), by game.
const EXPECTED_HASHES: [(&str, &str); 4] = [
    ("peg-in-hole", "bcee94d4d86e4365"),
    ("assembly", "8920fb2e4e1cd2ac"),
    ("assembly-and-delivery", "26ee9d0e6f8e238f"),
    ("puzzle", "de517eea19e5991c"),
];

/// The fixtures, with their games registered.
fn records() -> Vec<TrialRecord> {
    register_2017_experiments();
    won_2017_records()
}

#[test]
fn registering_the_2017_games_twice_is_harmless() {
    let first: Vec<_> = register_2017_experiments().iter().map(|g| g.name).collect();
    let again: Vec<_> = register_2017_experiments().iter().map(|g| g.name).collect();
    for name in ["peg-in-hole", "assembly", "assembly-and-delivery", "puzzle", "predator"] {
        assert!(first.contains(&name), "{name} is among the 2017 games: {first:?}");
    }
    assert_eq!(first, again);
    for name in first {
        assert!(swarm_core::games::find(name).is_some(), "{name} is registered");
    }
}

#[test]
fn the_winning_logs_of_the_2017_games_win_on_their_last_tick() {
    let records = records();
    let games: Vec<_> = records.iter().map(|r| r.game.as_str()).collect();
    assert_eq!(
        games,
        ["peg-in-hole", "assembly", "assembly-and-delivery", "puzzle"],
        "a won record for each 2017 game with a win test"
    );
    for record in records {
        assert_eq!(record.outcome, Outcome::Won, "{}", record.game);
        let result = replay(&record).unwrap();
        assert_eq!(result.outcome, Outcome::Won, "{}", record.game);
        assert_eq!(result.ticks, record.completion_ticks, "{}", record.game);
        assert_eq!(
            u64::from(result.ticks),
            record.input.ticks(),
            "{}: the log ends at the win",
            record.game
        );
        let game = swarm_core::games::find(&record.game).unwrap();
        assert!(
            result.ticks <= game.max_ticks,
            "{}: won within the time limit",
            record.game
        );
    }
}

#[test]
fn the_same_logs_cut_30_ticks_short_do_not_win() {
    for mut record in records() {
        let cut = record.input.ticks() as usize - 30;
        record.input = record.input.first(cut as u64);
        let result = replay(&record).unwrap();
        assert_eq!(result.outcome, Outcome::Abandoned, "{}", record.game);
        assert_eq!(result.ticks as usize, cut, "{}", record.game);
    }
}

#[test]
fn doing_nothing_for_as_long_does_not_win_a_2017_game() {
    for mut record in records() {
        record.input = InputLog::from_runs(vec![InputRun {
            n: record.completion_ticks,
            k: Keys::none(),
            p: None,
            u: None,
        }]);
        assert_eq!(replay(&record).unwrap().outcome, Outcome::Abandoned, "{}", record.game);
    }
}

#[test]
fn the_2017_fixtures_replay_to_the_native_final_state() {
    for record in records() {
        let (_, expected) = EXPECTED_HASHES
            .iter()
            .find(|(game, _)| *game == record.game)
            .unwrap_or_else(|| panic!("{}: no expected hash", record.game));
        let result = replay(&record).unwrap();
        assert_eq!(
            format_hash(result.final_hash),
            *expected,
            "{}: final-state hash differs on this target",
            record.game
        );
        // The hash depends on the run: another seed ends elsewhere.
        let mut other = record.clone();
        other.seed += 1;
        assert_ne!(replay(&other).unwrap().final_hash, result.final_hash, "{}", record.game);
    }
}

#[test]
fn the_predator_fixture_ends_with_no_robot_left_and_its_share_saved() {
    register_2017_experiments();
    let record = ended_predator_record();
    let game = swarm_core::games::find(&record.game).unwrap();
    let sim = Simulation::for_trial(game, &record.parameter, None, record.seed).unwrap();
    let (run, end) = play_log(sim, TrialRules::for_people(game), &record.input);
    assert_eq!(end, Ok(End::Won), "no robot left, on the log's last tick");
    assert_eq!(run.tick(), record.completion_ticks);
    assert_eq!(run.result(Measure::PercentSaved), Some(41.0));
    assert_eq!(run.sim().robots_caught(), 59);
    let result = replay(&record).unwrap();
    assert_eq!(
        format_hash(result.final_hash),
        PREDATOR_HASH,
        "final-state hash differs on this target"
    );
    // Cut short, robots are still out: not ended.
    let shorter = record.input.first(record.input.ticks() - 30);
    let sim = Simulation::for_trial(game, &record.parameter, None, record.seed).unwrap();
    let (run, _) = play_log(sim, TrialRules::win_test_only(), &shorter);
    assert!(
        !run.sim().is_won(),
        "robots still in the field after {} ticks",
        run.tick()
    );
    assert!(run.sim().robots_saved() + run.sim().robots_caught() < 100);
}

/// The predator fixture's final-state hash, as the native build computed it.
const PREDATOR_HASH: &str = "ac9186f54c457d65";
