//! Statistics of a swarm's particle positions, for the visualisation modes (mean,
//! mean + variance, convex hull) and for the automatic controllers. Computed here, in the
//! core, so they are the same natively and in the browser and can be tested headless.

use crate::Vec2;

/// How many standard deviations the drawn variance ellipse reaches along each principal
/// axis. The original drew semi-axes of 1.2 σ (jCanvas took its 2.4 σ as full width and
/// height) while its comment claimed a 95 % ellipse (which would be about 2.45 σ for a
/// Gaussian). 1.2 is kept as the experiment's default so results compare with the original's.
pub const ELLIPSE_SIGMA_SCALE: f32 = 1.2;

/// First and second moments of a point set: the mean and the *population* covariance
/// (divided by N, as the original computed it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Moments {
    pub mean: Vec2,
    pub var_x: f32,
    pub var_y: f32,
    pub cov_xy: f32,
}

/// An ellipse given by its centre, its semi-axes (major first) and the angle of the major
/// axis from +x in radians (+y down, so positive angles turn clockwise on screen).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ellipse {
    pub center: Vec2,
    pub semi_major: f32,
    pub semi_minor: f32,
    pub angle: f32,
}

impl Moments {
    /// Moments of `points`; `None` for an empty set. Two passes (mean, then deviations) to
    /// avoid the cancellation of the one-pass formula when the swarm is far from the origin.
    pub fn of(points: &[Vec2]) -> Option<Self> {
        if points.is_empty() {
            return None;
        }
        let n = points.len() as f32;
        let mean = points.iter().fold(Vec2::ZERO, |s, p| s + *p) / n;
        let (mut sxx, mut syy, mut sxy) = (0.0f32, 0.0f32, 0.0f32);
        for p in points {
            let d = *p - mean;
            sxx += d.x * d.x;
            syy += d.y * d.y;
            sxy += d.x * d.y;
        }
        Some(Self {
            mean,
            var_x: sxx / n,
            var_y: syy / n,
            cov_xy: sxy / n,
        })
    }

    /// Eigenvalues of the covariance matrix, larger first:
    /// λ = (var_x + var_y)/2 ± √(((var_x − var_y)/2)² + cov²).
    pub fn principal_variances(&self) -> (f32, f32) {
        let mid = (self.var_x + self.var_y) / 2.0;
        let radius = libm::sqrtf(((self.var_x - self.var_y) / 2.0).powi(2) + self.cov_xy * self.cov_xy);
        // Rounding can leave the smaller one a hair below zero for collinear points.
        (mid + radius, (mid - radius).max(0.0))
    }

    /// The covariance ellipse with semi-axes `scale`·√λ: `ELLIPSE_SIGMA_SCALE` for drawing.
    /// The angle is ½·atan2(2·cov, var_x − var_y), the original's formula.
    pub fn ellipse(&self, scale: f32) -> Ellipse {
        let (major, minor) = self.principal_variances();
        Ellipse {
            center: self.mean,
            semi_major: scale * libm::sqrtf(major),
            semi_minor: scale * libm::sqrtf(minor),
            angle: 0.5 * libm::atan2f(2.0 * self.cov_xy, self.var_x - self.var_y),
        }
    }
}

/// The convex hull of `points` in counter-clockwise order (in +y-down screen terms,
/// clockwise), without collinear points on its edges, by Andrew's monotone chain:
/// O(n log n). One point gives itself; identical or collinear points give the two extremes.
pub fn convex_hull(points: &[Vec2]) -> Vec<Vec2> {
    let mut sorted: Vec<Vec2> = points.to_vec();
    sorted.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    sorted.dedup();
    if sorted.len() <= 2 {
        return sorted;
    }
    let mut hull: Vec<Vec2> = Vec::with_capacity(2 * sorted.len());
    // Lower chain left to right, then upper chain right to left.
    push_chain(&mut hull, sorted.iter().copied());
    push_chain(&mut hull, sorted.iter().rev().copied());
    hull
}

/// Appends one monotone chain of the hull, dropping every point that does not turn left;
/// the chain's last point is left off, as it starts the next chain.
fn push_chain(hull: &mut Vec<Vec2>, points: impl Iterator<Item = Vec2>) {
    let start = hull.len();
    for p in points {
        while hull.len() >= start + 2
            && (hull[hull.len() - 1] - hull[hull.len() - 2]).perp_dot(p - hull[hull.len() - 2]) <= 0.0
        {
            hull.pop();
        }
        hull.push(p);
    }
    hull.pop();
}

#[cfg(test)]
mod tests {
    use super::*;

    const EPS: f32 = 1e-5;

    fn v(x: f32, y: f32) -> Vec2 {
        Vec2::new(x, y)
    }

