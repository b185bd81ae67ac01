//! Trial records: what one trial was (game, variant, parameter, seed), what the player did
//! (the input log) and what they claim came of it (outcome, completion ticks), and
//! [`replay`], which re-runs a record and says what really came of it.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::game::{GameDefinition, GameError, ParameterValue};
use crate::games;
use crate::input::InputLog;
use crate::rng::MAX_SEED;
use crate::sim::Simulation;
use crate::trial_run::{play_log, End, RuleBreach, TrialRules};

/// The highest rate, per wall second, of the browser's frame report that a submission
/// carries beside its record (ticks and frames per second): a screen may draw at 240 Hz and
/// ticks run at 60 per second plus a frame's slack, so anything above is a clock gone wrong.
/// The client caps what it measures at this, and the server refuses more.
pub const MAX_REPORTED_RATE: f64 = 1000.0;

pub use crate::outcome::{EndReason, Outcome};

/// One trial as the client reports it. The input log starts at the first input (the
/// simulation does not run during the overview) and has one entry per simulated tick.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrialRecord {
    pub game: String,
    /// Variant of the game; absent means the game's default.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub variant: Option<String>,
    pub parameter: ParameterValue,
    pub seed: u64,
    pub input: InputLog,
    pub outcome: Outcome,
    /// Ticks from the first input to the win (or to abandoning).
    pub completion_ticks: u32,
    /// Why an abandoned trial ended (absent for wins, for the controller's trials and in
    /// records from before end reasons, which are accepted as they were).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_reason: Option<EndReason>,
}

/// Why a record is not acceptable as it stands.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RecordError {
    UnknownGame(String),
    Game(GameError),
    SeedTooLarge(u64),
    EmptyRun {
        index: usize,
    },
    InvalidKeys {
        index: usize,
        keys: u8,
    },
    PointerOutsideField {
        index: usize,
        x: u16,
        y: u16,
    },
    ForceTooLarge {
        index: usize,
        x: i32,
        y: i32,
    },
    TooLong {
        ticks: u64,
        max: u32,
    },
    CompletionTooLong {
        ticks: u32,
        max: u32,
    },
    /// A won record gives a reason for abandoning.
    EndReasonOfAWin(EndReason),
}

impl fmt::Display for RecordError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::UnknownGame(g) => write!(f, "unknown game {g:?}"),
            Self::Game(e) => e.fmt(f),
            Self::SeedTooLarge(s) => write!(f, "seed {s} is larger than the largest seed {MAX_SEED}"),
            Self::EmptyRun { index } => write!(f, "input run {index} has n = 0; every run covers at least one tick"),
            Self::InvalidKeys { index, keys } => write!(
                f,
                "input run {index} has key bits {keys}; only bits 0-3 (left, right, up, down) exist"
            ),
            Self::PointerOutsideField { index, x, y } => write!(
                f,
                "input run {index} holds the pointer at [{x}, {y}]; coordinates are hundredths of a world unit in 0..=2000"
            ),
            Self::ForceTooLarge { index, x, y } => write!(
                f,
                "input run {index} gives the control vector [{x}, {y}]; components are ten-thousandths of full force in -{max}..={max}",
                max = crate::input::Force::MAX
            ),
            Self::TooLong { ticks, max } => write!(
                f,
                "input log covers {ticks} ticks, more than this game's limit of {max}"
            ),
            Self::CompletionTooLong { ticks, max } => {
                write!(f, "completion_ticks {ticks} is more than this game's limit of {max}")
            }
            Self::EndReasonOfAWin(r) => write!(
                f,
                "a won trial has no end_reason (got {:?}); only an abandoned one says why it ended",
                r.as_str()
            ),
        }
    }
}

impl std::error::Error for RecordError {}

impl From<GameError> for RecordError {
    fn from(e: GameError) -> Self {
        Self::Game(e)
    }
}

