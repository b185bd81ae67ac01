//! How a trial ended, as a record states it and a replay finds it. Its own module so the
//! trial stepper (`trial_run.rs`) and the records it produces (`record.rs`) both name it
//! without importing each other.

use serde::{Deserialize, Serialize};

/// How a trial ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    /// The win test held.
    Won,
    /// The player stopped (inactivity, leaving, or the game's length limit) before winning.
    Abandoned,
}

impl Outcome {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Won => "won",
            Self::Abandoned => "abandoned",
        }
    }

    /// The outcome [`Outcome::as_str`] names.
    pub fn from_name(name: &str) -> Option<Self> {
        [Self::Won, Self::Abandoned].into_iter().find(|o| o.as_str() == name)
    }
}

/// Why a person's trial ended abandoned, as its record states it (absent in records from
/// before end reasons, which are still accepted). `TimeLimit` and `Idle` are the rules' own
/// ends and a replay confirms them; `Left` (the page went away while the trial ran) is the
/// browser's word, which a replay can only check for not contradicting the log.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EndReason {
    /// The game's length limit passed.
    TimeLimit,
    /// The idle pause opened and nobody came back.
    Idle,
    /// The page was closed, reloaded or navigated away from while the trial ran.
    Left,
}

impl EndReason {
    pub const ALL: [EndReason; 3] = [EndReason::TimeLimit, EndReason::Idle, EndReason::Left];

    pub fn as_str(self) -> &'static str {
        match self {
            Self::TimeLimit => "time-limit",
            Self::Idle => "idle",
            Self::Left => "left",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.as_str() == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn end_reasons_are_named_as_stored_and_sent() {
        for r in EndReason::ALL {
            assert_eq!(EndReason::from_name(r.as_str()), Some(r));
            assert_eq!(serde_json::to_string(&r).unwrap(), format!("\"{}\"", r.as_str()));
        }
    }
}
