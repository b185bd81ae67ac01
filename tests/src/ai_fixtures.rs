//! The automatic controller's outcomes on fixed seeds, recorded natively by
//! `examples/make_ai_fixtures.rs`, for the test that native and wasm agree.

use serde::{Deserialize, Serialize};

/// VI+PF+OR in the journal maze (noise 5, the hexagon) on seeds 1..=10.
pub const SEEDS: std::ops::RangeInclusive<u64> = 1..=10;

/// One seed's outcome as the native build produced it.
#[derive(Debug, Serialize, Deserialize, PartialEq)]
pub struct AiFixture {
    pub seed: u64,
    pub outcome: String,
    pub ticks: u32,
    pub final_hash: String,
}

pub fn ai_fixtures() -> Vec<AiFixture> {
    serde_json::from_str(include_str!("../fixtures/ai-vi-pf-or.json")).expect("tests/fixtures/ai-vi-pf-or.json parses")
}
