//! Push mode's goal (docs/original.md C3.6): where the swarm mean is steered so that the swarm gets
//! behind the object and pushes it along the planner's forward direction D(b).
//!
//! The planner stores `policy = −D(b)`, the "behind" direction, unnormalised (diagonals are
//! (±1, ±1), BFS magnitudes 0.5, 1 or √2; C3.2). As coded:
//! * α = atan2(policy), the attractive point a = b + `behind_offset`·(cos α, sin α): a unit
//!   direction, so a lies exactly 0.8 m behind the object;
//! * inside ρ0 and outside the half-cone of `goal_angle` (π/4) about the behind axis, the
//!   steering direction is −unit(F_att + F_rep) with F_att = ζ·unit(x̄ − a) and
//!   F_rep = η(1/ρ − 1/ρ0)(1/ρ²)(b − x̄): toward a, pushed away from b;
//! * otherwise it is unit(b + r_p·policy − x̄) with the **unnormalised** policy, r_p =
//!   `close_offset` within `close_radius` of the object (the swarm drives through its
//!   centre), else `behind_offset`;
//! * the goal is x̄ + that unit vector (C3.7's PD law then has |Kp term| = Kp), and the
//!   direction is recomputed at most once per `pf_latch_ticks` ([`PfLatch`]).
//!
//! Without the potential field (RegionsOnly, C3.6 last bullet) the goal is recomputed every
//! tick by [`regions_only_goal`].

use core::f32::consts::PI;

use super::config::ControllerConfig;
use super::pd::{goal_along, unit};
use crate::Vec2;

/// The stored policy for forward direction `forward` = D(b): the behind direction, −D(b).
fn behind(forward: Vec2) -> Vec2 {
    -forward
}

/// `angle` wrapped into [−π, π] (C3.6's Δ). Inputs are differences of two atan2 values, so
/// one turn either way suffices.
fn wrap(angle: f32) -> f32 {
    if angle > PI {
        angle - 2.0 * PI
    } else if angle < -PI {
        angle + 2.0 * PI
    } else {
        angle
    }
}

/// The attractive point a = b + `behind_offset`·(cos α, sin α), α = atan2(−D(b)) (C3.6).
/// D(b) = 0 (the goal cell's "stay") makes the policy (−0, −0) and atan2(−0, −0) = −π, in
/// JavaScript as here: a lies −x of the object.
pub fn attractive_point(object: Vec2, forward: Vec2, cfg: &ControllerConfig) -> Vec2 {
    let p = behind(forward);
    let alpha = libm::atan2f(p.y, p.x);
    object + cfg.behind_offset * Vec2::new(libm::cosf(alpha), libm::sinf(alpha))
}

/// Whether the repulsion applies (C3.6): the swarm mean is within ρ0 of the object and the
/// angle between (x̄ − b) and the behind axis exceeds `goal_angle`, i.e. the swarm is not in
/// the π/4 half-cone behind the object (the paper's θ = π/2 is not what ran, C0.4). The
/// comparisons are strict, as coded. A mean exactly on the object (ρ = 0) made the original
/// divide by zero (NaN); here it counts as not repelled, so the swarm heads for the push point.
pub fn repulsion_active(object: Vec2, mean: Vec2, forward: Vec2, cfg: &ControllerConfig) -> bool {
    let d = mean - object;
    let rho = libm::sqrtf(d.length_squared());
    let p = behind(forward);
    let delta = wrap(libm::atan2f(p.y, p.x) - libm::atan2f(d.y, d.x));
    rho > 0.0 && rho < cfg.rho0 && libm::fabsf(delta) > cfg.goal_angle
}

/// The point the swarm heads for when not repelled (C3.6 "Otherwise"): b + r_p·policy with
/// the unnormalised policy, r_p = `close_offset` when |b − x̄| < `close_radius`.
pub fn push_point(object: Vec2, mean: Vec2, forward: Vec2, cfg: &ControllerConfig) -> Vec2 {
    let r_p = if libm::sqrtf((object - mean).length_squared()) < cfg.close_radius {
        cfg.close_offset
    } else {
        cfg.behind_offset
    };
    object + r_p * behind(forward)
}

/// The potential field's steering direction on a recompute (C3.6): a unit vector.
pub fn pf_direction(object: Vec2, mean: Vec2, forward: Vec2, cfg: &ControllerConfig) -> Vec2 {
    if !repulsion_active(object, mean, forward, cfg) {
        return unit(push_point(object, mean, forward, cfg) - mean);
    }
    let rho = libm::sqrtf((mean - object).length_squared());
    let to_a = mean - attractive_point(object, forward, cfg);
    let len = libm::sqrtf(to_a.length_squared());
    // At x̄ = a the original's F_att is 0/0 = NaN; here it is zero and repulsion alone steers.
    let f_att = if len > 0.0 { cfg.zeta * to_a / len } else { Vec2::ZERO };
    let f_rep = cfg.eta * (1.0 / rho - 1.0 / cfg.rho0) / (rho * rho) * (object - mean);
    -unit(f_att + f_rep)
}

