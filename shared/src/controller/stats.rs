//! Swarm statistics for the automatic controller (docs/original.md C3.3): how many robots count,
//! their mean, population variances σx², σy², cov_xy, and the mean velocity for the PD's D term,
//! optionally over only the robots whose grid cell lies in a region (outlier rejection, C3.8).
//!
//! The mean and covariance are [`Moments`] of the counted robots (divided by n, as the paper's
//! eq. for σ² and the code do). [`IndexLoop::AsCoded`] reproduces the original's index-range
//! bug instead (see there): C3.3 and C5.3 say it underestimates the variance and so changes
//! when corner mode starts, and the table's OR rows ran with it.

use crate::swarm_stats::Moments;
use crate::Vec2;

/// The grid cell of a position: (floor x, floor y) on the 1 m grid (docs/original.md C3.1).
/// Positions outside the field give cells outside 0..20; the region masks simply do not contain
/// them.
pub fn cell_of(p: Vec2) -> (i32, i32) {
    (libm::floorf(p.x) as i32, libm::floorf(p.y) as i32)
}

/// Which robots a region predicate is asked about: their cell (docs/original.md C3.8 masks cells).
pub type RegionFilter<'a> = &'a dyn Fn((i32, i32)) -> bool;

/// How the variance and the mean velocity pick their robots when a region filters them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IndexLoop {
    /// Every counted robot, and only those, in all sums.
    Correct,
    /// The original's loops (docs/original.md C3.3): the mean is over the n_reg robots in the
    /// region, but the variance loop runs over indices i < n_reg, adding only the robots among
    /// those first n_reg that lie in the region, and divides by n_reg; the mean velocity averages
    /// the first n_reg robots whether in the region or not. Identical to `Correct` without a region
    /// (n_reg = n).
    AsCoded,
}

/// The statistics the controller uses in one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwarmStats {
    /// n_reg: robots counted (all robots without a region). The thresholds use it (C3.4).
    pub count: usize,
    /// Mean and population covariance of the counted robots.
    pub moments: Moments,
    /// Mean velocity for the D term of the PD law (C3.7).
    pub mean_velocity: Vec2,
}

/// Statistics of the robots at `positions` (with `velocities`, the same length and order:
/// index order matters to [`IndexLoop::AsCoded`]), over those whose cell satisfies `region`,
/// or all of them for `None`. `None` when no robot counts: the original divided by zero
/// there and got NaN, which its OR variants caught with the NaN guard (C2.7).
pub fn swarm_stats(
    positions: &[Vec2],
    velocities: &[Vec2],
    region: Option<RegionFilter<'_>>,
    order: IndexLoop,
) -> Option<SwarmStats> {
    assert_eq!(positions.len(), velocities.len(), "one velocity per robot");
    let inside = |p: &Vec2| region.is_none_or(|r| r(cell_of(*p)));
    let counted: Vec<usize> = (0..positions.len()).filter(|&i| inside(&positions[i])).collect();
    let in_region: Vec<Vec2> = counted.iter().map(|&i| positions[i]).collect();
    let mut moments = Moments::of(&in_region)?;
    let n = counted.len();
    let mean_velocity = match order {
        IndexLoop::Correct => mean(counted.iter().map(|&i| velocities[i])),
        IndexLoop::AsCoded => {
            as_coded_variances(&mut moments, &positions[..n], &inside);
            mean(velocities[..n].iter().copied())
        }
    };
    Some(SwarmStats {
        count: n,
        moments,
        mean_velocity,
    })
}

/// Replaces the variances with the original's: deviations from the region mean of the robots
/// among the first n_reg indices (`first`) that are in the region, summed and divided by n_reg.
fn as_coded_variances(m: &mut Moments, first: &[Vec2], inside: &dyn Fn(&Vec2) -> bool) {
    let (mut sxx, mut syy, mut sxy) = (0.0f32, 0.0f32, 0.0f32);
    for p in first.iter().filter(|p| inside(p)) {
        let d = *p - m.mean;
        sxx += d.x * d.x;
        syy += d.y * d.y;
        sxy += d.x * d.y;
    }
    let n = first.len() as f32;
    (m.var_x, m.var_y, m.cov_xy) = (sxx / n, syy / n, sxy / n);
}