impl TrialRecord {
    /// Checks everything that can be checked without simulating: the game and variant exist,
    /// the parameter is in the domain, the seed is in range, and the log is well formed and
    /// no longer than the game allows. Returns the record as checked, with its game.
    pub fn validate(&self) -> Result<CheckedRecord<'_>, RecordError> {
        let game = games::find(&self.game).ok_or_else(|| RecordError::UnknownGame(self.game.clone()))?;
        self.validate_for(game)
    }

    /// [`Self::validate`] against a given definition of the record's game (the version the
    /// trial was assigned under, which may no longer be the registered one).
    pub fn validate_for<'a>(&'a self, game: &'a GameDefinition) -> Result<CheckedRecord<'a>, RecordError> {
        if game.name != self.game {
            return Err(RecordError::UnknownGame(self.game.clone()));
        }
        let variant = game.variant(self.variant.as_deref())?;
        game.check_parameter(&self.parameter)?;
        if self.seed > MAX_SEED {
            return Err(RecordError::SeedTooLarge(self.seed));
        }
        for (index, run) in self.input.runs().iter().enumerate() {
            if run.n == 0 {
                return Err(RecordError::EmptyRun { index });
            }
            if !run.k.is_valid() {
                return Err(RecordError::InvalidKeys { index, keys: run.k.0 });
            }
            if let Some(p) = run.p.filter(|p| !p.is_valid()) {
                return Err(RecordError::PointerOutsideField { index, x: p.0, y: p.1 });
            }
            if let Some(u) = run.u.filter(|u| !u.is_valid()) {
                return Err(RecordError::ForceTooLarge { index, x: u.0, y: u.1 });
            }
        }
        let ticks = self.input.ticks();
        if ticks > u64::from(game.max_ticks) {
            return Err(RecordError::TooLong {
                ticks,
                max: game.max_ticks,
            });
        }
        if self.completion_ticks > game.max_ticks {
            return Err(RecordError::CompletionTooLong {
                ticks: self.completion_ticks,
                max: game.max_ticks,
            });
        }
        if let (Outcome::Won, Some(reason)) = (self.outcome, self.end_reason) {
            return Err(RecordError::EndReasonOfAWin(reason));
        }
        Ok(CheckedRecord {
            record: self,
            game,
            variant,
        })
    }
}

impl TrialRecord {
    /// What a page would submit of `run`, a trial of `game` at `parameter` (under
    /// `variant`) from `seed` played by a program (the Python and Node libraries): won,
    /// abandoned at the time limit, or, while it still runs, abandoned because its player
    /// left (the one end a replay believes at any tick the log does not contradict).
    pub fn of_run(
        game: &GameDefinition,
        variant: Option<&str>,
        parameter: &ParameterValue,
        seed: u64,
        run: &crate::trial_run::TrialRun,
    ) -> Self {
        let (outcome, end_reason) = match run.end() {
            Some(End::Won) => (Outcome::Won, None),
            Some(End::TimeLimit) => (Outcome::Abandoned, Some(EndReason::TimeLimit)),
            Some(End::Inactivity) => (Outcome::Abandoned, Some(EndReason::Idle)),
            Some(End::Stopped) => (Outcome::Abandoned, None),
            Some(End::Left) | None => (Outcome::Abandoned, Some(EndReason::Left)),
        };
        Self {
            game: game.name.to_owned(),
            variant: variant.map(str::to_owned),
            parameter: parameter.clone(),
            seed,
            input: run.log().clone(),
            outcome,
            completion_ticks: run.tick(),
            end_reason,
        }
    }
}

/// A record that passed [`TrialRecord::validate`] against `game`: only validation makes
/// one, so whatever takes it (the store's row, the replay) knows the record is well formed
/// without checking again, and has its game and resolved variant at hand.
#[derive(Clone, Copy)]
pub struct CheckedRecord<'a> {
    record: &'a TrialRecord,
    game: &'a GameDefinition,
    variant: &'static str,
}

impl<'a> CheckedRecord<'a> {
    pub fn record(&self) -> &'a TrialRecord {
        self.record
    }

    /// The definition it was checked against.
    pub fn game(&self) -> &'a GameDefinition {
        self.game
    }

    /// Its variant by name (the game's default when the record names none).
    pub fn variant(&self) -> &'static str {
        self.variant
    }
}

impl fmt::Debug for CheckedRecord<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("CheckedRecord")
            .field("record", self.record)
            .field("game", &self.game.name)
            .field("variant", &self.variant)
            .finish()
    }
}

/// What replaying a record produced.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ReplayResult {
    pub outcome: Outcome,
    /// Ticks simulated: up to and including the winning tick, or the whole log.
    pub ticks: u32,
    /// [`Simulation::state_hash`] after the last simulated tick.
    pub final_hash: u64,
}

/// Re-runs a record from its seed and input log, under no rules but the win test: the
/// replay stops at the first tick on which it holds, and input after it is ignored (the
/// determinism fixtures' replay; verification replays under the player's rules,
/// [`crate::verify`]).
pub fn replay(record: &TrialRecord) -> Result<ReplayResult, RecordError> {
    replay_checked(&record.validate()?)
}