/// The 1 s PF update latch (C3.6, C5.2.4): the direction (`distX`, `distY`) is recomputed on
/// the first call and then whenever `pf_latch_ticks` have passed since the last recompute,
/// and reused in between; the goal is always the *current* mean plus the held direction.
///
/// The original recomputed when `1000 < now − goalStartTime` in wall-clock ms; at 60 fps that
/// fell on frame 60 or 61 by jitter. Here it is exactly every `pf_latch_ticks` ticks (60), on
/// the simulation's tick counter, which runs on in variance mode just as the wall clock did,
/// so the first push tick after more than 1 s of variance mode recomputes. The original's
/// initial `dist = (5, 18)`, reusable for under 1 s after a very early switch to push mode,
/// is not reproduced: the first call always computes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PfLatch {
    /// The held unit direction and the tick it was computed at.
    held: Option<(Vec2, u32)>,
}

impl PfLatch {
    /// The push goal at tick `now` for object COM `object`, swarm mean `mean` and planner
    /// direction `forward` = D(b).
    pub fn goal(&mut self, now: u32, object: Vec2, mean: Vec2, forward: Vec2, cfg: &ControllerConfig) -> Vec2 {
        let dist = match self.held {
            Some((dist, at)) if now.wrapping_sub(at) < cfg.pf_latch_ticks => dist,
            _ => {
                let dist = pf_direction(object, mean, forward, cfg);
                self.held = Some((dist, now));
                dist
            }
        };
        mean + dist
    }

    /// The held direction, if any.
    pub fn direction(&self) -> Option<Vec2> {
        self.held.map(|(d, _)| d)
    }
}

/// RegionsOnly's push goal (no PF, recomputed every tick, C3.6 last bullet): within
/// `close_radius` the **absolute** point b + `close_offset`·policy, so |u| grows with the
/// distance to it; farther, x̄ + unit(b + `behind_offset`·policy − x̄).
pub fn regions_only_goal(object: Vec2, mean: Vec2, forward: Vec2, cfg: &ControllerConfig) -> Vec2 {
    let target = push_point(object, mean, forward, cfg);
    if libm::sqrtf((object - mean).length_squared()) < cfg.close_radius {
        target
    } else {
        goal_along(mean, target - mean)
    }
}

