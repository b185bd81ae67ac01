//! The hybrid controller's mode switch (paper Alg. 1, docs/original.md C3.4) and the choice of the
//! corner the swarm is packed against in variance mode (C3.5).
//!
//! As coded there is one flag for both axes: enter variance mode when σx² > σ²max **or**
//! σy² > σ²max, leave it when σx² < σ²min **and** σy² < σ²min; both comparisons are strict,
//! so a variance exactly at a threshold changes nothing. Alg. 1 keeps a flag per axis
//! ([`PerAxis`]); no table variant ran that.

use crate::Vec2;

/// How σ²max and σ²min follow from the robot count n (n_reg with outlier rejection), the
/// robot radius r and the noise W.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ThresholdRule {
    /// The table variants (C3.4): σ²max = c_max·n·r, σ²min = c_min·n·r.
    LinearInN { c_max: f32, c_min: f32 },
    /// Later files (C3.4; HEAD Complete and Polished): c_max = slope·W + intercept,
    /// c_min = c_max − gap, then linear in n as above.
    NoiseLinear { slope: f32, intercept: f32, gap: f32 },
    /// Constant thresholds: the demos and games (1.91 / 0.663, C4.1) and the IROS file (C2.9).
    Fixed { max: f32, min: f32 },
    /// The paper's eq. sigMaxMin, coded nowhere (C0.4): σ²min = 2.5r + 0.55nr²,
    /// σ²max = 15r + 0.55nr², plus 0.003W and 0.006W when `with_noise` (paper §VI).
    Paper { with_noise: bool },
}

/// The two thresholds of one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    pub max: f32,
    pub min: f32,
}

impl ThresholdRule {
    /// The band for `n` counted robots of radius `r` under noise `w`.
    pub fn band(self, n: usize, r: f32, w: f32) -> Band {
        let nr = n as f32 * r;
        match self {
            Self::LinearInN { c_max, c_min } => Band {
                max: c_max * nr,
                min: c_min * nr,
            },
            Self::NoiseLinear { slope, intercept, gap } => {
                let c_max = slope * w + intercept;
                Self::LinearInN {
                    c_max,
                    c_min: c_max - gap,
                }
                .band(n, r, w)
            }
            Self::Fixed { max, min } => Band { max, min },
            Self::Paper { with_noise } => {
                let optimal = 0.55 * nr * r;
                let (dmax, dmin) = if with_noise { (0.006 * w, 0.003 * w) } else { (0.0, 0.0) };
                Band {
                    max: 15.0 * r + optimal + dmax,
                    min: 2.5 * r + optimal + dmin,
                }
            }
        }
    }
}

impl Band {
    /// The stuck override of C3.4: while the stuck flag is set, the swarm is within 4 m of the
    /// object and no re-gather runs, σ²min drops to `min` (0.1), so variance mode persists
    /// until the stuck timer clears it. The caller decides when it applies.
    pub fn with_min(self, min: f32) -> Band {
        Band { min, ..self }
    }
}

/// What the swarm is steered by.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Mean control: push the object (C3.6).
    Push,
    /// Variance control: pack the swarm against a corner (C3.5). The code's `flagVar`.
    Variance,
}

/// One hysteresis flag on one pair of variances: the rule of Alg. 1 for one axis, and the
/// code's combined rule for both.
fn next(mode: Mode, above_max: bool, below_min: bool) -> Mode {
    match mode {
        Mode::Push if above_max => Mode::Variance,
        Mode::Variance if below_min => Mode::Push,
        m => m,
    }
}

/// The combined switch of the code (C3.4). Starts in push mode.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Hysteresis {
    variance: bool,
}

impl Hysteresis {
    pub fn mode(self) -> Mode {
        if self.variance {
            Mode::Variance
        } else {
            Mode::Push
        }
    }

    /// Sets the mode outright: the stuck timer does this every 5 s (C3.9), before the switch.
    pub fn set(&mut self, mode: Mode) {
        self.variance = mode == Mode::Variance;
    }

    /// One tick of the switch on the counted robots' variances; returns the new mode.
    pub fn update(&mut self, var_x: f32, var_y: f32, band: Band) -> Mode {
        let mode = next(
            self.mode(),
            var_x > band.max || var_y > band.max,
            var_x < band.min && var_y < band.min,
        );
        self.set(mode);
        mode
    }
}

/// Alg. 1 of the paper: separate flags for x and y (the goal's x comes from the corner while
/// x is in variance mode, and likewise y). For the open-box demos; not what the table ran.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PerAxis {
    pub x: Mode,
    pub y: Mode,
}

impl Default for PerAxis {
    fn default() -> Self {
        Self {
            x: Mode::Push,
            y: Mode::Push,
        }
    }
}

impl PerAxis {
    pub fn update(&mut self, var_x: f32, var_y: f32, band: Band) -> Self {
        self.x = next(self.x, var_x > band.max, var_x < band.min);
        self.y = next(self.y, var_y > band.max, var_y < band.min);
        *self
    }
}

