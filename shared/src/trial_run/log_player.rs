//! A log played back one input at a time: what the verifier's replay does in one pass
//! ([`super::play_log_watched`] is a loop over it), held as a value so the replay page can
//! stop anywhere, keep copies as snapshots and go on from one. The checks between inputs
//! (nothing after the end, the idle pause ends only with an input) are here once.

use crate::input::ControlInput;
use crate::sim::Simulation;

use super::{End, RuleBreach, State, TrialRules, TrialRun};

/// A trial being replayed from its log: [`Self::play`] each input in order, then
/// [`Self::finish`] at the log's end.
#[derive(Clone)]
pub struct LogPlayer {
    run: TrialRun,
}

impl LogPlayer {
    pub fn new(sim: Simulation, rules: TrialRules) -> Self {
        Self {
            run: TrialRun::new(sim, rules),
        }
    }

    /// Plays the log's next input: one tick, resuming an open idle pause first. An input the
    /// rules forbid here (after the end, an idle tick in the pause) is the breach, and
    /// nothing is simulated.
    pub fn play(&mut self, input: ControlInput) -> Result<State, RuleBreach> {
        match self.run.state() {
            State::Ended(end) => {
                return Err(RuleBreach::GoesOnAfter {
                    end,
                    tick: self.run.tick(),
                })
            }
            State::IdlePaused if input == ControlInput::default() => {
                return Err(RuleBreach::IdleThroughPause { tick: self.run.tick() })
            }
            State::IdlePaused => self.run.resume(),
            State::Running => {}
        }
        Ok(self.run.step(input))
    }

    /// The log has no more input: how the trial ended (an open idle pause that nobody ended
    /// is the idle end; a running trial ends only where its rules let its player stop).
    pub fn finish(&mut self) -> Result<End, RuleBreach> {
        match self.run.state() {
            State::Ended(end) => Ok(end),
            State::IdlePaused => {
                self.run.leave();
                Ok(End::Inactivity)
            }
            State::Running if self.run.rules().may_stop => {
                self.run.stop();
                Ok(End::Stopped)
            }
            State::Running => Err(RuleBreach::EndsWhileRunning { tick: self.run.tick() }),
        }
    }

    pub fn run(&self) -> &TrialRun {
        &self.run
    }

    pub fn into_run(self) -> TrialRun {
        self.run
    }
}