    #[test]
    fn moments_of_a_known_set() {
        // Points (0,0), (2,0), (2,2), (0,2) and (1,1): mean (1,1),
        // var_x = (1+1+1+1+0)/5 = 0.8, var_y = 0.8, cov = (1−1+1−1+0)/5 = 0.
        let m = Moments::of(&[v(0., 0.), v(2., 0.), v(2., 2.), v(0., 2.), v(1., 1.)]).unwrap();
        assert_eq!(m.mean, v(1., 1.));
        assert!((m.var_x - 0.8).abs() < EPS && (m.var_y - 0.8).abs() < EPS && m.cov_xy.abs() < EPS);
    }

    #[test]
    fn population_covariance_of_a_diagonal_line() {
        // (0,0), (1,1), (2,2): var_x = var_y = cov = 2/3 (population), λ = 4/3 and 0,
        // angle 45° (π/4), semi-major 1.2·√(4/3).
        let m = Moments::of(&[v(0., 0.), v(1., 1.), v(2., 2.)]).unwrap();
        assert!((m.var_x - 2. / 3.).abs() < EPS && (m.cov_xy - 2. / 3.).abs() < EPS);
        let (l1, l2) = m.principal_variances();
        assert!((l1 - 4. / 3.).abs() < EPS && l2.abs() < EPS);
        let e = m.ellipse(ELLIPSE_SIGMA_SCALE);
        assert!((e.angle - std::f32::consts::FRAC_PI_4).abs() < EPS);
        assert!((e.semi_major - 1.2 * (4.0f32 / 3.0).sqrt()).abs() < EPS);
        assert!(e.semi_minor.abs() < EPS);
    }

    #[test]
    fn ellipse_of_an_axis_aligned_spread() {
        // x spread ±2, y spread ±1: var_x = 4, var_y = 1 (points at the four extremes),
        // semi-axes 1.2·2 and 1.2·1, angle 0. Taller than wide gives angle ±90°.
        let m = Moments::of(&[v(-2., 0.), v(2., 0.), v(0., -1.), v(0., 1.)]).unwrap();
        assert!((m.var_x - 2.).abs() < EPS && (m.var_y - 0.5).abs() < EPS);
        let e = m.ellipse(1.0);
        assert!((e.semi_major - 2f32.sqrt()).abs() < EPS && (e.semi_minor - 0.5f32.sqrt()).abs() < EPS);
        assert!(e.angle.abs() < EPS);
        let tall = Moments::of(&[v(0., -2.), v(0., 2.), v(-1., 0.), v(1., 0.)])
            .unwrap()
            .ellipse(1.0);
        assert!((tall.angle.abs() - std::f32::consts::FRAC_PI_2).abs() < EPS);
    }

    #[test]
    fn one_particle_has_zero_variance_and_is_its_own_hull() {
        let m = Moments::of(&[v(3., 4.)]).unwrap();
        assert_eq!((m.mean, m.var_x, m.var_y, m.cov_xy), (v(3., 4.), 0., 0., 0.));
        let e = m.ellipse(ELLIPSE_SIGMA_SCALE);
        assert_eq!((e.semi_major, e.semi_minor), (0., 0.));
        assert_eq!(convex_hull(&[v(3., 4.)]), vec![v(3., 4.)]);
        assert!(Moments::of(&[]).is_none());
        assert!(convex_hull(&[]).is_empty());
    }

    #[test]
    fn hull_of_a_square_with_inner_and_edge_points() {
        let pts = [
            v(0., 0.),
            v(1., 1.),
            v(2., 0.),
            v(1., 0.),
            v(2., 2.),
            v(0., 2.),
            v(0.5, 1.5),
            v(2., 1.),
        ];
        let hull = convex_hull(&pts);
        assert_eq!(hull, vec![v(0., 0.), v(2., 0.), v(2., 2.), v(0., 2.)]);
    }

    #[test]
    fn hull_of_collinear_and_repeated_points_is_the_two_ends() {
        assert_eq!(
            convex_hull(&[v(1., 1.), v(3., 3.), v(2., 2.), v(0., 0.)]),
            vec![v(0., 0.), v(3., 3.)]
        );
        assert_eq!(convex_hull(&[v(5., 5.), v(5., 5.), v(5., 5.)]), vec![v(5., 5.)]);
    }

    #[test]
    fn hull_contains_every_point() {
        // A pseudo-random cloud: every point lies on or inside every hull edge.
        let mut rng = crate::rng::SimRng::new(11, crate::rng::Stream::Layout);
        let pts: Vec<Vec2> = (0..500)
            .map(|_| v(rng.range_f32(0., 20.), rng.range_f32(0., 20.)))
            .collect();
        let hull = convex_hull(&pts);
        assert!(hull.len() >= 3);
        for i in 0..hull.len() {
            let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
            for p in &pts {
                assert!((b - a).perp_dot(*p - a) >= -1e-4, "{p:?} outside edge {a:?}-{b:?}");
            }
        }
    }
}
