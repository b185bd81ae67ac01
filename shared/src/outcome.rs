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
