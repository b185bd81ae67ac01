//! The lab's runs as `/watch` offers them: one name per law (its `world=` value), the
//! setup it watches and the words the page shows. The schedules are the demos' as meant
//! (10 s and 20 s half-periods in simulated time), long enough to see several cycles.

use super::setup::{LabSetup, MEAN_HALF_PERIOD_INTENDED, VARIANCE_HALF_PERIOD_INTENDED};
use crate::controller::pd::PdGains;

/// A watchable lab run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LabScene {
    Mean,
    Variance,
    HybridCoded,
    HybridDemo,
    HybridPaper,
}

/// Ticks a watched run lasts: five minutes of simulated time, then it stops.
const WATCH_TICKS: u32 = 5 * 60 * 60;

impl LabScene {
    pub const ALL: [Self; 5] = [
        Self::Mean,
        Self::Variance,
        Self::HybridCoded,
        Self::HybridDemo,
        Self::HybridPaper,
    ];

    /// The `world=` value on `/watch`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Mean => "lab-mean",
            Self::Variance => "lab-variance",
            Self::HybridCoded => "lab-hybrid-coded",
            Self::HybridDemo => "lab-hybrid-demo",
            Self::HybridPaper => "lab-hybrid-paper",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// What the page calls it.
    pub fn title(self) -> &'static str {
        match self {
            Self::Mean => "Lab: mean control (PD, Kp 4, Kd 1)",
            Self::Variance => "Lab: variance control (as coded)",
            Self::HybridCoded => "Lab: hybrid, as the figure's code ran it",
            Self::HybridDemo => "Lab: hybrid, 200 robots, thresholds 1.91 / 0.663",
            Self::HybridPaper => "Lab: hybrid, Alg. 1 with the paper's thresholds",
        }
    }

    /// One sentence on what to watch for.
    pub fn about(self) -> &'static str {
        match self {
            Self::Mean => {
                "The swarm's mean is steered to a goal that jumps between (5, 5) and (10, 10) every 10 s; \
                 the PD law uses only the mean and the mean velocity."
            }
            Self::Variance => {
                "The reference variance alternates between 0.5 and 1.5 every 20 s: the swarm is pressed against \
                 the left wall to shrink and let off it to spread, by noise alone."
            }
            Self::HybridCoded => {
                "The mean tracks x = 7.5 and 12.5 until σx² passes 4; then the swarm is driven at the left wall \
                 until σx² is under 2, one flag on x only."
            }
            Self::HybridDemo => {
                "200 smaller robots with the demos' thresholds: one flag for both axes, set when either variance \
                 passes 1.91 and cleared when both are under 0.663; the gathering goal is the top-left corner."
            }
            Self::HybridPaper => {
                "Alg. 1 as the paper writes it: a flag per axis, thresholds from the paper's rule for 100 robots \
                 of radius 0.2 (σ²max 5.2, σ²min 2.7), the walls one radius off the top-left corner."
            }
        }
    }

    /// The run under noise `w` (`None`: the demo's own).
    pub fn setup(self, w: Option<f32>) -> LabSetup {
        let setup = match self {
            Self::Mean => LabSetup::mean(PdGains::MEAN_DEMO, MEAN_HALF_PERIOD_INTENDED, 1),
            Self::Variance => LabSetup::variance(1.0, VARIANCE_HALF_PERIOD_INTENDED, 1),
            Self::HybridCoded => LabSetup::hybrid_coded(MEAN_HALF_PERIOD_INTENDED, 0),
            Self::HybridDemo => LabSetup::hybrid_demo(MEAN_HALF_PERIOD_INTENDED, 0),
            Self::HybridPaper => LabSetup::hybrid_paper(MEAN_HALF_PERIOD_INTENDED, 0),
        };
        let setup = LabSetup {
            ticks: WATCH_TICKS,
            ..setup
        };
        match w {
            Some(w) => setup.with_noise(w),
            None => setup,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_are_distinct_from_the_games() {
        for s in LabScene::ALL {
            assert_eq!(LabScene::from_name(s.name()), Some(s));
            assert!(s.name().starts_with("lab-"));
            assert!(crate::games::find(s.name()).is_none(), "{} is a game's name", s.name());
        }
        assert_eq!(LabScene::from_name("lab"), None);
    }

    #[test]
    fn a_watched_run_lasts_five_minutes_under_the_noise_asked_for() {
        let s = LabScene::Variance.setup(Some(5.0));
        assert_eq!((s.ticks, s.noise_w), (18_000, 5.0));
        assert_eq!(LabScene::Mean.setup(None).noise_w, 1.0);
    }
}