/// Push mode's goal as the configuration has it: the latched potential field when
/// `potential_field` is on, RegionsOnly's per-tick goal otherwise (the latch is then unused).
pub fn push_goal(
    latch: &mut PfLatch,
    now: u32,
    object: Vec2,
    mean: Vec2,
    forward: Vec2,
    cfg: &ControllerConfig,
) -> Vec2 {
    if cfg.potential_field {
        latch.goal(now, object, mean, forward, cfg)
    } else {
        regions_only_goal(object, mean, forward, cfg)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::config::Preset;

    const EPS: f32 = 1e-5;
    const B: Vec2 = Vec2::new(10.0, 10.0);
    /// D(b) = +x: behind is −x, the attractive point (9.2, 10).
    const FWD: Vec2 = Vec2::new(1.0, 0.0);

    fn cfg() -> ControllerConfig {
        Preset::ViPfOr.config()
    }

    fn dist(a: Vec2, b: Vec2) -> f32 {
        (a - b).length()
    }

    #[test]
    fn the_attractive_point_is_a_unit_offset_behind_even_on_diagonals() {
        let c = cfg();
        assert!(dist(attractive_point(B, FWD, &c), Vec2::new(9.2, 10.0)) < EPS);
        // D = up-right (1, −1): a is 0.8 m down-left, but the push point uses the raw policy.
        let diag = Vec2::new(1.0, -1.0);
        let a = attractive_point(B, diag, &c);
        assert!((dist(a, B) - 0.8).abs() < EPS);
        assert!(dist(a, B + 0.8 * Vec2::new(-1.0, 1.0).normalize()) < EPS);
        let far = Vec2::new(5.0, 15.0);
        assert!(dist(push_point(B, far, diag, &c), Vec2::new(9.2, 10.8)) < EPS);
        assert!(dist(attractive_point(B, Vec2::ZERO, &c), Vec2::new(9.2, 10.0)) < EPS);
    }

    #[test]
    fn a_swarm_behind_the_object_heads_for_the_attractive_point() {
        let c = cfg();
        let mean = Vec2::new(8.0, 10.0);
        assert!(!repulsion_active(B, mean, FWD, &c));
        let a = attractive_point(B, FWD, &c);
        assert!(dist(push_point(B, mean, FWD, &c), a) < EPS, "ρ = 2 ≥ 1.5: 0.8 behind");
        let goal = PfLatch::default().goal(0, B, mean, FWD, &c);
        assert!(dist(goal, mean + (a - mean).normalize()) < EPS, "{goal:?}");
        // Off-axis but inside the π/4 half-cone behind (0.7 rad off): still no repulsion.
        let cone = B + 2.0 * Vec2::new(libm::cosf(PI - 0.7), libm::sinf(PI - 0.7));
        assert!(!repulsion_active(B, cone, FWD, &c));
        let outside = B + 2.0 * Vec2::new(libm::cosf(PI - 0.9), libm::sinf(PI - 0.9));
        assert!(repulsion_active(B, outside, FWD, &c));
        // Within 1.5 m the push point is only 0.1 behind: the swarm drives through b.
        let close = Vec2::new(9.0, 10.0);
        assert!(dist(push_point(B, close, FWD, &c), Vec2::new(9.9, 10.0)) < EPS);
    }

    #[test]
    fn a_swarm_in_front_within_rho0_is_pushed_away_from_the_object() {
        let c = cfg();
        // In front and a little below: ρ = √(4 + 0.25) ≈ 2.06 < 3, Δ ≈ π.
        let mean = Vec2::new(12.0, 10.5);
        assert!(repulsion_active(B, mean, FWD, &c));
        let goal = PfLatch::default().goal(0, B, mean, FWD, &c);
        assert!((dist(goal, mean) - 1.0).abs() < EPS, "a unit step");
        assert!(
            dist(goal, B) > dist(mean, B) + 0.5,
            "moves away from the object: {goal:?}"
        );
        // Without repulsion it would have headed straight for the attractive point, nearer b.
        let direct = mean + (attractive_point(B, FWD, &c) - mean).normalize();
        assert!(dist(direct, B) < dist(mean, B));
        // The magnitudes of C3.6 on the axis: at ρ = 2 repulsion is 6.25 against ζ = 2.
        let on_axis = Vec2::new(12.0, 10.0);
        assert!(dist(pf_direction(B, on_axis, FWD, &c), Vec2::X) < EPS);
        // At ρ = 2.9 repulsion is 75·(1/2.9 − 1/3)/2.9 ≈ 0.30 < ζ: the swarm goes around.
        let edge = Vec2::new(12.9, 10.0);
        assert!(dist(pf_direction(B, edge, FWD, &c), -Vec2::X) < EPS);
        // Outside ρ0 the field is off.
        assert!(!repulsion_active(B, Vec2::new(13.1, 10.0), FWD, &c));
    }

    #[test]
    fn the_latch_holds_the_direction_for_60_ticks() {
        let c = cfg();
        assert_eq!(c.pf_latch_ticks, 60);
        let behind_mean = Vec2::new(8.0, 10.0);
        let above = Vec2::new(10.0, 5.0);
        let mut latch = PfLatch::default();
        let first = latch.goal(100, B, behind_mean, FWD, &c) - behind_mean;
        assert!(dist(first, Vec2::X) < EPS);
        for now in 101..160 {
            // The swarm is now above the object, but the held direction is reused from the
            // new mean.
            let g = latch.goal(now, B, above, FWD, &c);
            assert!(dist(g, above + first) < EPS, "tick {now}");
        }
        let g = latch.goal(160, B, above, FWD, &c);
        let fresh = pf_direction(B, above, FWD, &c);
        assert!(dist(fresh, Vec2::new(-0.8, 5.0).normalize()) < EPS);
        assert!(dist(g, above + fresh) < EPS);
        assert_eq!(latch.direction(), Some(fresh));
    }

    #[test]
    fn regions_only_uses_an_absolute_point_close_in() {
        let c = Preset::ViOr.config();
        assert!(!c.potential_field);
        let close = Vec2::new(9.0, 10.0);
        let mut latch = PfLatch::default();
        let g = push_goal(&mut latch, 0, B, close, FWD, &c);
        assert!(dist(g, Vec2::new(9.9, 10.0)) < EPS);
        assert_eq!(latch, PfLatch::default(), "no latch without PF");
        let far = Vec2::new(5.0, 10.0);
        assert!(dist(push_goal(&mut latch, 0, B, far, FWD, &c), Vec2::new(6.0, 10.0)) < EPS);
    }

    #[test]
    fn angles_wrap_into_minus_pi_to_pi() {
        assert!((wrap(1.5 * PI) + 0.5 * PI).abs() < EPS);
        assert!((wrap(-1.5 * PI) - 0.5 * PI).abs() < EPS);
        assert_eq!(wrap(0.25), 0.25);
    }
}
