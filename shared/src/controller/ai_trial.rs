//! One headless trial of the automatic controller: the world of a configuration, the
//! autopilot at the wheel from tick 0, until the object is delivered, the NaN guard fires
//! or the timeout (docs/original.md C2.7, C5.2). Everything is simulated
//! ticks, so a trial's outcome depends on its configuration and seed only.

use crate::game::{GameDefinition, ParameterValue, Scene};
use crate::input::{ControlInput, InputLog};
use crate::record::{Outcome, TrialRecord};
use crate::sim::Simulation;
use crate::time::TICK_HZ;
use crate::trial_run::{End, State, TrialRules, TrialRun};

use super::autopilot::Autopilot;
use super::config::ControllerConfig;
use super::hybrid::{DecisionMode, SolvedPlanner};
use super::world::scene_for;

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
    pub fn to_record(
        &self,
        game: &GameDefinition,
        variant: Option<&str>,
        parameter: ParameterValue,
        seed: u64,
    ) -> TrialRecord {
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
            end_reason: None,
        }
    }
}

/// Runs the configuration's own world (the journal maze as the configuration sets it up)
/// with noise seed `seed`.
pub fn run_journal(config: &ControllerConfig, planner: &SolvedPlanner, seed: u64) -> AiTrial {
    let scene = scene_for(config);
    let pilot = Autopilot::with_planner(config.clone(), planner.clone());
    run(scene, pilot, seed, config.timeout_ticks)
}

/// Runs `pilot` on `scene` until delivery, failure or `timeout_ticks`.
pub fn run(scene: Scene, pilot: Autopilot, seed: u64, timeout_ticks: u32) -> AiTrial {
    let mut run = AiRun::new(scene, pilot, seed, timeout_ticks);
    while run.step(None).is_none() {}
    run.trial().expect("a finished run has a trial")
}

/// A trial of the autopilot one tick at a time: [`run`] and the browser's watch mode step
/// it the same way, so a watched trial and a headless one of the same world and seed are
/// the same trial. Each tick is the core's [`TrialRun`] under the controller's rules (its
/// timeout, no idle pause): the input (the autopilot's, or a human's who took over) is
/// logged, the world steps, a win ends it; then the autopilot observes and decides, and its
/// NaN guard may stop it.
pub struct AiRun {
    run: TrialRun,
    pilot: Autopilot,
    /// Ticks in push, variance, re-gather and stuck mode.
    mode_ticks: [u32; 4],
    outcome: Option<AiOutcome>,
}

impl AiRun {
    pub fn new(scene: Scene, pilot: Autopilot, seed: u64, timeout_ticks: u32) -> Self {
        Self {
            run: TrialRun::new(Simulation::new(scene, seed), TrialRules::for_controller(timeout_ticks)),
            pilot,
            mode_ticks: [0; 4],
            outcome: None,
        }
    }

    /// One tick with the autopilot's input, or `human`'s when given: the autopilot still
    /// observes every tick (its timers run on, so it can take the swarm back), and its NaN
    /// guard ends only its own run, not a human's. Returns the outcome once finished (and
    /// does nothing more after that).
    pub fn step(&mut self, human: Option<ControlInput>) -> Option<AiOutcome> {
        if self.outcome.is_some() {
            return self.outcome;
        }
        if self.run.end() == Some(End::TimeLimit) {
            self.outcome = Some(AiOutcome::Timeout);
            return self.outcome;
        }
        let input = human.unwrap_or_else(|| self.pilot.input());
        let state = self.run.step(input);
        if state == State::Ended(End::Won) {
            self.outcome = Some(AiOutcome::Delivered);
            return self.outcome;
        }
        match self.pilot.observe(self.run.sim()).mode {
            DecisionMode::Push => self.mode_ticks[0] += 1,
            DecisionMode::Variance => self.mode_ticks[1] += 1,
            DecisionMode::Regather => self.mode_ticks[2] += 1,
            DecisionMode::Stuck => self.mode_ticks[3] += 1,
            DecisionMode::Failed if human.is_none() => {
                self.run.stop();
                self.outcome = Some(AiOutcome::Failed);
            }
            DecisionMode::Failed => {}
        }
        if self.outcome.is_none() && state == State::Ended(End::TimeLimit) {
            self.outcome = Some(AiOutcome::Timeout);
        }
        self.outcome
    }

    pub fn sim(&self) -> &Simulation {
        self.run.sim()
    }

    pub fn pilot(&self) -> &Autopilot {
        &self.pilot
    }

    /// The input so far, one entry per tick.
    pub fn input(&self) -> &InputLog {
        self.run.log()
    }

    pub fn outcome(&self) -> Option<AiOutcome> {
        self.outcome
    }

    pub fn timeout_ticks(&self) -> u32 {
        self.run.rules().time_limit
    }

    /// The finished trial; `None` while it runs.
    pub fn trial(&self) -> Option<AiTrial> {
        let [push_ticks, variance_ticks, regather_ticks, stuck_ticks] = self.mode_ticks;
        Some(AiTrial {
            outcome: self.outcome?,
            ticks: self.run.tick(),
            push_ticks,
            variance_ticks,
            regather_ticks,
            stuck_ticks,
            input: self.run.log().clone(),
            final_hash: self.run.sim().state_hash(),
        })
    }
}
