//! The PD law on the swarm mean, as the controller applies it (docs/original.md C3.7, paper eq.
//! PDcontrolPosition): u = Kp·(goal − x̄) + Kd·(0 − v̄), the same force for every robot, with
//! no clamp (the paper's "maximum speed 3 m/s" exists nowhere in the code, C4.1).
//!
//! In every variant the goal is the mean plus a unit vector (C3.6), so Kp·(goal − x̄) has
//! magnitude Kp whatever the distance; [`goal_along`] builds that goal.

use crate::Vec2;

/// Gains of the PD law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PdGains {
    pub kp: f32,
    pub kd: f32,
}

impl PdGains {
    /// The block-pushing gains of all five table variants (C3.7, C3.10).
    pub const BLOCK_PUSHING: Self = Self { kp: 10.0, kd: 1.0 };
    /// The mean-control demo's gains, the ones the paper quotes (C4.1).
    pub const MEAN_DEMO: Self = Self { kp: 4.0, kd: 1.0 };
}

/// The control vector for swarm mean `mean` moving with mean velocity `mean_velocity`
/// toward `goal`: Kp·(goal − mean) − Kd·mean_velocity.
pub fn pd_control(mean: Vec2, mean_velocity: Vec2, goal: Vec2, gains: PdGains) -> Vec2 {
    gains.kp * (goal - mean) + gains.kd * (Vec2::ZERO - mean_velocity)
}

/// The unit vector along `direction`, as the original's atan2-then-cos/sin gave it: the
/// zero vector gives atan2(0, 0) = 0, straight +x.
pub fn unit(direction: Vec2) -> Vec2 {
    let len = libm::sqrtf(direction.length_squared());
    if len == 0.0 {
        Vec2::X
    } else {
        direction / len
    }
}

/// The goal of C3.5–C3.6: the mean plus the unit vector along `direction` (toward a corner,
/// toward the push point, or the potential field's steering direction).
pub fn goal_along(mean: Vec2, direction: Vec2) -> Vec2 {
    mean + unit(direction)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::time::DT;

    const EPS: f32 = 1e-5;

    #[test]
    fn the_law_on_given_numbers() {
        let u = pd_control(
            Vec2::new(1.0, 2.0),
            Vec2::new(0.5, -1.0),
            Vec2::new(4.0, 6.0),
            PdGains::BLOCK_PUSHING,
        );
        // 10·(3, 4) − (0.5, −1) = (29.5, 41).
        assert!((u - Vec2::new(29.5, 41.0)).length() < EPS, "{u:?}");
        let demo = pd_control(Vec2::ZERO, Vec2::ZERO, Vec2::new(1.0, 0.0), PdGains::MEAN_DEMO);
        assert_eq!(demo, Vec2::new(4.0, 0.0));
    }

    #[test]
    fn the_goal_is_one_unit_from_the_mean() {
        let mean = Vec2::new(3.0, 17.0);
        let g = goal_along(mean, Vec2::new(30.0, -40.0));
        assert!((g - Vec2::new(3.6, 16.2)).length() < EPS);
        // |Kp·(goal − x̄)| = Kp at any distance (C3.7), and u is not clamped.
        let u = pd_control(mean, Vec2::ZERO, g, PdGains::BLOCK_PUSHING);
        assert!((u.length() - 10.0).abs() < EPS);
        assert_eq!(goal_along(mean, Vec2::ZERO), mean + Vec2::X);
    }

    /// Point-mass robots integrated as Box2DWeb 2.1a does (docs/original.md C2.6): v += dt·F/m,
    /// then v *= clamp(1 − dt·c, 0, 1), then x += dt·v; they do not collide with each other and
    /// stop at the walls of an empty 18 × 18 box. The simulation applies only keyboard or pointer
    /// input, not an arbitrary force vector, so the law is tested here.
    struct PointSwarm {
        x: Vec<Vec2>,
        v: Vec<Vec2>,
        mass: f32,
        damping: f32,
    }

    impl PointSwarm {
        fn step(&mut self, u: Vec2, noise: &mut crate::rng::SimRng, w: f32) {
            let keep = (1.0 - DT * self.damping).clamp(0.0, 1.0);
            for (x, v) in self.x.iter_mut().zip(&mut self.v) {
                let (s, c) = libm::sincosf(noise.range_f32(0.0, 2.0 * std::f32::consts::PI));
                let force = u + Vec2::new(c, s) * noise.range_f32(0.0, w);
                *v = (*v + DT * force / self.mass) * keep;
                *x += DT * *v;
                for (p, q) in [(&mut x.x, &mut v.x), (&mut x.y, &mut v.y)] {
                    if !(1.0..=19.0).contains(p) {
                        *p = p.clamp(1.0, 19.0);
                        *q = 0.0;
                    }
                }
            }
        }

        fn mean(&self) -> (Vec2, Vec2) {
            let n = self.x.len() as f32;
            (
                self.x.iter().fold(Vec2::ZERO, |s, p| s + *p) / n,
                self.v.iter().fold(Vec2::ZERO, |s, p| s + *p) / n,
            )
        }
    }

    fn swarm() -> PointSwarm {
        // Six robots of the table's mass 10·π·0.15², damping 1 (C2.3), spread over 2 m.
        let x: Vec<Vec2> = (0..6)
            .map(|i| Vec2::new(3.0 + 0.4 * i as f32, 15.0 + 0.3 * (i % 3) as f32))
            .collect();
        PointSwarm {
            v: vec![Vec2::ZERO; x.len()],
            x,
            mass: 10.0 * std::f32::consts::PI * 0.15 * 0.15,
            damping: 1.0,
        }
    }

    #[test]
    fn the_law_drives_the_mean_to_a_fixed_goal_and_holds_it() {
        let goal = Vec2::new(12.0, 6.0);
        let mut s = swarm();
        let mut rng = crate::rng::SimRng::new(7, crate::rng::Stream::Noise);
        let (mut worst, mut sum) = (0.0f32, Vec2::ZERO);
        for tick in 0..1200 {
            let (m, v) = s.mean();
            s.step(pd_control(m, v, goal, PdGains::BLOCK_PUSHING), &mut rng, 5.0);
            if tick >= 600 {
                let e = s.mean().0 - goal;
                worst = worst.max(e.length());
                sum += e;
            }
        }
        // From 10 s on the W = 5 noise on 6 robots jiggles the mean by centimetres only, and
        // on average it sits on the goal.
        assert!(worst < 0.15, "worst {worst}");
        assert!((sum / 600.0).length() < 0.02);
    }

    #[test]
    fn with_the_unit_goal_the_mean_reaches_the_target_and_stays_near() {
        // The applied form (C3.6–C3.7): goal = x̄ + unit(target − x̄), so |Kp term| = 10
        // always; the swarm crosses 11 m, then chatters around the target.
        let target = Vec2::new(14.0, 5.0);
        let mut s = swarm();
        let mut rng = crate::rng::SimRng::new(8, crate::rng::Stream::Noise);
        let (mut reached, mut worst) = (None, 0.0f32);
        for tick in 0..1800 {
            let (m, v) = s.mean();
            let goal = goal_along(m, target - m);
            s.step(pd_control(m, v, goal, PdGains::BLOCK_PUSHING), &mut rng, 5.0);
            let d = (s.mean().0 - target).length();
            if reached.is_none() && d < 0.2 {
                reached = Some(tick);
            }
            if reached.is_some() {
                worst = worst.max(d);
            }
        }
        assert!(reached.is_some_and(|t| t < 300), "reached at {reached:?}");
        assert!(worst < 1.0, "strays {worst} from the target");
    }
}
