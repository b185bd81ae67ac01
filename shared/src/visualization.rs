//! The four ways a swarm can be shown (docs/original.md P3). The physics is the same in every mode;
//! only what the player sees of the robots changes.

use std::fmt;

/// What the player sees of the swarm.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Visualization {
    /// Every robot.
    #[default]
    FullState,
    /// The convex hull of the robot centres, no robots.
    ConvexHull,
    /// One marker at the swarm's mean.
    Mean,
    /// The mean and the covariance ellipse (see `swarm_stats::ELLIPSE_SIGMA_SCALE`).
    MeanVariance,
}

impl Visualization {
    /// Every mode, in the order of the original's buttons.
    pub const ALL: [Visualization; 4] = [Self::FullState, Self::ConvexHull, Self::MeanVariance, Self::Mean];
    /// Their names, as parameter values and in the data.
    pub const NAMES: [&'static str; 4] = ["full-state", "convex-hull", "mean-variance", "mean"];

    pub fn name(self) -> &'static str {
        match self {
            Self::FullState => "full-state",
            Self::ConvexHull => "convex-hull",
            Self::Mean => "mean",
            Self::MeanVariance => "mean-variance",
        }
    }

    /// The mode with this name (the original's `mean & variance` is accepted too, for
    /// imported data).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "mean & variance" => Some(Self::MeanVariance),
            _ => Self::ALL.into_iter().find(|v| v.name() == name),
        }
    }

    /// How players read it: "mean + variance".
    pub fn label(self) -> &'static str {
        match self {
            Self::FullState => "full state",
            Self::ConvexHull => "convex hull",
            Self::Mean => "mean",
            Self::MeanVariance => "mean + variance",
        }
    }
}

impl fmt::Display for Visualization {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_match_the_list() {
        for (v, name) in Visualization::ALL.into_iter().zip(Visualization::NAMES) {
            assert_eq!(v.name(), name);
            assert_eq!(Visualization::from_name(name), Some(v));
        }
        assert_eq!(
            Visualization::from_name("mean & variance"),
            Some(Visualization::MeanVariance)
        );
        assert_eq!(Visualization::from_name("median"), None);
    }
}