/// Index of the corner nearest to `from` by `distance`; the first on ties, as the code's
/// strict `<` scan. `None` only for an empty list.
pub fn nearest_corner(corners: &[Vec2], from: Vec2, distance: impl Fn(Vec2, Vec2) -> f32) -> Option<usize> {
    let mut best: Option<(usize, f32)> = None;
    for (k, c) in corners.iter().enumerate() {
        let d = distance(from, *c);
        if best.is_none_or(|(_, b)| d < b) {
            best = Some((k, d));
        }
    }
    best.map(|(k, _)| k)
}

/// Euclidean distance, the code's.
pub fn euclidean(a: Vec2, b: Vec2) -> f32 {
    libm::sqrtf((a - b).length_squared())
}

/// How the corner index follows from the corner nearest to the object (C3.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CornerStep {
    /// Not stuck, no region table (BaseOnly, FlowAroundOnly): k, but 0 becomes 1.
    Nearest,
    /// Stuck, every variant but FlowAroundOnly: the previous corner k − 1, but 0 becomes 1.
    Previous,
    /// Stuck in FlowAroundOnly: 0 → 1 first, then − 1, so 0 and 1 both give 0.
    PreviousAfterZeroToOne,
}

impl CornerStep {
    /// The corner index for nearest corner `k`.
    pub fn apply(self, k: usize) -> usize {
        match (self, k) {
            (Self::Nearest | Self::Previous, 0) => 1,
            (Self::Nearest, k) => k,
            (Self::Previous, k) => k - 1,
            (Self::PreviousAfterZeroToOne, k) => k.max(1) - 1,
        }
    }
}

/// An outlier-rejection region (C3.8): a main corridor 0..=2 or a transfer column 0..=1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Region {
    Main(u8),
    Transfer(u8),
}

