//! The Node-facing wrapper of the physics benchmark (`bench_physics.rs`, wasm only): kept
//! apart because `tests/examples/bench_physics.rs` includes that file by path into a crate
//! without wasm-bindgen, also when the tests are built for wasm32.

use crate::bench_physics::Bench;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
extern "C" {
    /// The host's high-resolution clock (Node and browsers have `performance.now`).
    #[wasm_bindgen(js_namespace = performance, js_name = now)]
    fn performance_now() -> f64;
}

/// `new PhysicsBench(n)`, then `step(ticks)` (returns the milliseconds it took, timed
/// inside wasm), `state_hash()` and `summary()`.
#[wasm_bindgen]
pub struct PhysicsBench(Bench);

#[wasm_bindgen]
impl PhysicsBench {
    #[wasm_bindgen(constructor)]
    pub fn new(n: u32) -> Self {
        Self(Bench::new(n))
    }

    /// Steps `ticks` ticks inside wasm; returns the elapsed milliseconds.
    pub fn step(&mut self, ticks: u32) -> f64 {
        let started = performance_now();
        self.0.step(ticks);
        performance_now() - started
    }

    pub fn tick(&self) -> u32 {
        self.0.tick()
    }

    /// The final-state hash as the determinism tests print it (16 hex digits).
    pub fn state_hash(&self) -> String {
        swarm_core::hash::format_hash(self.0.state_hash())
    }

    /// Swarm mean x, y, hexagon x, y, angle.
    pub fn summary(&self) -> Vec<f32> {
        self.0.summary().to_vec()
    }
}
