//! The planner (`swarm_core::planner`, behind `swarmcontrol plan`) wins games within a fixed
//! candidate budget, and every log it finds verifies as a person's (the server's
//! `verify_checked` with `PlayedBy::Person`: within the time limit, never idle through the
//! pause); an experiment file written here, which it has never seen, is won; the same seed
//! and budget give the same log on 1 and 2 threads. Native only.
#![cfg(not(target_arch = "wasm32"))]

use swarm_core::experiment::file::load_file;
use swarm_core::game::{GameDefinition, ParameterValue};
use swarm_core::games;
use swarm_core::planner::{plan, Found, Options};
use swarm_core::record::{Outcome, TrialRecord};
use swarm_core::verify::{verify_checked, PlayedBy, Verdict};

fn record_of(game: &GameDefinition, parameter: &ParameterValue, seed: u64, found: &Found) -> TrialRecord {
    let run = &found.run;
    TrialRecord {
        game: game.name.into(),
        variant: None,
        parameter: parameter.clone(),
        seed,
        outcome: if found.won() { Outcome::Won } else { Outcome::Abandoned },
        completion_ticks: run.tick(),
        input: run.log().clone(),
        end_reason: run.end().and_then(|e| e.reason()),
    }
}

/// Plans, checks the record verifies as a person's, and returns what was found.
fn planned(game: &GameDefinition, parameter: &ParameterValue, seed: u64, options: Options) -> Found {
    let found = plan(game, parameter, None, seed, options, &|_| false).unwrap();
    eprintln!(
        "{} {parameter} seed {seed}: {} at tick {} ({:.2} s), {} candidates, {} ticks simulated",
        game.name,
        if found.won() { "won" } else { "not won" },
        found.run.tick(),
        f64::from(found.run.tick()) / 60.0,
        found.candidates,
        found.simulated_ticks,
    );
    let record = record_of(game, parameter, seed, &found);
    let checked = record.validate_for(game).unwrap();
    assert_eq!(
        verify_checked(&checked, PlayedBy::Person).unwrap().verdict,
        Verdict::Verified,
        "{} {parameter}",
        game.name
    );
    found
}

fn wins(game: &GameDefinition, parameter: ParameterValue, seed: u64, options: Options) -> Found {
    let found = planned(game, &parameter, seed, options);
    assert!(found.won(), "{} {parameter}: not won", game.name);
    assert!(found.candidates <= options.candidates);
    found
}

#[test]
fn wins_varying_number_at_a_small_n() {
    let options = Options {
        candidates: 12_000,
        ..Options::default()
    };
    let found = wins(
        games::find("varying-number").unwrap(),
        ParameterValue::Integer(10),
        1,
        options,
    );
    // Faster than the fixture's record at N = 30 (3103 ticks)? Not asked; within
    // the game's 15 minutes, and within a minute and a half.
    assert!(found.run.tick() < 90 * 60, "{}", found.run.tick());
}

#[test]
fn wins_robot_positioning_with_one_two_and_four_robots() {
    let game = games::find("robot-positioning").unwrap();
    let options = Options {
        candidates: 3_000,
        ..Options::default()
    };
    let one = wins(game, ParameterValue::Integer(1), 1, options);
    // The fixture's hand-written mean controller took 71 ticks.
    assert!(one.run.tick() <= 71);
    // Two robots under one input: only the walls and the obstacle rearrange them.
    let options = Options {
        candidates: 30_000,
        ..Options::default()
    };
    wins(game, ParameterValue::Integer(2), 1, options);
    // Four: the walls and the obstacle sort them onto four goals.
    let options = Options {
        candidates: 9_000,
        ..Options::default()
    };
    wins(game, ParameterValue::Integer(4), 1, options);
}

/// The S-maze at 100 robots with Brownian noise (the view, the level, changes only what a
/// person sees). Seed 3 at the default beam: seeds 1 and 2 stop 2.47 and 3.39 short at 15 000
/// candidates, and seed 7 needs a beam of 12 (docs/planner.md).
#[test]
fn wins_varying_visualization_at_seed_three() {
    let options = Options {
        candidates: 15_000,
        ..Options::default()
    };
    let found = wins(
        games::find("varying-visualization").unwrap(),
        ParameterValue::Choice("mean".into()),
        3,
        options,
    );
    // 123.35 s (7401 ticks) with 13 904 candidates; the fixture's hand-tuned planner took
    // 24.8 s on seed 7. Within the game's limit, and two and a half minutes.
    assert!(found.run.tick() < 150 * 60, "{}", found.run.tick());
}

