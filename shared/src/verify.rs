//! Replay verification: a submitted record is believed only if re-simulating its seed and
//! input log under the rules it was played by gives exactly the outcome and completion
//! ticks it claims, and ends the way those rules end a trial. The original stored whatever
//! time a browser posted; here a forged time, a forged outcome, a log played on another
//! seed, or one no player could have sent (idle through the pause, going on after the end,
//! stopping mid-run) is caught by the same deterministic core, and the same
//! [`TrialRun`](crate::trial_run::TrialRun), that the browser ran.

use std::fmt;

use crate::input::ControlInput;
use crate::record::{CheckedRecord, EndReason, Outcome, RecordError, TrialRecord};
use crate::sim::Simulation;
use crate::trial_run::{play_log_watched, End, RuleBreach, TrialRules, TrialRun};

/// Why a replay disagrees with its record.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mismatch {
    Outcome {
        claimed: Outcome,
        replayed: Outcome,
    },
    CompletionTicks {
        claimed: u32,
        replayed: u32,
    },
    /// The log breaks the rules its player played by.
    Rules(RuleBreach),
    /// The record says it ended for one reason, the replay ends it another way.
    EndReason {
        claimed: EndReason,
        replayed: End,
    },
}

impl fmt::Display for Mismatch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Outcome { claimed, replayed } => write!(
                f,
                "the record claims {} but its input log replays to {}",
                claimed.as_str(),
                replayed.as_str()
            ),
            Self::CompletionTicks { claimed, replayed } => write!(
                f,
                "the record claims completion after {claimed} ticks but its input log replays to {replayed}"
            ),
            Self::Rules(breach) => breach.fmt(f),
            Self::EndReason { claimed, replayed } => write!(
                f,
                "the record says it ended by {} but its input log replays to an end by {}",
                claimed.as_str(),
                replayed.as_str()
            ),
        }
    }
}

/// The verdict on a record that is well formed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    Verified,
    Rejected(Mismatch),
}

/// Who played a record, and so the rules it is replayed by.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlayedBy {
    /// A person, on the page: the game's length limit and the idle pause.
    Person,
    /// The automatic controller with this timeout (at most the game's limit); its NaN guard
    /// may stop it at any tick.
    Controller { timeout_ticks: u32 },
}

impl PlayedBy {
    /// Who played a stored trial, by its `controller` (a preset's name, `None` for a
    /// person): the server's verifier, `swarmcontrol replay` and the replay page all read
    /// the rules this way.
    pub fn of_controller(controller: Option<&str>) -> Result<Self, String> {
        match controller {
            None => Ok(PlayedBy::Person),
            Some(name) => crate::controller::config::Preset::from_name(name)
                .map(|p| PlayedBy::Controller {
                    timeout_ticks: p.config().timeout_ticks,
                })
                .ok_or_else(|| format!("unknown controller {name:?}")),
        }
    }

    pub fn rules(self, game: &crate::game::GameDefinition) -> TrialRules {
        match self {
            PlayedBy::Person => TrialRules::for_people(game),
            PlayedBy::Controller { timeout_ticks } => TrialRules::for_controller_in(game, timeout_ticks),
        }
    }
}

/// A verdict and, for a verified abandoned trial, why it ended (the replay's finding, or the
/// browser's word for `left`): what the server stores as the trial's end reason.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Checked {
    pub verdict: Verdict,
    pub end_reason: Option<EndReason>,
    /// A verified trial's result under its game's measure where it is not the completion
    /// time (the share of robots saved): found by the replay, never taken from the record.
    pub score: Option<f64>,
    /// A verified trial's [`Simulation::state_hash`] after its last tick: the fingerprint a
    /// download's `final_hash` carries, so anyone's replay can be compared bit for bit.
    pub final_hash: Option<u64>,
}

/// Replays `record` under the rules of `by` and compares; an invalid record is an error,
/// not a verdict. One pass: a log that breaks the rules is rejected at the first breach.
pub fn verify(record: &TrialRecord, by: PlayedBy) -> Result<Verdict, RecordError> {
    verify_ending(record, by).map(|c| c.verdict)
}

/// [`verify`], also saying why a verified abandoned trial ended. A claimed end reason must be
/// the replay's (the time limit, the idle pause), except `left`, which the replay cannot see:
/// it is believed when the log does not contradict it (it ends while the trial runs or its
/// pause is open, never after a win or the time limit).
pub fn verify_ending(record: &TrialRecord, by: PlayedBy) -> Result<Checked, RecordError> {
    verify_checked(&record.validate()?, by)
}

/// [`verify_ending`] of a record already checked, against the definition of its game it
/// was checked under (the server's: the version its trial was assigned under, so editing an
/// experiment file never changes a stored verdict). An error only where the game cannot
/// build the record's scene.
pub fn verify_checked(checked: &CheckedRecord<'_>, by: PlayedBy) -> Result<Checked, RecordError> {
    verify_watched(checked, by, |_, _| {})
}

/// [`verify_checked`], showing `watch` the replay after every tick (`swarmcontrol replay`'s
/// derived measures): one replay gives both the verdict and what the measures see.
pub fn verify_watched(
    checked: &CheckedRecord<'_>,
    by: PlayedBy,
    watch: impl FnMut(&TrialRun, Option<ControlInput>),
) -> Result<Checked, RecordError> {
    let (record, game) = (checked.record(), checked.game());
    let sim = Simulation::for_trial(game, &record.parameter, Some(checked.variant()), record.seed)?;
    let (run, end) = play_log_watched(sim, by.rules(game), &record.input, watch);
    let rejected = |m| {
        Ok(Checked {
            verdict: Verdict::Rejected(m),
            end_reason: None,
            score: None,
            final_hash: None,
        })
    };
    let left = record.end_reason == Some(EndReason::Left);
    let end = match end {
        Ok(End::Inactivity) if left => End::Left,
        Err(RuleBreach::EndsWhileRunning { .. }) if left => End::Left,
        Ok(end) => end,
        // A log that ends mid-run never won: a claimed win is first of all a false one.
        Err(RuleBreach::EndsWhileRunning { .. }) if record.outcome == Outcome::Won => {
            return rejected(Mismatch::Outcome {
                claimed: Outcome::Won,
                replayed: Outcome::Abandoned,
            })
        }
        Err(breach) => return rejected(Mismatch::Rules(breach)),
    };
    if end.outcome() != record.outcome {
        return rejected(Mismatch::Outcome {
            claimed: record.outcome,
            replayed: end.outcome(),
        });
    }
    if let Some(claimed) = record.end_reason.filter(|c| end.reason() != Some(*c)) {
        return rejected(Mismatch::EndReason { claimed, replayed: end });
    }
    if run.tick() != record.completion_ticks {
        return rejected(Mismatch::CompletionTicks {
            claimed: record.completion_ticks,
            replayed: run.tick(),
        });
    }
    Ok(Checked {
        verdict: Verdict::Verified,
        end_reason: end.reason(),
        score: (!game.measure.is_time()).then(|| run.result(game.measure)).flatten(),
        final_hash: Some(run.sim().state_hash()),
    })
}
