//! The automatic controller at the wheel of a [`Simulation`]: it reads the swarm and the
//! object after each tick, decides, and gives its control vector as the next tick's input,
//! so the controller sees the world with the original's one tick of latency
//! (docs/original.md C2.6: u is built from the previous frame's decision).

use crate::game::Scene;
use crate::input::ControlInput;
use crate::sim::Simulation;
use crate::Vec2;

use super::config::ControllerConfig;
use super::hybrid::{Decision, HybridController, Observation, SolvedPlanner};
use super::layout::MazeLayout;
use super::lookahead::{Lookahead, Pilot};
use super::world::PUSH_FORCE;

/// The controller plus the buffers it reads the simulation into (no allocation per tick).
#[derive(Clone, Debug)]
pub struct Autopilot {
    controller: HybridController,
    /// The last decision; its u is the next tick's input. `None` before the first tick,
    /// when the original's control input was still zero.
    last: Option<Decision>,
    positions: Vec<Vec2>,
    velocities: Vec<Vec2>,
    /// The `lookahead` preset's planner where the object stalls; `None` in every other.
    lookahead: Option<Box<Lookahead<Autopilot>>>,
}

impl Autopilot {
    /// An autopilot for `scene`: its grid and goal, its maze layout (the configuration's
    /// where the walls give it, so the journal maze keeps the coded corners), and its
    /// robots' number and radius (the hysteresis thresholds depend on them) replace the
    /// configuration's.
    /// `None` unless the scene is an S-maze with a goal, an object and robots.
    pub fn for_scene(scene: &Scene, config: ControllerConfig) -> Option<Self> {
        if scene.workpieces.is_empty() || scene.robots.is_empty() {
            return None;
        }
        let config = ControllerConfig {
            robot_count: scene.robots.len() as u32,
            robot_radius: scene.robots[0].radius,
            layout: MazeLayout::for_scene_as_coded(scene, &config.layout)?,
            ..config
        };
        let planner = SolvedPlanner::for_scene(scene, &config)?;
        Some(Self::with_planner(config, planner))
    }

    /// An autopilot on an already solved planner (the sweeps solve it once per world).
    pub fn with_planner(config: ControllerConfig, planner: SolvedPlanner) -> Self {
        let n = config.robot_count as usize;
        Self {
            lookahead: config.lookahead.map(|c| Box::new(Lookahead::new(c))),
            controller: HybridController::with_planner(config, planner),
            last: None,
            positions: Vec::with_capacity(n),
            velocities: Vec::with_capacity(n),
        }
    }

    /// This tick's input: the last decision's u in units of the robots' full force (the
    /// push force Kp·1 is full force), or nothing before the first decision.
    pub fn input(&self) -> ControlInput {
        if let Some(push) = self.push() {
            return ControlInput::force(push);
        }
        let u = self.last.map_or(Vec2::ZERO, |d| d.u);
        ControlInput::force(u / PUSH_FORCE)
    }

    /// Reads the simulation after a tick and decides the next input.
    pub fn observe(&mut self, sim: &Simulation) -> &Decision {
        self.positions.clear();
        self.velocities.clear();
        for i in 0..sim.robot_count() {
            self.positions.push(sim.robot_position(i));
            self.velocities.push(sim.robot_velocity(i));
        }
        let obs = Observation {
            tick: sim.tick(),
            positions: &self.positions,
            velocities: &self.velocities,
            object: sim.workpiece_pose(0).0,
        };
        let decision = self.controller.step(&obs);
        self.last = Some(decision);
        // The look-ahead simulates clones of this autopilot without itself.
        if let Some(mut lookahead) = self.lookahead.take() {
            lookahead.after_tick(sim, self);
            self.lookahead = Some(lookahead);
        }
        self.last.as_ref().expect("just set")
    }

    /// The look-ahead's push in force, which replaces the last decision's u as the input
    /// (the `lookahead` preset), in units of full force.
    pub fn push(&self) -> Option<Vec2> {
        self.lookahead.as_ref().and_then(|l| l.push())
    }

    /// The look-ahead, in the `lookahead` preset.
    pub fn lookahead(&self) -> Option<&Lookahead<Autopilot>> {
        self.lookahead.as_deref()
    }

    /// The decision behind the current input.
    pub fn decision(&self) -> Option<&Decision> {
        self.last.as_ref()
    }

    pub fn config(&self) -> &ControllerConfig {
        self.controller.config()
    }

    pub fn planner(&self) -> &SolvedPlanner {
        self.controller.planner()
    }
}

impl Pilot for Autopilot {
    fn input(&self) -> ControlInput {
        Autopilot::input(self)
    }

    fn observe(&mut self, sim: &Simulation) {
        Autopilot::observe(self, sim);
    }
}
