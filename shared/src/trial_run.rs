//! One running trial, tick by tick, under rules stated as a value: the one place that says
//! what a tick of a trial is. Each tick the input is logged (before stepping, so the log is
//! exactly what the simulation consumed), the world steps, the win test is read, then the
//! rules: the time limit, and for people the ten idle seconds that open the pause. The
//! browser's trial, the honest-trial generator, the automatic controller (headless, in the
//! sweeps and on `/watch`) and the verifier's replay all run trials through it, each with
//! its own [`TrialRules`]; what stays outside is each one's own business (the browser's
//! wall clock and the pause's countdown, the controller's decisions). See
//! docs/decisions.md, "One trial stepper".

pub mod headline;
mod log_player;

pub use log_player::LogPlayer;

use std::fmt;

use crate::game::{GameDefinition, Measure};
use crate::input::{ControlInput, InputLog};
use crate::outcome::{EndReason, Outcome};
use crate::sim::Simulation;
use crate::time::TICK_HZ;

/// Ticks without any input (no key held, no pointer pressed, no force) before a person's
/// trial pauses: "Are you still there?" after 10 simulated seconds, as the original did.
pub const IDLE_TICKS_BEFORE_PAUSE: u32 = 10 * TICK_HZ;

/// Seconds the pause waits for the player before the trial ends (30, as the original did).
/// Wall-clock on the page: nothing is simulated while paused.
pub const IDLE_PAUSE_SECONDS: u32 = 30;

/// Why an idle trial ended, in the words the page and the end screen both use (its
/// [`headline`]): the record's time stops when the pause opens, so the seconds of play and
/// the seconds without input differ, and the sentence says both without contradiction.
pub fn idle_end_clause() -> String {
    format!(
        "no input for {} seconds, and nobody came back during the {IDLE_PAUSE_SECONDS}-second pause",
        IDLE_TICKS_BEFORE_PAUSE / TICK_HZ
    )
}

/// The rules a trial runs under.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TrialRules {
    /// After this many ticks the trial ends abandoned: the game's length limit for people,
    /// the controller's timeout.
    pub time_limit: u32,
    /// People's trials pause after this many ticks in a row without input; `None`: no pause.
    pub idle_pause_ticks: Option<u32>,
    /// Whether the trial may end abandoned at any tick by its player's own word, which a
    /// replay cannot check: the automatic controller's NaN guard. People's trials end only
    /// at a win, the time limit or an idle pause nobody came back from.
    pub may_stop: bool,
}

impl TrialRules {
    /// A person's trial of `game`: its length limit and the idle pause.
    pub fn for_people(game: &GameDefinition) -> Self {
        Self {
            time_limit: game.max_ticks,
            idle_pause_ticks: Some(IDLE_TICKS_BEFORE_PAUSE),
            may_stop: false,
        }
    }

    /// A program's trial of `game` (the Python and Node libraries' stepping): the game's
    /// length limit as for people, no idle pause (a program does not wander off), and it
    /// ends only by a win or the limit. Its log verifies as a person's wherever it never
    /// idles for [`IDLE_TICKS_BEFORE_PAUSE`] ticks in a row.
    pub fn for_programs(game: &GameDefinition) -> Self {
        Self {
            time_limit: game.max_ticks,
            idle_pause_ticks: None,
            may_stop: false,
        }
    }

    /// The automatic controller's trial: `timeout_ticks`, no pause, and its NaN guard may
    /// stop it.
    pub fn for_controller(timeout_ticks: u32) -> Self {
        Self {
            time_limit: timeout_ticks,
            idle_pause_ticks: None,
            may_stop: true,
        }
    }

    /// No rule but the win test: no limit, no pause, the log may end anywhere (a bare
    /// replay of a log).
    pub fn win_test_only() -> Self {
        Self {
            time_limit: u32::MAX,
            idle_pause_ticks: None,
            may_stop: true,
        }
    }

