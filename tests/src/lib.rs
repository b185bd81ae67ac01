//! Shared pieces of the cross-crate tests: the scripted maze player and the replay fixtures.

pub mod maze_driver;

use serde::{Deserialize, Serialize};
use swarm_core::record::{Outcome, TrialRecord};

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

/// Won trials, found by `examples/plan_maze.rs`: "Varying number" with N = 30, and "Varying
/// visualization" in mean mode with seed 7 (Brownian noise on).
pub fn won_records() -> Vec<TrialRecord> {
    [
        include_str!("../fixtures/won-varying-number-n30.json"),
        include_str!("../fixtures/won-varying-visualization-mean.json"),
    ]
    .into_iter()
    .map(|json| serde_json::from_str(json).expect("a won fixture parses"))
    .collect()
}
