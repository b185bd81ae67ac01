//! One headless trial of the automatic controller: the world of a configuration, the
//! autopilot at the wheel from tick 0, until the object is delivered, the NaN guard fires
//! or the timeout (spec `automatic-controller.md` §2.7, §5.2). Everything is simulated
//! ticks, so a trial's outcome depends on its configuration and seed only.

use crate::game::{GameDefinition, ParameterValue, Scene};
use crate::record::{Outcome, TrialRecord};
use crate::games::journal_maze;
use crate::input::InputLog;
use crate::sim::Simulation;
use crate::time::TICK_HZ;

use super::autopilot::Autopilot;
use super::config::ControllerConfig;
use super::hybrid::{DecisionMode, SolvedPlanner};

/// How an automatic trial ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AiOutcome {
    /// The object's centre reached the goal.
    Delivered,
    /// The timeout passed first (the original's "run time error").
    Timeout,
    /// The NaN guard fired: no robot in the region, or an undefined re-gather corner
    /// (the original's "NaN" outcome).
    Failed,
}

impl AiOutcome {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Delivered => "delivered",
            Self::Timeout => "timeout",
            Self::Failed => "nan",
        }
    }
}

/// What one trial did: outcome, ticks simulated, ticks spent in each mode, and the input
/// log that replays it.
#[derive(Clone, Debug, PartialEq)]
pub struct AiTrial {
    pub outcome: AiOutcome,
    pub ticks: u32,
    /// Ticks in push, variance, re-gather and stuck mode.
    pub push_ticks: u32,
    pub variance_ticks: u32,
    pub regather_ticks: u32,
    pub stuck_ticks: u32,
    pub input: InputLog,
    /// [`Simulation::state_hash`] after the last tick, for comparing targets.
    pub final_hash: u64,
}

impl AiTrial {
    /// Completion in simulated seconds.
    pub fn seconds(&self) -> f64 {
        f64::from(self.ticks) / f64::from(TICK_HZ)
    }

    /// The trial as a human trial's record of `game` (whose scene it ran in): won when
    /// delivered, else abandoned at its last tick, with the controller's input log.
    pub fn to_record(&self, game: &GameDefinition, variant: Option<&str>, parameter: ParameterValue, seed: u64) -> TrialRecord {
        TrialRecord {
            game: game.name.to_owned(),
            variant: variant.map(str::to_owned),
            parameter,
            seed,
            input: self.input.clone(),
            outcome: if self.outcome == AiOutcome::Delivered {
                Outcome::Won
            } else {
                Outcome::Abandoned
            },
            completion_ticks: self.ticks,
        }
    }
}

/// Runs the configuration's own world (the journal maze as the configuration sets it up)
/// with noise seed `seed`.
pub fn run_journal(config: &ControllerConfig, planner: &SolvedPlanner, seed: u64) -> AiTrial {
    let scene = journal_maze::scene_for(config);
    let pilot = Autopilot::with_planner(config.clone(), planner.clone());
    run(scene, pilot, seed, config.timeout_ticks)
}

/// Runs `pilot` on `scene` until delivery, failure or `timeout_ticks`.
pub fn run(scene: Scene, mut pilot: Autopilot, seed: u64, timeout_ticks: u32) -> AiTrial {
    let mut sim = Simulation::new(scene, seed);
    let mut trial = AiTrial {
        outcome: AiOutcome::Timeout,
        ticks: 0,
        push_ticks: 0,
        variance_ticks: 0,
        regather_ticks: 0,
        stuck_ticks: 0,
        input: InputLog::new(),
        final_hash: 0,
    };
    while sim.tick() < timeout_ticks {
        let input = pilot.input();
        trial.input.push(input);
        let won = sim.step(input);
        trial.ticks = sim.tick();
        if won {
            trial.outcome = AiOutcome::Delivered;
            break;
        }
        let decision = pilot.observe(&sim);
        match decision.mode {
            DecisionMode::Push => trial.push_ticks += 1,
            DecisionMode::Variance => trial.variance_ticks += 1,
            DecisionMode::Regather => trial.regather_ticks += 1,
            DecisionMode::Stuck => trial.stuck_ticks += 1,
            DecisionMode::Failed => {
                trial.outcome = AiOutcome::Failed;
                break;
            }
        }
    }
    trial.final_hash = sim.state_hash();
    trial
}