    /// The controller's trial in `game`'s world: its timeout, at most the game's limit.
    pub fn for_controller_in(game: &GameDefinition, timeout_ticks: u32) -> Self {
        Self::for_controller(timeout_ticks.min(game.max_ticks))
    }
}

/// How a trial ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum End {
    /// The win test held.
    Won,
    /// The time limit passed.
    TimeLimit,
    /// The idle pause opened and nobody came back.
    Inactivity,
    /// Its player stopped it (the controller's NaN guard), where the rules allow that.
    Stopped,
    /// Its page went away while it ran or was paused (closed, reloaded, navigated away
    /// from): the browser's word, which a replay can only check for not contradicting the log.
    Left,
}

impl End {
    pub fn outcome(self) -> Outcome {
        match self {
            End::Won => Outcome::Won,
            End::TimeLimit | End::Inactivity | End::Stopped | End::Left => Outcome::Abandoned,
        }
    }

    pub fn as_str(self) -> &'static str {
        match self {
            End::Won => "won",
            End::TimeLimit => "the time limit",
            End::Inactivity => "the idle pause",
            End::Stopped => "stopped by its player",
            End::Left => "its page left",
        }
    }

    /// The reason a record states for this end (none for a win or the controller's stop).
    pub fn reason(self) -> Option<EndReason> {
        match self {
            End::TimeLimit => Some(EndReason::TimeLimit),
            End::Inactivity => Some(EndReason::Idle),
            End::Left => Some(EndReason::Left),
            End::Won | End::Stopped => None,
        }
    }
}

/// Where a trial is after a tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    Running,
    /// The idle pause is open: [`TrialRun::resume`] goes on, [`TrialRun::leave`] ends it.
    IdlePaused,
    Ended(End),
}

impl State {
    /// Its name where a library reports it (the Python and Node bindings): `running`,
    /// `paused` (the idle pause), `won`, `time-limit`, or `ended` for the other ends.
    pub fn name(self) -> &'static str {
        match self {
            State::Running => "running",
            State::IdlePaused => "paused",
            State::Ended(End::Won) => "won",
            State::Ended(End::TimeLimit) => "time-limit",
            State::Ended(_) => "ended",
        }
    }
}

/// A trial in progress: the simulation, the input log and the counters the rules need.
#[derive(Clone)]
pub struct TrialRun {
    sim: Simulation,
    log: InputLog,
    rules: TrialRules,
    idle_ticks: u32,
    state: State,
}

impl TrialRun {
    pub fn new(sim: Simulation, rules: TrialRules) -> Self {
        let state = if rules.time_limit == 0 {
            State::Ended(End::TimeLimit)
        } else {
            State::Running
        };
        Self {
            sim,
            log: InputLog::new(),
            rules,
            idle_ticks: 0,
            state,
        }
    }

    /// One tick with `input`, while the trial runs (nothing otherwise): logged, stepped, then
    /// the win test and the rules, in that order. Returns the state it leaves.
    pub fn step(&mut self, input: ControlInput) -> State {
        if self.state != State::Running {
            return self.state;
        }
        self.log.push(input);
        let won = self.sim.step(input);
        self.idle_ticks = if input == ControlInput::default() {
            self.idle_ticks + 1
        } else {
            0
        };
        self.state = if won {
            State::Ended(End::Won)
        } else if self.log.ticks() >= u64::from(self.rules.time_limit) {
            State::Ended(End::TimeLimit)
        } else if self.rules.idle_pause_ticks.is_some_and(|n| self.idle_ticks >= n) {
            State::IdlePaused
        } else {
            State::Running
        };
        self.state
    }

    /// The player is back from the idle pause: the next tick's input goes on.
    pub fn resume(&mut self) {
        if self.state == State::IdlePaused {
            self.state = State::Running;
            self.idle_ticks = 0;
        }
    }

