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

use crate::game::{robots_at, GameDefinition, InputModel, Materials, ParameterDomain, ParameterValue, Scene, WinTest};
use crate::games::maze;
use crate::rng::SimRng;
use crate::time::TICK_HZ;
use crate::visualization::Visualization;
use crate::Vec2;

pub const CONSTANT_TOTAL_FORCE: &str = "constant-total-force";
pub const DIAMETER_FORCE: &str = "diameter-force";

/// Control "impulse" of the original task, before its per-robot scaling.
const IMPULSE: f32 = 20.0;

pub static GAME: GameDefinition = GameDefinition {
    name: "varying-number",
    title: "Varying number",
    parameter_label: "Number of robots",
    how_to_play: &[
        "The arrow keys or W, A, S, D move every robot at once, in the same direction.",
        "Push the green hexagon through the maze into the goal circle.",
        "The timer starts at your first key press.",
    ],
    science: &[
        "Many robots too small to carry their own computer, such as magnetically steered micro-robots or living cells, can only be steered all at once: every robot receives the same command.",
        "Each trial here has a different number of robots, from one to five hundred. Does a bigger swarm help, because it pushes more widely, or hurt, because it is harder to keep together?",
        "In the original site's 2013 data, where the swarm's total force grew with its number of robots (this site's default keeps it constant), the median time was 208 s with 2–4 robots, 75 s with 100–199 and 102 s with 200–500.",
    ],
    domain: ParameterDomain::Integer { min: 1, max: 500, step: 1 },
    variants: &[CONSTANT_TOTAL_FORCE, DIAMETER_FORCE],
    max_ticks: 15 * 60 * TICK_HZ,
    build,
};

/// Robot radius for N robots.
pub fn radius(n: u32) -> f32 {
    2.0 / libm::sqrtf(n as f32)
}

/// Per-robot force at full input for radius `r` under a force-scaling variant.
pub fn robot_force(r: f32, variant: &str) -> f32 {
    if variant == DIAMETER_FORCE {
        IMPULSE * (0.5 * r / 0.25)
    } else {
        IMPULSE * (r * r / 0.25)
    }
}

/// The original's start grid in the bottom-left corridor.
pub fn start_positions(n: u32) -> Vec<Vec2> {
    let r = radius(n);
    let row = ((7.0 / (2.0 * r)) as u32).max(1);
    (0..n)
        .map(|i| {
            Vec2::new(
                (i % row) as f32 * 2.1 * r + r + 0.5,
                (i / row) as f32 * 2.1 * r + 14.0 + r,
            )
        })
        .collect()
}

fn build(value: &ParameterValue, variant: &str, _layout: &mut SimRng) -> Scene {
    let ParameterValue::Integer(n) = *value else {
        unreachable!("the domain check admits only integers")
    };
    let r = radius(n);
    let max_force = robot_force(r, variant);
    Scene {
        walls: maze::s_maze(),
        robots: robots_at(start_positions(n), r, max_force),
        workpieces: vec![maze::hexagon()],
        goals: vec![maze::maze_goal()],
        // The original's 0.2 s ramp.
        input: InputModel::Keyboard {
            ramp_ticks: TICK_HZ / 5,
        },
        noise_max_force: 0.0,
        carriers: None,
        win: WinTest::ObjectInGoal { object: 0, goal: 0 },
        visualization: Visualization::FullState,
        materials: Materials::SWARMCONTROL,
    }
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
