//! What the replay page (`/trials/{id}/replay`) and the browser client share: the trial the
//! server hands the page ([`ReplayView`], a JSON data block), and the page's buttons,
//! speeds and overlays, each with one name written here (as `watch_protocol` does for
//! `/watch`).

use serde::{Deserialize, Serialize};

use crate::record::TrialRecord;
use crate::trial_protocol::TrialStatus;

/// One stored trial, as much as its replay needs and its page says.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReplayView {
    pub id: String,
    /// As stored: its outcome and completion ticks are the claim the replay is held to.
    pub record: TrialRecord,
    /// The automatic controller's preset for its trials (the rules it is replayed by:
    /// `verify::PlayedBy::of_controller`); `None` for a person's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<String>,
    pub status: TrialStatus,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rejection_reason: Option<String>,
    /// The server's replay's hash of the final state (`hash::format_hash`), once verified.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub final_hash: Option<String>,
}

/// Playback speeds, in simulated seconds per second: ¼× to 16×.
pub const SPEEDS: [f64; 7] = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0];

/// How a speed is written in the page's speed menu and the address (`0.25`, `1`, `16`).
pub fn speed_name(speed: f64) -> String {
    if speed.fract() == 0.0 {
        format!("{speed:.0}")
    } else {
        format!("{speed}")
    }
}

/// A speed by its name, if it is one of [`SPEEDS`].
pub fn speed_from_name(name: &str) -> Option<f64> {
    SPEEDS.into_iter().find(|s| speed_name(*s) == name)
}

/// What a button or key of the replay page does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ReplayAction {
    /// Play or pause.
    Play,
    /// One tick back, paused.
    StepBack,
    /// One tick on, paused.
    Step,
    /// Back to the start, paused.
    Start,
}

impl ReplayAction {
    pub const ALL: [ReplayAction; 4] = [
        ReplayAction::Start,
        ReplayAction::StepBack,
        ReplayAction::Play,
        ReplayAction::Step,
    ];

    /// The name in `data-replay`.
    pub fn name(self) -> &'static str {
        match self {
            ReplayAction::Play => "play",
            ReplayAction::StepBack => "step-back",
            ReplayAction::Step => "step",
            ReplayAction::Start => "start",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|a| a.name() == name)
    }
}

/// What the replay page can draw over the field, each a checkbox.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ReplayOverlay {
    /// The swarm mean's path so far.
    MeanPath,
    /// The object's path so far.
    ObjectPath,
    /// The covariance ellipse around the mean (in every view).
    Ellipse,
    /// The input of the tick: the keys held on an arrow cross, or the pointer.
    Input,
    /// The phase: the overview before the first tick, the idle pauses, the end.
    Phases,
    /// The automatic controller on the same level and seed, as a ghost swarm (where it
    /// drives the game).
    Race,
}

impl ReplayOverlay {
    pub const ALL: [ReplayOverlay; 6] = [
        ReplayOverlay::MeanPath,
        ReplayOverlay::ObjectPath,
        ReplayOverlay::Ellipse,
        ReplayOverlay::Input,
        ReplayOverlay::Phases,
        ReplayOverlay::Race,
    ];

    /// The name in `data-replay-overlay`.
    pub fn name(self) -> &'static str {
        match self {
            ReplayOverlay::MeanPath => "mean-path",
            ReplayOverlay::ObjectPath => "object-path",
            ReplayOverlay::Ellipse => "ellipse",
            ReplayOverlay::Input => "input",
            ReplayOverlay::Phases => "phases",
            ReplayOverlay::Race => "race",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|o| o.name() == name)
    }

    /// What its checkbox says.
    pub fn label(self) -> &'static str {
        match self {
            ReplayOverlay::MeanPath => "Swarm mean's path",
            ReplayOverlay::ObjectPath => "Object's path",
            ReplayOverlay::Ellipse => "Covariance ellipse",
            ReplayOverlay::Input => "Input (keys or pointer)",
            ReplayOverlay::Phases => "Phases (overview, pause, end)",
            ReplayOverlay::Race => "Race the automatic controller (ghost swarm)",
        }
    }

    /// Whether it is on when the page opens: everything but the race, which runs the
    /// controller's trial first.
    pub fn on_at_first(self) -> bool {
        self != ReplayOverlay::Race
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_reads_back() {
        for a in ReplayAction::ALL {
            assert_eq!(ReplayAction::from_name(a.name()), Some(a));
        }
        for o in ReplayOverlay::ALL {
            assert_eq!(ReplayOverlay::from_name(o.name()), Some(o));
        }
        let names: Vec<String> = SPEEDS.into_iter().map(speed_name).collect();
        assert_eq!(names, ["0.25", "0.5", "1", "2", "4", "8", "16"]);
        assert_eq!(speed_from_name("0.25"), Some(0.25));
        assert_eq!(speed_from_name("3"), None);
    }
}
