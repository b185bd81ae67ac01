//! "Varying number" (docs/original.md P2.1): push the hexagon through the S-maze into the goal with
//! N robots, N uniform on 1..=500, radius 2/√N so the swarm's total area stays 4π.
//!
//! Force scaling, two named variants:
//! * `constant-total-force` (default): per-robot force 80·r², so the total force (320) and the
//!   top speed (≈ 2.12 units/s) do not depend on N. This is the design the paper describes
//!   ("we keep the total area, maximum robot speed, and sum force … constant") and the one the
//!   site ran before 2013-08-23.
//! * `diameter-force`: per-robot force 40·r (the site after commit e669c7c): total force
//!   80·√N, top speed ≈ 0.53·√N units/s.

use crate::experiment::format::Setup;
use crate::game::GameDefinition;
use crate::Vec2;

pub const CONSTANT_TOTAL_FORCE: &str = "constant-total-force";
pub const DIAMETER_FORCE: &str = "diameter-force";

/// The game; its one source of truth is `shared/experiments/varying-number.json`.
pub static GAME: std::sync::LazyLock<GameDefinition> =
    std::sync::LazyLock::new(|| crate::games::builtin(include_str!("../../experiments/varying-number.json")));

fn setup(variant: &str) -> &'static Setup {
    GAME.build
        .as_any()
        .downcast_ref::<crate::experiment::Compiled>()
        .expect("varying-number is an experiment file")
        .setup_of(variant)
        .expect("a variant of varying-number")
}

/// Robot radius for N robots, by the file's rule (for any N, also outside the domain).
pub fn radius(n: u32) -> f32 {
    let n = n as f32;
    setup(CONSTANT_TOTAL_FORCE)
        .robots
        .radius
        .eval(&[("level", n), ("n", n)])
        .expect("the rule needs only N")
}

/// Per-robot force at full input for radius `r` under a force-scaling variant, by the file's
/// rule.
pub fn robot_force(r: f32, variant: &str) -> f32 {
    setup(variant)
        .robots
        .force
        .eval(&[("r", r)])
        .expect("the rule needs only r")
}

/// The scene with N robots under a variant, for any N (benchmarks go past the domain's
/// 500); the seed's layout stream is unused (the start is a grid).
pub fn scene_with(n: u32, variant: &str) -> crate::game::Scene {
    let mut layout = crate::rng::SimRng::new(1, crate::rng::Stream::Layout);
    crate::experiment::build::scene(setup(variant), Some(n), &mut layout).expect("varying-number lays out any N")
}

/// The start grid of N robots.
pub fn start_positions(n: u32) -> Vec<Vec2> {
    let scene = GAME
        .scene(&crate::game::ParameterValue::Integer(n), None, 1)
        .expect("N in the domain");
    scene.robots.iter().map(|r| r.position).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radius_keeps_total_area_constant() {
        for n in [1, 2, 100, 500] {
            let r = radius(n);
            assert!((n as f32 * r * r - 4.0).abs() < 1e-4, "n = {n}");
        }
        assert!((radius(100) - 0.2).abs() < 1e-6);
    }

    #[test]
    fn constant_total_force_is_320_for_any_n() {
        for n in [1, 7, 100, 500] {
            let total = n as f32 * robot_force(radius(n), CONSTANT_TOTAL_FORCE);
            assert!((total - 320.0).abs() < 0.05, "n = {n}: {total}");
        }
    }

    #[test]
    fn diameter_force_is_forty_r() {
        assert!((robot_force(0.5, DIAMETER_FORCE) - 20.0).abs() < 1e-6);
        let total = 100.0 * robot_force(radius(100), DIAMETER_FORCE);
        assert!((total - 80.0 * 10.0).abs() < 0.01);
    }

    #[test]
    fn start_grid_stays_in_the_bottom_corridor_left_of_the_hexagon() {
        for n in [1, 2, 50, 137, 499, 500] {
            let r = radius(n);
            for p in start_positions(n) {
                assert!(p.x - r >= 0.4 && p.x + r <= 8.0, "n = {n}, x = {}", p.x);
                assert!(p.y - r >= 13.53 && p.y + r <= 19.6, "n = {n}, y = {}", p.y);
            }
        }
    }
}
