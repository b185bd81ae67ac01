//! What the measures see of one tick of a replay: a few numbers taken from the run, so a
//! 15-minute trial's states are a few megabytes and the measures are plain functions of them.

use crate::game::WinTest;
use crate::input::ControlInput;
use crate::sim::Simulation;
use crate::trial_run::{State, TrialRun};
use crate::Vec2;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TickState {
    /// The first workpiece's centre (the object pushed), where the game has one.
    pub object: Option<Vec2>,
    /// The swarm's mean position.
    pub swarm_mean: Option<Vec2>,
    /// √ of the trace of the swarm's covariance: its RMS distance from its mean.
    pub spread: Option<f32>,
    /// The tick's input (the default, nothing held, at the start).
    pub input: ControlInput,
    /// The idle pause opened at this tick.
    pub paused: bool,
    /// Robot positioning: the share of goals with a robot on them.
    pub goals_held: Option<f32>,
    /// Foraging: food brought home so far.
    pub food_collected: Option<u32>,
}

impl TickState {
    /// The run as `play_log_watched` shows it: before the first tick (`input` `None`) or
    /// after the tick that had `input`.
    pub fn of(run: &TrialRun, input: Option<ControlInput>) -> Self {
        let sim = run.sim();
        let moments = sim.swarm_moments();
        Self {
            object: (!sim.scene().workpieces.is_empty() && sim.workpiece_present(0)).then(|| sim.workpiece_pose(0).0),
            swarm_mean: moments.map(|m| m.mean),
            spread: moments.map(|m| libm::sqrtf(m.var_x + m.var_y)),
            input: input.unwrap_or_default(),
            paused: input.is_some() && run.state() == State::IdlePaused,
            goals_held: goals_held(sim),
            food_collected: sim.scene().carriers.is_some().then(|| sim.food_collected()),
        }
    }
}

fn goals_held(sim: &Simulation) -> Option<f32> {
    match sim.scene().win {
        WinTest::RobotsOnGoals { capture_radius } if !sim.scene().goals.is_empty() => {
            Some(sim.robots_on_goals(capture_radius) as f32 / sim.scene().goals.len() as f32)
        }
        _ => None,
    }
}