/// The region table of the OR variants when not stuck (`findRegionBasedVar`, C3.5), from the
/// object's region and the region holding most robots. `None` for pairs the code's table
/// does not list (non-adjacent regions); the caller keeps its previous corner.
pub fn region_table_corner(object: Region, most_robots: Region) -> Option<usize> {
    use Region::{Main, Transfer};
    match (object, most_robots) {
        (Main(0), _) => Some(0),
        (Main(1), Transfer(1)) => Some(3),
        (Main(1), _) => Some(2),
        (Main(2), _) => Some(4),
        (Transfer(0), Transfer(0) | Main(1)) => Some(2),
        (Transfer(0), Main(0)) => Some(1),
        (Transfer(1), Transfer(1) | Main(2)) => Some(4),
        (Transfer(1), Main(1)) => Some(3),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_constants_give_the_spec_thresholds() {
        let band = |c_max, c_min| ThresholdRule::LinearInN { c_max, c_min }.band(100, 0.15, 5.0);
        let close = |b: Band, max: f32, min: f32| (b.max - max).abs() < 1e-4 && (b.min - min).abs() < 1e-4;
        assert!(close(band(0.9, 0.5), 13.5, 7.5));
        assert!(close(band(0.55, 0.3), 8.25, 4.5));
        assert!(close(band(0.6, 0.3), 9.0, 4.5));
        assert!(close(band(0.7, 0.6), 10.5, 9.0));
        let paper = ThresholdRule::Paper { with_noise: false }.band(100, 0.15, 5.0);
        assert!(close(paper, 3.4875, 1.6125), "{paper:?}");
        let later = ThresholdRule::NoiseLinear {
            slope: 0.006,
            intercept: 0.45,
            gap: 0.3,
        };
        assert!(close(later.band(100, 0.15, 50.0), 11.25, 6.75));
        let fixed = ThresholdRule::Fixed { max: 1.91, min: 0.663 };
        assert_eq!(fixed.band(7, 1.0, 9.0), Band { max: 1.91, min: 0.663 });
    }

    #[test]
    fn a_sweep_up_and_down_switches_exactly_past_the_thresholds() {
        let band = Band { max: 13.5, min: 7.5 };
        let sweep = |h: &mut Hysteresis, v: f32| h.update(v, 0.0, band);
        let mut h = Hysteresis::default();
        // Up: push all the way to σ²max inclusive, variance from the next float above it.
        for v in [0.0, 7.0, 7.5, 10.0, 13.0, 13.5] {
            assert_eq!(sweep(&mut h, v), Mode::Push, "at {v}");
        }
        assert_eq!(sweep(&mut h, f32::from_bits(13.5f32.to_bits() + 1)), Mode::Variance);
        // Down through the band: variance down to σ²min inclusive, push just below.
        for v in [13.5, 10.0, 7.6, 7.5] {
            assert_eq!(sweep(&mut h, v), Mode::Variance, "at {v}");
        }
        assert_eq!(sweep(&mut h, f32::from_bits(7.5f32.to_bits() - 1)), Mode::Push);
        // Back up into the band: push again until σ²max is exceeded.
        assert_eq!(sweep(&mut h, 13.5), Mode::Push);

        // A slow triangle sweep 0 → 16 → 0 → 16 in steps of 0.25: exactly one switch on the
        // way up (at the first value above 13.5) and one on the way down (first below 7.5).
        let mut h = Hysteresis::default();
        let up: Vec<f32> = (0..=64).map(|i| i as f32 * 0.25).collect();
        let down: Vec<f32> = up.iter().rev().copied().collect();
        let mut switches = Vec::new();
        let mut mode = h.mode();
        for v in up.iter().chain(&down).chain(&up) {
            let m = sweep(&mut h, *v);
            if m != mode {
                switches.push((*v, m));
                mode = m;
            }
        }
        assert_eq!(
            switches,
            [(13.75, Mode::Variance), (7.25, Mode::Push), (13.75, Mode::Variance)]
        );
    }

    #[test]
    fn the_combined_flag_enters_on_either_axis_and_leaves_on_both() {
        let band = Band { max: 2.0, min: 1.0 };
        let mut h = Hysteresis::default();
        assert_eq!(h.update(0.5, 2.1, band), Mode::Variance, "y alone enters");
        assert_eq!(h.update(0.5, 1.5, band), Mode::Variance, "y still in the band");
        assert_eq!(h.update(0.5, 0.9, band), Mode::Push, "both below σ²min");
        h.set(Mode::Variance);
        assert_eq!(h.update(0.5, 0.5, band.with_min(0.1)), Mode::Variance, "stuck override");
        let mut axes = PerAxis::default();
        let a = axes.update(0.5, 2.1, band);
        assert_eq!((a.x, a.y), (Mode::Push, Mode::Variance), "Alg. 1: one flag per axis");
        let a = axes.update(2.5, 1.5, band);
        assert_eq!((a.x, a.y), (Mode::Variance, Mode::Variance));
        let a = axes.update(1.5, 0.5, band);
        assert_eq!((a.x, a.y), (Mode::Variance, Mode::Push));
    }

    #[test]
    fn corners_from_the_object_position() {
        let at = |x, y| {
            nearest_corner(
                &crate::controller::layout::MazeLayout::JOURNAL.corners,
                Vec2::new(x, y),
                euclidean,
            )
            .unwrap()
        };
        // The object's start (7, 15.5) is nearer to (1, 13) (6.50) than to (1, 19) (6.95):
        // derived, the nearest-corner rule starts with k = 3, across the lower wall.
        assert_eq!(at(7.0, 15.5), 3);
        assert_eq!(at(2.0, 18.0), 0);
        assert_eq!(at(17.0, 9.0), 2);
        assert_eq!(at(3.0, 11.0), 3);
        // (10, 10) is exactly √90 from (19, 7) and from (1, 13): the first, k = 2, wins.
        assert_eq!(at(10.0, 10.0), 2);
        assert_eq!(CornerStep::Nearest.apply(0), 1);
        assert_eq!(CornerStep::Nearest.apply(3), 3);
        assert_eq!(CornerStep::Previous.apply(0), 1);
        assert_eq!(CornerStep::Previous.apply(3), 2);
        assert_eq!(CornerStep::PreviousAfterZeroToOne.apply(0), 0);
        assert_eq!(CornerStep::PreviousAfterZeroToOne.apply(1), 0);
        assert_eq!(CornerStep::PreviousAfterZeroToOne.apply(4), 3);
        // A custom distance, |Δx| only: corners 0, 3 and 4 tie at 1 from (2, 1); 0 wins.
        let by_x = |a: Vec2, b: Vec2| (a.x - b.x).abs();
        assert_eq!(
            nearest_corner(
                &crate::controller::layout::MazeLayout::JOURNAL.corners,
                Vec2::new(2.0, 1.0),
                by_x
            ),
            Some(0)
        );
        assert_eq!(nearest_corner(&[], Vec2::ZERO, euclidean), None);
    }

    #[test]
    fn the_region_table() {
        use Region::{Main, Transfer};
        assert_eq!(region_table_corner(Main(0), Transfer(0)), Some(0));
        assert_eq!(region_table_corner(Main(1), Main(1)), Some(2));
        assert_eq!(region_table_corner(Main(1), Transfer(1)), Some(3));
        assert_eq!(region_table_corner(Main(2), Main(2)), Some(4));
        assert_eq!(region_table_corner(Transfer(0), Transfer(0)), Some(2));
        assert_eq!(region_table_corner(Transfer(0), Main(0)), Some(1));
        assert_eq!(region_table_corner(Transfer(0), Main(1)), Some(2));
        assert_eq!(region_table_corner(Transfer(1), Transfer(1)), Some(4));
        assert_eq!(region_table_corner(Transfer(1), Main(1)), Some(3));
        assert_eq!(region_table_corner(Transfer(1), Main(2)), Some(4));
        assert_eq!(region_table_corner(Transfer(0), Main(2)), None);
    }
}
