//! Shared pieces of the cross-crate tests: the scripted maze player, the replay fixtures and
//! the generator of honest trials.

pub mod ai_fixtures;
pub mod config_overrides;
pub mod honest_trials;
pub mod keyboard_search;
pub mod maze_driver;

use serde::{Deserialize, Serialize};
use swarm_core::controller::config::Preset;
use swarm_core::games;
use swarm_core::record::{Outcome, TrialRecord};
use swarm_core::verify::PlayedBy;

/// A record and what its replay produced natively when the fixture was made.
#[derive(Debug, Serialize, Deserialize)]
pub struct ReplayFixture {
    pub name: String,
    pub expected_hash: String,
    pub expected_ticks: u32,
    pub expected_outcome: Outcome,
    pub record: TrialRecord,
}

/// The replay fixtures, compiled in so the wasm build needs no file system.
pub fn replay_fixtures() -> Vec<ReplayFixture> {
    serde_json::from_str(include_str!("../fixtures/replays.json")).expect("tests/fixtures/replays.json parses")
}

/// Won trials of every game, each found by a hand-tuned planner of `examples/` since replaced
/// by the core's (`swarmcontrol plan`; docs/testing.md, "Fixtures"): "Varying number" with
/// N = 30 and "Varying visualization" in mean mode with seed 7, "Varying noise" at 0 %,
/// "Varying control" and "Foraging" with the attractive controller, and "Robot positioning"
/// with one robot.
pub fn won_records() -> Vec<TrialRecord> {
    [
        include_str!("../fixtures/won-varying-number-n30.json"),
        include_str!("../fixtures/won-varying-visualization-mean.json"),
        include_str!("../fixtures/won-varying-noise-0.json"),
        include_str!("../fixtures/won-varying-control-attractive.json"),
        include_str!("../fixtures/won-foraging-attractive.json"),
        include_str!("../fixtures/won-robot-positioning-n1.json"),
    ]
    .into_iter()
    .map(|json| serde_json::from_str(json).expect("a won fixture parses"))
    .collect()
}

/// Who played a record of the fixtures, as the server knows it from the trial's source: the
/// automatic controller on its own worlds (the journal maze), a person everywhere else.
pub fn played_by(record: &TrialRecord) -> PlayedBy {
    if games::controller_worlds().iter().any(|g| g.name == record.game) {
        PlayedBy::Controller {
            timeout_ticks: Preset::ViPfOr.config().timeout_ticks,
        }
    } else {
        PlayedBy::Person
    }
}

/// The 2017 games shipped as experiment files (`experiments/peg-in-hole.json`,
/// `assembly.json`, `assembly-and-delivery.json`, `puzzle.json`, `predator.json`),
/// registered beside the built-in games so that
/// `record::replay` finds them by name. Loads and registers them on the first call only;
/// every call returns the same definitions.
pub fn register_2017_experiments() -> Vec<&'static swarm_core::game::GameDefinition> {
    static REGISTERED: std::sync::OnceLock<Vec<&'static swarm_core::game::GameDefinition>> = std::sync::OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            let files = [
                ("peg-in-hole.json", include_str!("../../experiments/peg-in-hole.json")),
                ("assembly.json", include_str!("../../experiments/assembly.json")),
                (
                    "assembly-and-delivery.json",
                    include_str!("../../experiments/assembly-and-delivery.json"),
                ),
                ("puzzle.json", include_str!("../../experiments/puzzle.json")),
                ("predator.json", include_str!("../../experiments/predator.json")),
            ];
            let loaded = files
                .into_iter()
                .map(|(file, json)| {
                    swarm_core::experiment::load(json).unwrap_or_else(|e| panic!("experiments/{file}: {e}"))
                })
                .collect();
            games::register(loaded).expect("the 2017 games' names are free")
        })
        .clone()
}

/// Won trials of the 2017 games, each found by the since removed `examples/plan_2017.rs`
/// (seed 1): peg-in-hole with 40 robots, assembly at noise 0, assembly-and-delivery at density
/// 1000 g/m² and puzzle at size 200 %. Call [`register_2017_experiments`] before replaying.
pub fn won_2017_records() -> Vec<TrialRecord> {
    [
        include_str!("../fixtures/won-peg-in-hole-n40.json"),
        include_str!("../fixtures/won-assembly-noise-0.json"),
        include_str!("../fixtures/won-assembly-and-delivery-density-1000.json"),
        include_str!("../fixtures/won-puzzle-size-200.json"),
    ]
    .into_iter()
    .map(|json| serde_json::from_str(json).expect("a won fixture parses"))
    .collect()
}

/// An ended trial of predator, which has no position to win: the global controller's herding
/// cycle of `examples/play_predator.rs` (seed 3) played until no robot was left, 41 % of
/// them saved. Call [`register_2017_experiments`] before replaying.
pub fn ended_predator_record() -> TrialRecord {
    serde_json::from_str(include_str!("../fixtures/ended-predator-global.json")).expect("the predator fixture parses")
}