    /// Nobody came back from the idle pause: the trial ends abandoned here.
    pub fn leave(&mut self) {
        if self.state == State::IdlePaused {
            self.state = State::Ended(End::Inactivity);
        }
    }

    /// The page goes away while the trial runs or is paused: it ends here, abandoned.
    pub fn page_left(&mut self) {
        if matches!(self.state, State::Running | State::IdlePaused) {
            self.state = State::Ended(End::Left);
        }
    }

    /// Its player stops the trial (the controller's NaN guard), where the rules allow it.
    pub fn stop(&mut self) {
        if self.rules.may_stop && matches!(self.state, State::Running | State::IdlePaused) {
            self.state = State::Ended(End::Stopped);
        }
    }

    pub fn state(&self) -> State {
        self.state
    }

    /// How it ended; `None` while it runs or is paused.
    pub fn end(&self) -> Option<End> {
        match self.state {
            State::Ended(end) => Some(end),
            _ => None,
        }
    }

    pub fn sim(&self) -> &Simulation {
        &self.sim
    }

    /// The trial's result under `measure`, once it has ended in a way that gives one: a
    /// won trial's completion time in seconds; the share of robots saved in a trial that ran
    /// to its end (won, or the time limit). `None` otherwise: a trial left or idled away has
    /// no result under either measure.
    pub fn result(&self, measure: Measure) -> Option<f64> {
        match (measure, self.end()?) {
            (Measure::CompletionTime, End::Won) => Some(crate::time::ticks_to_seconds(self.tick())),
            (Measure::PercentSaved, End::Won | End::TimeLimit) => Some(self.sim.percent_saved()),
            _ => None,
        }
    }

    pub fn log(&self) -> &InputLog {
        &self.log
    }

    pub fn rules(&self) -> &TrialRules {
        &self.rules
    }

    /// Ticks simulated so far.
    pub fn tick(&self) -> u32 {
        self.sim.tick()
    }

    /// The simulation and the log, for a record or a replay's result.
    pub fn into_parts(self) -> (Simulation, InputLog) {
        (self.sim, self.log)
    }
}

/// Why a log could not have been played under its rules.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RuleBreach {
    /// The log goes on after the trial ended, by a win or the time limit, at `tick`.
    GoesOnAfter { end: End, tick: u32 },
    /// The idle pause opened at `tick` and the log goes on without input: a pause ends with
    /// a key or a press, the next tick's input.
    IdleThroughPause { tick: u32 },
    /// The log ends at `tick` while the trial was running: a person's trial ends only by a
    /// win, the time limit or an idle pause nobody came back from.
    EndsWhileRunning { tick: u32 },
}

impl fmt::Display for RuleBreach {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::GoesOnAfter { end, tick } => write!(
                f,
                "the input log goes on after the trial ended ({}) at tick {tick}",
                end.as_str()
            ),
            Self::IdleThroughPause { tick } => write!(
                f,
                "the input log stays idle through the pause that opened at tick {tick}, which only an input ends"
            ),
            Self::EndsWhileRunning { tick } => write!(
                f,
                "the input log ends at tick {tick} while the trial was running: a trial ends by a win, the time limit or the idle pause"
            ),
        }
    }
}

/// How a log plays out under rules: where it ended, or the first rule it breaks.
pub fn play_log(sim: Simulation, rules: TrialRules, log: &InputLog) -> (TrialRun, Result<End, RuleBreach>) {
    play_log_watched(sim, rules, log, |_, _| {})
}

