//! Plays the predator game (`experiments/predator.json`) to its end with the global
//! controller and a fixed herding cycle along the S-maze (left, down through the top bar's
//! gap, right, down through the middle bar's gap, left toward home), and prints the ended
//! record as JSON on stdout (the fixture `tests/fixtures/ended-predator-global.json`), the
//! share saved on stderr. Its end is the game's: no robot left, or the time limit.
//! `cargo run --release -p swarm-tests --example play_predator -- 1` (the seed).

use swarm_core::game::ParameterValue;
use swarm_core::input::{ControlInput, InputLog};
use swarm_core::record::{replay, EndReason, Outcome, TrialRecord};
use swarm_core::sim::Simulation;
use swarm_core::Vec2;

/// Pointer positions of the global law (it pushes every robot toward the pointer as seen
/// from the field's centre) and how long each is held, in ticks.
const CYCLE: [(Vec2, u32); 5] = [
    (Vec2::new(0.0, 10.0), 240),
    (Vec2::new(10.0, 20.0), 120),
    (Vec2::new(20.0, 10.0), 240),
    (Vec2::new(10.0, 20.0), 120),
    (Vec2::new(0.0, 12.0), 240),
];

fn main() {
    let seed: u64 = std::env::args().nth(1).map_or(1, |s| s.parse().expect("a seed"));
    let game = swarm_tests::register_2017_experiments()
        .into_iter()
        .find(|g| g.name == "predator")
        .expect("predator is among the 2017 games");
    let parameter = ParameterValue::Choice("global".into());
    let mut sim = Simulation::for_trial(game, &parameter, None, seed).expect("the predator scene");
    let mut log = InputLog::new();
    let mut won = false;
    'play: for (at, ticks) in CYCLE.iter().cycle() {
        for _ in 0..*ticks {
            if sim.tick() == game.max_ticks {
                break 'play;
            }
            let input = ControlInput::pointer(*at);
            log.push(input);
            if sim.step(input) {
                won = true;
                break 'play;
            }
        }
    }
    let (outcome, end_reason) = if won {
        (Outcome::Won, None)
    } else {
        (Outcome::Abandoned, Some(EndReason::TimeLimit))
    };
    let record = TrialRecord {
        game: game.name.to_owned(),
        variant: None,
        parameter,
        seed,
        input: log,
        outcome,
        completion_ticks: sim.tick(),
        end_reason,
    };
    let replayed = replay(&record).expect("the record replays");
    assert_eq!(
        replayed.ticks, record.completion_ticks,
        "the replay ends on the same tick"
    );
    eprintln!(
        "predator, seed {seed}: {} % saved, {} caught, at tick {} ({outcome:?})",
        sim.percent_saved(),
        sim.robots_caught(),
        sim.tick()
    );
    println!("{}", serde_json::to_string(&record).expect("a record serialises"));
}