/// The block pyramid (three goals on the short wall's far side) with the global pointer
/// law: every block round the wall, one stage at a time, the placed ones kept placed.
#[test]
fn wins_varying_control_with_the_global_law() {
    let options = Options {
        candidates: 9_000,
        ..Options::default()
    };
    let found = wins(
        games::find("varying-control").unwrap(),
        ParameterValue::Choice("global".into()),
        1,
        options,
    );
    assert!(found.run.log().runs().iter().all(|r| r.p.is_some()));
}

/// The pyramid by keys, without noise: six blocks round the short wall, each to within 0.3
/// of its goal, the placed ones kept placed. A beam of 16 (the default 4 covers three goals
/// at most; the hand-tuned planner used 128 and routes drawn by hand). The winning search of
/// the schedule needs about 10 100 candidates: a third of 33 000 holds them, of 30 000 not.
#[test]
fn wins_varying_noise_without_noise() {
    let options = Options {
        beam: 16,
        candidates: 33_000,
        ..Options::default()
    };
    let found = wins(
        games::find("varying-noise").unwrap(),
        ParameterValue::Integer(0),
        1,
        options,
    );
    // The fixture's hand-tuned planner took 85.0 s; within the game's 15 minutes, and two.
    assert!(found.run.tick() < 120 * 60, "{}", found.run.tick());
}

/// The same pyramid with the attractive pointer law: a beam of 16 again (the default 4 left
/// the second goal's block 0.5 short at 30 000); its winning search needs about 6 000 of
/// its third.
#[test]
fn wins_varying_control_with_the_attractive_law() {
    let options = Options {
        beam: 16,
        candidates: 21_000,
        ..Options::default()
    };
    let found = wins(
        games::find("varying-control").unwrap(),
        ParameterValue::Choice("attractive".into()),
        1,
        options,
    );
    // The fixture's hand-tuned planner took 36.2 s.
    assert!(found.run.tick() < 60 * 60, "{}", found.run.tick());
}

/// Foraging with the global law: a hundred robots, 45 of the 50 items home. The measure is
/// the swarm's tour still to go, out to the farthest item the win needs and home; it finds a
/// win in about 16 s of the game's time (the fixture's person-like player, with the
/// attractive law, took 301.6 s).
#[test]
fn wins_foraging_with_the_global_law() {
    let options = Options {
        candidates: 6_000,
        ..Options::default()
    };
    let found = wins(
        games::find("foraging").unwrap(),
        ParameterValue::Choice("global".into()),
        1,
        options,
    );
    assert!(found.run.tick() < 60 * 60, "{}", found.run.tick());
}

/// A 2017 game by its name (experiment files, registered once).
fn experiment_2017(name: &str) -> &'static GameDefinition {
    swarm_tests::register_2017_experiments()
        .into_iter()
        .find(|g| g.name == name)
        .unwrap()
}

/// A 2017 game, an experiment file: the peg pushed through the wall's hole by 40 robots
/// (the fixture's hand-tuned planner took 42.5 s).
#[test]
fn wins_peg_in_hole_with_forty_robots() {
    let game = experiment_2017("peg-in-hole");
    let options = Options {
        candidates: 15_000,
        ..Options::default()
    };
    let found = wins(game, ParameterValue::Integer(40), 1, options);
    assert!(found.run.tick() < 90 * 60, "{}", found.run.tick());
}

/// The 2017 assembly without noise: the two halves of the hexagon pushed together, piece 0
/// around piece 1's body and in along the way its tab slides into the notch (the fit's
/// geodesic, `fit.rs`). The first search wins with about 760 candidates (2 100 in all does
/// not, 2 400 does); the fixture's hand-tuned planner took 33.9 s (2032 ticks).
#[test]
fn wins_assembly_without_noise() {
    let game = experiment_2017("assembly");
    let options = Options {
        candidates: 3_000,
        ..Options::default()
    };
    let found = wins(game, ParameterValue::Integer(0), 1, options);
    // 23.50 s (1410 ticks).
    assert!(found.run.tick() < 60 * 60, "{}", found.run.tick());
}

/// The 2017 assembly and delivery at density 1000: the pair assembled (the fit's measure),
/// then pushed into the goal, the `all-of` one test at a time and the swarm's way round the
/// assembled body. The first search wins near the end of its third (about 6 450
/// candidates; 20 000 in all is barely enough); the fixture's hand-tuned planner took
/// 278.95 s (16 737 ticks).
#[test]
fn wins_assembly_and_delivery_at_density_one() {
    let game = experiment_2017("assembly-and-delivery");
    let options = Options {
        candidates: 22_000,
        ..Options::default()
    };
    let found = wins(game, ParameterValue::Integer(1000), 1, options);
    // 202.85 s (12 171 ticks).
    assert!(found.run.tick() < 240 * 60, "{}", found.run.tick());
}

