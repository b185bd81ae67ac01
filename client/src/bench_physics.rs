//! Issue 7's physics benchmark ("the physics step in Node, side by side",
//! `docs/performance.md`): the "Varying number" scene at any N, stepped along a fixed key
//! schedule with Brownian noise, the whole tick inside the core.
//!
//! * [`scene`]: the game's own scene builder for any N (beyond its 1–500 domain too: radius
//!   2/√N, the start grid, 80·r² per robot), plus noise of magnitude U[0, max] in a uniform
//!   direction per robot per tick, `max` = "Varying visualization"'s noise-to-force ratio
//!   (5/6.4) times this game's per-robot force. The noise is the core's own (the seeded PCG
//!   noise stream of [`Simulation`]).
//! * [`keys_at`]: the input schedule, the same for every engine (the JS engines get the
//!   control vector it gives per tick from the scene export).
//! * [`Bench`]: a running benchmark; `bench_physics_js::PhysicsBench` is what Node calls
//!   (`bench/physics/engines/ours.mjs`): one call steps any number of ticks, so no
//!   particle crosses the JS/wasm boundary.
//!
//! This file uses swarm-core only (the wasm-bindgen wrapper is `bench_physics_js.rs`), so
//! `tests/examples/bench_physics.rs` (the native run and the JSON export for the JS
//! engines) includes it by path, natively and when swarm-tests is built for wasm32: the wasm build, the native run
//! and the JS engines' scene all come from this one definition.

use swarm_core::game::{ParameterValue, Scene};
use swarm_core::games::{varying_number, varying_visualization};
use swarm_core::input::{ControlInput, Keys};
use swarm_core::sim::Simulation;

/// Ticks of one benchmark run (50 simulated seconds).
pub const TICKS: u32 = 3000;

/// Seed of the scene's layout stream and of the noise stream (the start grid uses neither
/// random draw, so only the noise depends on it).
pub const SEED: u64 = 1;

/// Noise magnitude per unit of control force: "Varying visualization"'s (5 against 6.4).
pub fn noise_per_force() -> f32 {
    let scene = varying_visualization::GAME
        .scene(&ParameterValue::Choice("full-state".into()), None, SEED)
        .expect("full-state is a level");
    scene.noise_max_force / scene.robots[0].max_force
}

/// The key schedule: (first tick after the phase, keys held, name). It drives the swarm
/// right along the bottom corridor with the hexagon, up through the right-hand opening,
/// left along the middle corridor, up through the left-hand opening and right along the top.
pub const SCHEDULE: [(u32, u8, &str); 5] = [
    (720, Keys::RIGHT, "right"),
    (1080, Keys::UP, "up"),
    (1980, Keys::LEFT, "left"),
    (2400, Keys::UP, "up"),
    (TICKS, Keys::RIGHT, "right"),
];

/// Keys held on tick `tick` (none after the schedule).
pub fn keys_at(tick: u32) -> u8 {
    SCHEDULE
        .iter()
        .find(|(end, _, _)| tick < *end)
        .map_or(0, |(_, keys, _)| *keys)
}

/// The "Varying number" scene with `n` robots (constant total force, the experiment's
/// variant), built by the game's own function for any `n`, with the benchmark's noise.
pub fn scene(n: u32) -> Scene {
    let mut scene = varying_number::scene_with(n, varying_number::CONSTANT_TOTAL_FORCE);
    let force = scene.robots.first().map_or(0.0, |r| r.max_force);
    scene.noise_max_force = noise_per_force() * force;
    scene
}

/// A running benchmark: the simulation of [`scene`] and its position in the schedule.
pub struct Bench {
    sim: Simulation,
}

impl Bench {
    pub fn new(n: u32) -> Self {
        Self {
            sim: Simulation::new(scene(n), SEED),
        }
    }

    /// Steps `ticks` ticks of the schedule (the game's whole tick: keyboard model, force
    /// and noise on every robot, the physics step, the win test).
    pub fn step(&mut self, ticks: u32) {
        for _ in 0..ticks {
            let keys = keys_at(self.sim.tick());
            self.sim.step(ControlInput::keys(keys));
        }
    }

    pub fn tick(&self) -> u32 {
        self.sim.tick()
    }

    /// The determinism tests' fingerprint of the whole dynamic state.
    pub fn state_hash(&self) -> u64 {
        self.sim.state_hash()
    }

    /// Where things are, for comparing the engines' runs: the swarm's mean x, y and the
    /// hexagon's x, y and angle.
    pub fn summary(&self) -> [f32; 5] {
        let n = self.sim.robot_count().max(1) as f32;
        let sum = (0..self.sim.robot_count()).fold(swarm_core::Vec2::ZERO, |s, i| s + self.sim.robot_position(i));
        let (hex, angle) = self.sim.workpiece_pose(0);
        [sum.x / n, sum.y / n, hex.x, hex.y, angle]
    }
}