/// [`replay`] of a record already checked (against a definition that need not be
/// registered: a file experiment the Python and Node libraries loaded).
pub fn replay_checked(checked: &CheckedRecord<'_>) -> Result<ReplayResult, RecordError> {
    let record = checked.record();
    let sim = Simulation::for_trial(checked.game(), &record.parameter, Some(checked.variant()), record.seed)?;
    let (run, end) = play_log(sim, TrialRules::win_test_only(), &record.input);
    let won = matches!(end, Ok(End::Won) | Err(RuleBreach::GoesOnAfter { end: End::Won, .. }));
    Ok(ReplayResult {
        outcome: if won { Outcome::Won } else { Outcome::Abandoned },
        ticks: run.tick(),
        final_hash: run.sim().state_hash(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::{InputRun, Keys};

    fn record(runs: Vec<InputRun>) -> TrialRecord {
        TrialRecord {
            game: "varying-number".into(),
            variant: None,
            parameter: ParameterValue::Integer(100),
            seed: 9,
            input: InputLog::from_runs(runs),
            outcome: Outcome::Abandoned,
            completion_ticks: 10,
            end_reason: None,
        }
    }

    #[test]
    fn json_round_trip_and_shape() {
        let r = record(vec![InputRun::keys(10, 2)]);
        let json = serde_json::to_string(&r).unwrap();
        assert_eq!(
            json,
            r#"{"game":"varying-number","parameter":100,"seed":9,"input":[{"n":10,"k":2}],"outcome":"abandoned","completion_ticks":10}"#
        );
        assert_eq!(serde_json::from_str::<TrialRecord>(&json).unwrap(), r);
    }

    #[test]
    fn unknown_fields_are_rejected() {
        let json = r#"{"game":"varying-number","parameter":100,"seed":9,"input":[],"outcome":"won","completion_ticks":1,"time":3}"#;
        assert!(serde_json::from_str::<TrialRecord>(json).is_err());
    }

    #[test]
    fn validation_names_what_is_wrong() {
        let mut r = record(vec![]);
        r.game = "chess".into();
        assert_eq!(r.validate().unwrap_err(), RecordError::UnknownGame("chess".into()));

        let mut r = record(vec![]);
        r.parameter = ParameterValue::Integer(501);
        assert!(r.validate().unwrap_err().to_string().contains("outside the domain"));

        let mut r = record(vec![]);
        r.parameter = ParameterValue::Choice("mean".into());
        assert!(matches!(r.validate(), Err(RecordError::Game(_))));

        let mut r = record(vec![]);
        r.variant = Some("turbo".into());
        assert!(r.validate().unwrap_err().to_string().contains("no variant"));

        let mut r = record(vec![]);
        r.seed = MAX_SEED + 1;
        assert_eq!(r.validate().unwrap_err(), RecordError::SeedTooLarge(MAX_SEED + 1));

        assert_eq!(
            record(vec![InputRun::keys(0, 1)]).validate().unwrap_err(),
            RecordError::EmptyRun { index: 0 }
        );
        assert!(matches!(
            record(vec![InputRun::keys(3, 16)]).validate(),
            Err(RecordError::InvalidKeys { .. })
        ));
        let held_off_field = InputRun {
            n: 3,
            k: Keys::none(),
            p: Some(crate::input::Pointer(2000, 2001)),
            u: None,
        };
        assert_eq!(
            record(vec![InputRun::keys(1, 0), held_off_field])
                .validate()
                .unwrap_err(),
            RecordError::PointerOutsideField {
                index: 1,
                x: 2000,
                y: 2001
            }
        );
        assert!(matches!(
            record(vec![InputRun::keys(u32::MAX, 1), InputRun::keys(u32::MAX, 2)]).validate(),
            Err(RecordError::TooLong { .. })
        ));

        let mut r = record(vec![]);
        r.completion_ticks = u32::MAX;
        assert!(matches!(r.validate(), Err(RecordError::CompletionTooLong { .. })));
        assert!(record(vec![InputRun::keys(5, 1)]).validate().is_ok());
    }

    #[test]
    fn replay_stops_at_the_log_end_when_not_won() {
        let r = record(vec![InputRun::keys(30, Keys::RIGHT), InputRun::keys(20, 0)]);
        let result = replay(&r).unwrap();
        assert_eq!(result.outcome, Outcome::Abandoned);
        assert_eq!(result.ticks, 50);
        assert_eq!(replay(&r).unwrap(), result, "replay is repeatable");
    }

    #[test]
    fn different_seeds_or_inputs_give_different_hashes() {
        let a = record(vec![InputRun::keys(30, Keys::RIGHT)]);
        let mut b = a.clone();
        b.input = InputLog::from_runs(vec![InputRun::keys(30, Keys::UP)]);
        assert_ne!(replay(&a).unwrap().final_hash, replay(&b).unwrap().final_hash);
    }
}