fn mean(values: impl ExactSizeIterator<Item = Vec2>) -> Vec2 {
    let n = values.len() as f32;
    values.fold(Vec2::ZERO, |s, v| s + v) / n
}

#[cfg(test)]
mod tests {
    use super::*;

    const EPS: f32 = 1e-5;

    fn v(x: f32, y: f32) -> Vec2 {
        Vec2::new(x, y)
    }

    #[test]
    fn cells_floor_negative_coordinates_down() {
        assert_eq!(cell_of(v(3.99, 0.0)), (3, 0));
        assert_eq!(cell_of(v(-0.5, 19.0)), (-1, 19));
    }

    #[test]
    fn without_a_region_all_robots_count_and_both_loops_agree() {
        let p = [v(0., 0.), v(2., 0.), v(2., 2.), v(0., 2.), v(1., 1.)];
        let vel = [v(1., 0.), v(1., 0.), v(0., 1.), v(0., 1.), v(3., 3.)];
        let a = swarm_stats(&p, &vel, None, IndexLoop::Correct).unwrap();
        let b = swarm_stats(&p, &vel, None, IndexLoop::AsCoded).unwrap();
        assert_eq!(a.count, 5);
        assert_eq!(a.moments, Moments::of(&p).unwrap());
        assert!((a.moments.var_x - 0.8).abs() < EPS, "population variance, /n");
        assert!((a.mean_velocity - v(1., 1.)).length() < EPS);
        assert!((a.moments.var_x - b.moments.var_x).abs() < EPS && a.mean_velocity == b.mean_velocity);
    }

    #[test]
    fn a_region_filters_by_cell() {
        // Only cells with y ≥ 10 count: robots 1 and 3.
        let p = [v(1.5, 2.5), v(4.0, 10.0), v(9.0, 9.99), v(6.0, 12.0)];
        let vel = [v(9., 9.), v(1., 0.), v(9., 9.), v(3., 0.)];
        let region = |(_, j): (i32, i32)| j >= 10;
        let s = swarm_stats(&p, &vel, Some(&region), IndexLoop::Correct).unwrap();
        assert_eq!(s.count, 2);
        assert!((s.moments.mean - v(5., 11.)).length() < EPS);
        assert!((s.moments.var_x - 1.0).abs() < EPS && (s.moments.var_y - 1.0).abs() < EPS);
        assert!((s.moments.cov_xy - 1.0).abs() < EPS);
        assert!((s.mean_velocity - v(2., 0.)).length() < EPS);
    }

    #[test]
    fn the_as_coded_loops_look_only_at_the_first_n_reg_indices() {
        // Same robots: n_reg = 2, so the variance loop sees indices 0 and 1, of which only
        // robot 1 is in the region: σx² = (4 − 5)²/2 = 0.5 (correct: 1.0). The velocity
        // averages robots 0 and 1 whatever their region: (5, 4.5).
        let p = [v(1.5, 2.5), v(4.0, 10.0), v(9.0, 9.99), v(6.0, 12.0)];
        let vel = [v(9., 9.), v(1., 0.), v(9., 9.), v(3., 0.)];
        let region = |(_, j): (i32, i32)| j >= 10;
        let s = swarm_stats(&p, &vel, Some(&region), IndexLoop::AsCoded).unwrap();
        assert_eq!(s.count, 2);
        assert!((s.moments.mean - v(5., 11.)).length() < EPS, "the mean is right");
        assert!((s.moments.var_x - 0.5).abs() < EPS && (s.moments.var_y - 0.5).abs() < EPS);
        assert!((s.mean_velocity - v(5., 4.5)).length() < EPS);
    }

    #[test]
    fn an_empty_region_gives_none() {
        let p = [v(1.5, 2.5)];
        let none = |_: (i32, i32)| false;
        assert!(swarm_stats(&p, &[Vec2::ZERO], Some(&none), IndexLoop::Correct).is_none());
        assert!(swarm_stats(&[], &[], None, IndexLoop::AsCoded).is_none());
    }
}
