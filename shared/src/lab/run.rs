//! A lab run, one tick at a time: the same steps drive a headless run (a loop) and a page
//! that draws one tick per frame.
//!
//! Each [`LabRun::step`] applies the control vector the previous step computed (none on the
//! first, as the original's IDLE frame), steps the physics once (each robot's noise drawn
//! by the simulation in index order: magnitude U[0, W), then angle), and then computes the
//! statistics and the next control vector: the original's one frame of latency.

use crate::controller::hysteresis::{Band, Hysteresis, Mode, PerAxis};
use crate::controller::pd::pd_control;
use crate::input::{ControlInput, Force};
use crate::sim::Simulation;
use crate::Vec2;

use super::setup::{HybridFlag, LabSetup, Law};
use super::world;

/// Whether each axis is in variance mode (hybrid laws; both false otherwise).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AxisFlags {
    pub x: bool,
    pub y: bool,
}

/// What one tick shows: the state after its step and what the law made of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LabSample {
    /// Ticks stepped so far (1 after the first step).
    pub tick: u32,
    /// Swarm mean and mean velocity (plain averages over every robot).
    pub mean: Vec2,
    pub velocity: Vec2,
    /// Population variances and covariance of the robots' centres (÷ n).
    pub var_x: f32,
    pub var_y: f32,
    pub cov_xy: f32,
    /// The scheduled goal (mean and hybrid laws) or the variance law's goal.
    pub target: Vec2,
    /// The goal the PD law steered to this tick (the wall goal in variance mode).
    pub goal: Vec2,
    /// The variance law's σ²ref.
    pub reference: Option<f32>,
    /// The control force per robot computed now, applied during the next step (N).
    pub control: Vec2,
    /// The control force applied during this tick's step, as quantised for the simulation.
    pub applied: Vec2,
    pub flags: AxisFlags,
    /// The hybrid's σ²max and σ²min.
    pub band: Option<Band>,
}

/// A seeded run of a [`LabSetup`].
pub struct LabRun {
    setup: LabSetup,
    sim: Simulation,
    max_force: f32,
    radius: f32,
    /// The force to apply on the next step.
    pending: Option<Force>,
    /// The variance law's x goal, kept while σx² equals the reference (2 at the start).
    variance_x_goal: f32,
    combined: Hysteresis,
    per_axis: PerAxis,
}

impl LabRun {
    pub fn new(setup: LabSetup, seed: u64) -> Self {
        let scene = world::scene(setup.layout, setup.noise_w);
        let max_force = scene.robots[0].max_force;
        let radius = scene.robots[0].radius;
        Self {
            setup,
            sim: Simulation::new(scene, seed),
            max_force,
            radius,
            pending: None,
            variance_x_goal: 2.0,
            combined: Hysteresis::default(),
            per_axis: PerAxis::default(),
        }
    }

    pub fn setup(&self) -> &LabSetup {
        &self.setup
    }

    /// The simulation, for drawing the robots and walls.
    pub fn simulation(&self) -> &Simulation {
        &self.sim
    }

    /// Whether the run has stepped its setup's ticks (stepping further still works).
    pub fn is_done(&self) -> bool {
        self.sim.tick() >= self.setup.ticks
    }

    /// Steps once and returns what the tick shows.
    pub fn step(&mut self) -> LabSample {
        let input = ControlInput {
            force: self.pending,
            ..ControlInput::default()
        };
        let applied = self.pending.map_or(Vec2::ZERO, |f| f.vector() * self.max_force);
        self.sim.step(input);
        let m = self.sim.swarm_moments().expect("the lab box has robots");
        let n = self.sim.robot_count();
        let velocity = (0..n).fold(Vec2::ZERO, |s, i| s + self.sim.robot_velocity(i)) / n as f32;
        let tick = self.sim.tick();
        let phase = self.setup.phase(tick - 1);
        let mut sample = LabSample {
            tick,
            mean: m.mean,
            velocity,
            var_x: m.var_x,
            var_y: m.var_y,
            cov_xy: m.cov_xy,
            target: Vec2::ZERO,
            goal: Vec2::ZERO,
            reference: None,
            control: Vec2::ZERO,
            applied,
            flags: AxisFlags::default(),
            band: None,
        };
        let u = match self.setup.law {
            Law::Mean { gains, goals } => {
                sample.target = goals[phase];
                sample.goal = goals[phase];
                pd_control(m.mean, velocity, sample.goal, gains)
            }
            Law::Variance {
                gains,
                k_var,
                references,
                y_goal,
            } => {
                let reference = references[phase];
                self.variance_x_goal = coded_x_goal(reference, m.var_x).unwrap_or(self.variance_x_goal);
                sample.reference = Some(reference);
                sample.goal = Vec2::new(self.variance_x_goal, y_goal);
                sample.target = sample.goal;
                pd_control(m.mean, velocity, sample.goal, gains) + Vec2::new(k_var * (reference - m.var_x), 0.0)
            }
            Law::Hybrid {
                gains,
                flag,
                rule,
                targets,
                wall_goal,
            } => {
                let band = rule.band(n, self.radius, self.setup.noise_w);
                sample.flags = self.update_flags(flag, m.var_x, m.var_y, band);
                sample.band = Some(band);
                sample.target = targets[phase];
                sample.goal = Vec2::new(
                    if sample.flags.x { wall_goal.x } else { sample.target.x },
                    if sample.flags.y { wall_goal.y } else { sample.target.y },
                );
                pd_control(m.mean, velocity, sample.goal, gains)
            }
        };
        sample.control = u;
        self.pending = Some(Force::of(u / self.max_force));
        sample
    }

    /// The hybrid's flags after this tick's variances.
    fn update_flags(&mut self, flag: HybridFlag, var_x: f32, var_y: f32, band: Band) -> AxisFlags {
        match flag {
            HybridFlag::CodedX => {
                // One flag on σx²; y's variance is ignored, so y is never in variance mode.
                let mode = self.per_axis.update(var_x, 0.0, band).x;
                AxisFlags {
                    x: mode == Mode::Variance,
                    y: false,
                }
            }
            HybridFlag::Combined => {
                let on = self.combined.update(var_x, var_y, band) == Mode::Variance;
                AxisFlags { x: on, y: on }
            }
            HybridFlag::PerAxis => {
                let modes = self.per_axis.update(var_x, var_y, band);
                AxisFlags {
                    x: modes.x == Mode::Variance,
                    y: modes.y == Mode::Variance,
                }
            }
        }
    }

    /// Runs the rest of the setup's ticks, returning every sample.
    pub fn run_to_end(mut self) -> Vec<LabSample> {
        let remaining = self.setup.ticks.saturating_sub(self.sim.tick());
        (0..remaining).map(|_| self.step()).collect()
    }
}

/// The variance demo's x goal: 1 or 1.5 for σ²ref 0.5 and 1.25 or 2 for 1.5, the first of
/// each pair when σx² is above the reference (shrink against the left wall), the second when
/// below; `None` when σx² equals it (the goal stays) or for another reference.
fn coded_x_goal(reference: f32, var_x: f32) -> Option<f32> {
    let (shrink, grow) = if reference == 0.5 {
        (1.0, 1.5)
    } else if reference == 1.5 {
        (1.25, 2.0)
    } else {
        return None;
    };
    if var_x > reference {
        Some(shrink)
    } else if var_x < reference {
        Some(grow)
    } else {
        None
    }
}