/// The 2017 puzzle at twice the smallest size: four pieces into one hexagon, each pair that
/// touches there a contact with its own way in (piece 3 into piece 2 too, which the win's
/// pairs do not name). The first search wins with about 2 850 candidates (8 400 in all does
/// not, 9 000 does); the fixture's hand-tuned planner took 51.4 s (3083 ticks).
#[test]
fn wins_puzzle_at_twice_the_size() {
    let game = experiment_2017("puzzle");
    let options = Options {
        candidates: 10_500,
        ..Options::default()
    };
    let found = wins(game, ParameterValue::Integer(200), 1, options);
    // 88.97 s (5338 ticks).
    assert!(found.run.tick() < 120 * 60, "{}", found.run.tick());
}

/// The 2017 predator game with the global pointer law: every robot saved (home) or caught
/// ends it, so the measure is the robots still in the field and their way home.
#[test]
fn wins_predator_with_the_global_law() {
    let game = experiment_2017("predator");
    let options = Options {
        candidates: 3_000,
        ..Options::default()
    };
    wins(game, ParameterValue::Choice("global".into()), 1, options);
}

/// A maze the planner has never seen (tests/fixtures/tiny-maze.json): a wall from the left
/// edge to x = 14, the block below it, the goal above, so the way goes round the wall's end.
const TINY_MAZE: &str = include_str!("../fixtures/tiny-maze.json");

#[test]
fn wins_an_experiment_file_it_has_never_seen() {
    let game = load_file("tiny-maze", TINY_MAZE).unwrap();
    let options = Options {
        candidates: 6_000,
        ..Options::default()
    };
    for n in [2, 4] {
        wins(&game, ParameterValue::Integer(n), 1, options);
    }
}

/// The tiny maze steered by the attractive pointer law (pressed on a half-unit grid around
/// the swarm): a pointer game.
#[test]
fn wins_a_pointer_game() {
    let text = TINY_MAZE
        .replace(r#""name": "tiny-maze""#, r#""name": "tiny-pointer""#)
        .replace(
            r#"{"keys": {"ramp_ticks": 0}}"#,
            r#"{"pointer": {"law": "attractive"}}"#,
        );
    let game = load_file("tiny-pointer", &text).unwrap();
    assert!(matches!(game.input(), swarm_core::game::InputModel::Mouse { .. }));
    let options = Options {
        candidates: 6_000,
        ..Options::default()
    };
    let found = wins(&game, ParameterValue::Integer(2), 1, options);
    assert!(
        found.run.log().runs().iter().all(|r| r.p.is_some()),
        "pressed on every tick"
    );
}

#[test]
fn the_same_seed_and_budget_give_the_same_log_on_one_and_two_threads() {
    let game = load_file("tiny-maze", TINY_MAZE).unwrap();
    let parameter = ParameterValue::Integer(4);
    let on = |threads| {
        let options = Options {
            candidates: 3_000,
            threads,
            ..Options::default()
        };
        planned(&game, &parameter, 7, options)
    };
    let (one, two) = (on(1), on(2));
    assert!(one.won());
    assert_eq!(one.run.log(), two.run.log());
    assert_eq!(one.run.tick(), two.run.tick());
    assert_eq!(one.candidates, two.candidates);
    assert_eq!(one.run.sim().state_hash(), two.run.sim().state_hash());
    // The block measure's cached fields (filled by whichever thread asks first) change
    // nothing either: a short search of the pyramid, played on to the limit.
    let blocks = games::find("varying-control").unwrap();
    let global = ParameterValue::Choice("global".into());
    let short_on = |threads| {
        let options = Options {
            candidates: 600,
            threads,
            ..Options::default()
        };
        plan(blocks, &global, None, 1, options, &|_| false).unwrap()
    };
    let (one, two) = (short_on(1), short_on(2));
    assert_eq!(one.run.log(), two.run.log());
    assert_eq!(one.run.sim().state_hash(), two.run.sim().state_hash());
    // A budget spent before any win still gives a log a person could have played: played on
    // to the time limit, abandoned, and verified above.
    let short = plan(
        &game,
        &parameter,
        None,
        7,
        Options {
            candidates: 72,
            ..Options::default()
        },
        &|_| false,
    )
    .unwrap();
    assert!(!short.won());
    assert_eq!(short.run.tick(), game.max_ticks);
    let record = record_of(&game, &parameter, 7, &short);
    let checked = record.validate_for(&game).unwrap();
    assert_eq!(
        verify_checked(&checked, PlayedBy::Person).unwrap().verdict,
        Verdict::Verified
    );
}