/// [`play_log`], showing `watch` the run before its first tick (input `None`) and after every
/// tick it simulates with that tick's input: the derived measures see the very replay the
/// verifier judges.
pub fn play_log_watched(
    sim: Simulation,
    rules: TrialRules,
    log: &InputLog,
    mut watch: impl FnMut(&TrialRun, Option<ControlInput>),
) -> (TrialRun, Result<End, RuleBreach>) {
    let mut player = LogPlayer::new(sim, rules);
    watch(player.run(), None);
    for input in log.iter() {
        if let Err(breach) = player.play(input) {
            return (player.into_run(), Err(breach));
        }
        watch(player.run(), Some(input));
    }
    let end = player.finish();
    (player.into_run(), end)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::game::ParameterValue;
    use crate::games::varying_number;
    use crate::input::{InputRun, Keys};

    fn sim() -> Simulation {
        Simulation::for_trial(&varying_number::GAME, &ParameterValue::Integer(30), None, 1).unwrap()
    }

    fn rules(limit: u32) -> TrialRules {
        TrialRules {
            time_limit: limit,
            ..TrialRules::for_people(&varying_number::GAME)
        }
    }

    fn log(runs: Vec<InputRun>) -> InputLog {
        InputLog::from_runs(runs)
    }

    #[test]
    fn the_rules_end_or_pause_a_trial_in_their_order() {
        let mut run = TrialRun::new(sim(), rules(1000));
        assert_eq!(run.step(ControlInput::keys(Keys::RIGHT)), State::Running);
        for _ in 0..IDLE_TICKS_BEFORE_PAUSE - 1 {
            assert_eq!(run.step(ControlInput::default()), State::Running);
        }
        assert_eq!(run.step(ControlInput::default()), State::IdlePaused);
        // Paused: a tick does nothing until the player is back.
        assert_eq!(run.step(ControlInput::keys(Keys::UP)), State::IdlePaused);
        assert_eq!(run.tick(), 601);
        run.resume();
        assert_eq!(run.step(ControlInput::keys(Keys::UP)), State::Running);
        // The time limit.
        let mut run = TrialRun::new(sim(), rules(3));
        run.step(ControlInput::keys(Keys::UP));
        run.step(ControlInput::keys(Keys::UP));
        assert_eq!(run.step(ControlInput::keys(Keys::UP)), State::Ended(End::TimeLimit));
        assert_eq!(run.log().ticks(), 3);
        // No pause for the controller, and it may stop; a person's trial may not.
        let mut ai = TrialRun::new(sim(), TrialRules::for_controller(700));
        for _ in 0..650 {
            assert_eq!(ai.step(ControlInput::default()), State::Running);
        }
        ai.stop();
        assert_eq!(ai.end(), Some(End::Stopped));
        let mut person = TrialRun::new(sim(), rules(700));
        person.stop();
        assert_eq!(person.state(), State::Running);
    }

    #[test]
    fn a_log_plays_out_as_its_end_or_its_first_breach() {
        let key = |n| InputRun::keys(n, Keys::RIGHT);
        let idle = |n| InputRun::keys(n, 0);
        let end = |l: InputLog, limit| play_log(sim(), rules(limit), &l).1;
        assert_eq!(end(log(vec![key(10), idle(600)]), 5000), Ok(End::Inactivity));
        assert_eq!(
            end(log(vec![key(10), idle(600), key(5), idle(600)]), 5000),
            Ok(End::Inactivity)
        );
        assert_eq!(end(log(vec![key(100)]), 100), Ok(End::TimeLimit));
        assert_eq!(
            end(log(vec![key(10), idle(601)]), 5000),
            Err(RuleBreach::IdleThroughPause { tick: 610 })
        );
        assert_eq!(
            end(log(vec![key(30)]), 5000),
            Err(RuleBreach::EndsWhileRunning { tick: 30 })
        );
        assert_eq!(
            end(log(vec![key(101)]), 100),
            Err(RuleBreach::GoesOnAfter {
                end: End::TimeLimit,
                tick: 100
            })
        );
        // The controller's trial may stop anywhere.
        let (_, stopped) = play_log(sim(), TrialRules::for_controller(5000), &log(vec![key(30)]));
        assert_eq!(stopped, Ok(End::Stopped));
        assert!(RuleBreach::EndsWhileRunning { tick: 30 }
            .to_string()
            .contains("ends at tick 30 while the trial was running"));
    }
}
