//! The journal maze (docs/original.md C2): the world in which the automatic
//! controller of "Steering a Particle Swarm Using Global Inputs and Swarm Statistics" pushed
//! a hexagon through an S-maze, built as a scene so the controller and the sweeps can run
//! it. It is not a player experiment: [`crate::games::all`] does not list it, but
//! [`crate::games::find`] knows it, so the automatic controller's trials in it are stored
//! and replayed like any other. Its parameter is the noise W, its variants the object's
//! shapes. Its definition is an experiment file with the role `scene`
//! (`shared/experiments/journal-maze.json`, [`GAME`]); the scenes of other controller
//! configurations (the sweeps, `/watch`'s custom worlds) are
//! [`crate::controller::world::scene_for`]'s, in Rust, built of the pieces here.
//!
//! As in the original (`RegionBasedBlockPushing_Complete.html`, blob `69113b9`): the walls of
//! C2.2 with their half-extents, frames included; 100 robots of radius 0.15 on the start grid
//! of C2.3; the hexagon of C2.4 (circumradius 1.5, pointy left and right, density 6, linear
//! and angular damping 1) at (7, 15.5); Brownian noise W (the parameter, default 5), a force
//! of magnitude U[0, W) in a uniform direction per robot per tick.
//!
//! Where the engine differs from Box2DWeb 2.1a:
//! * **Materials.** The scene carries the original's (robots density 10, friction 2,
//!   restitution 0.5; walls 0.5 / 0.25; the object's per configuration) with Box2D's mixing
//!   (√(f1·f2), max(e1, e2)), and the robots' damping 1 (2 in two rows) translated to
//!   rapier's law ([`crate::dynamics`]); so masses, drag and terminal speeds are the
//!   original's and no force needs rescaling.
//! * **Win test.** As the original: the object's *centre* strictly inside the 4 × 4 square
//!   centred (16, 3) ([`reached_goal`], [`crate::game::WinTest::ObjectCentreInGoal`]).
//! * **Integration.** Rapier, not Box2DWeb: solver iterations, the restitution threshold
//!   (Box2D's 1 m/s) and the contact model differ; sleeping is off.
//! * **Input.** A unit control input is the controller's push force (10: Kp = 10 on a unit
//!   error, [`crate::controller::world::PUSH_FORCE`]); the controller's u is given as
//!   u / that force ([`crate::input::Force`]), unclamped as in the original.

use crate::game::{GameDefinition, Material, Shape, Wall, Workpiece};
use crate::Vec2;

/// Number of robots of the table's runs.
pub const ROBOTS: u32 = 100;
/// Robot radius (`robotrad`).
pub const ROBOT_RADIUS: f32 = 0.15;
/// The robots' material (C2.3).
pub const ROBOT_DENSITY: f32 = 10.0;
pub const ROBOT_MATERIAL: Material = Material {
    friction: 2.0,
    restitution: 0.5,
};
/// The walls' material (C2.2).
pub const WALL_MATERIAL: Material = Material {
    friction: 0.5,
    restitution: 0.25,
};
/// Hexagon: circumradius, start, density, damping (`objLinearConst` = `objAngularConst`).
pub const HEXAGON_RADIUS: f32 = 1.5;
pub const HEXAGON_START: Vec2 = Vec2::new(7.0, 15.5);
pub const HEXAGON_DENSITY: f32 = 6.0;
pub const HEXAGON_DAMPING: f32 = 1.0;
/// The tested goal square: centre (16, 3), half-size 2.
pub const GOAL_CENTER: Vec2 = Vec2::new(16.0, 3.0);
pub const GOAL_HALF: f32 = 2.0;
/// Brownian noise W of the VI+PF+OR configuration.
pub const DEFAULT_NOISE: u32 = 5;

/// The world; its one source of truth is `shared/experiments/journal-maze.json` (a `scene`:
/// not listed for players). Its scene at every noise W and shape is
/// [`crate::controller::world::scene_for`] of VI+PF+OR with that noise and
/// `ControllerConfig::with_object` the shape, bit for bit (`shared/tests/journal_maze_file.rs`);
/// the sweeps and `/watch`'s custom worlds build theirs with `scene_for`.
pub static GAME: std::sync::LazyLock<GameDefinition> =
    std::sync::LazyLock::new(|| crate::games::builtin(include_str!("../../experiments/journal-maze.json")));

/// The static bodies of C2.2: four frames and the two maze bars, as `SetAsBox(hx, hy)`.
pub fn walls() -> Vec<Wall> {
    let wall = |cx: f32, cy: f32, hx: f32, hy: f32| Wall {
        center: Vec2::new(cx, cy),
        half: Vec2::new(hx, hy),
    };
    vec![
        wall(10.0, 21.0, 20.0, 2.0),
        wall(10.0, -1.0, 20.0, 2.0),
        wall(-1.0, 13.0, 2.0, 14.0),
        wall(21.0, 13.0, 2.0, 14.0),
        // "TOP": 800/4/40 + 1.5.
        wall(15.0, 6.5, 10.0, 0.5),
        // "BOTTOM": 800·2/3/40 + 0.2.
        wall(5.0, 800.0 * 2.0 / 3.0 / 40.0 + 0.2, 10.0, 0.5),
    ]
}

/// The start grid of C2.3: rows of floor(5/(2r)) = 16 from (1.5, 18.5), spaced 2r, upward.
pub fn start_positions(n: u32) -> Vec<Vec2> {
    start_grid(n, ROBOT_RADIUS)
}

/// The start grid for robots of radius `r` (the sweeps keep r = 0.15).
pub fn start_grid(n: u32, r: f32) -> Vec<Vec2> {
    let row = ((5.0 / (2.0 * r)) as u32).max(1);
    let step = 2.0 * r;
    (0..n)
        .map(|i| Vec2::new(1.5 + (i % row) as f32 * step, 18.5 - (i / row) as f32 * step))
        .collect()
}

/// The hexagon at its start.
pub fn hexagon() -> Workpiece {
    Workpiece {
        shape: Shape::regular_polygon(6, HEXAGON_RADIUS),
        position: HEXAGON_START,
        angle: 0.0,
        density: HEXAGON_DENSITY,
        damping_box2d: HEXAGON_DAMPING,
    }
}

/// The original's success test on the hexagon's centre.
pub fn reached_goal(center: Vec2) -> bool {
    let d = center - GOAL_CENTER;
    d.x.abs() < GOAL_HALF && d.y.abs() < GOAL_HALF
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::game::ParameterValue;
    use crate::input::{ControlInput, Keys};
    use crate::sim::Simulation;

    #[test]
    fn scene_builds_with_the_spec_start() {
        let scene = GAME
            .scene(&ParameterValue::Integer(DEFAULT_NOISE), None, 7)
            .expect("the default is in the domain");
        assert_eq!(scene.robots.len(), 100);
        assert_eq!(scene.walls.len(), 6);
        let p: Vec<Vec2> = scene.robots.iter().map(|r| r.position).collect();
        assert_eq!(p[0], Vec2::new(1.5, 18.5));
        assert!((p[95] - Vec2::new(6.0, 17.0)).length() < 1e-5);
        assert!((p[99] - Vec2::new(2.4, 16.7)).length() < 1e-5);
        let mean = p.iter().copied().sum::<Vec2>() / p.len() as f32;
        assert!((mean - Vec2::new(3.678, 17.708)).length() < 1e-3, "{mean}");
        assert_eq!(scene.noise_max_force, 5.0);
    }

    #[test]
    fn goal_tests() {
        assert!(reached_goal(Vec2::new(16.0, 3.0)));
        assert!(reached_goal(Vec2::new(14.1, 4.9)));
        assert!(!reached_goal(Vec2::new(13.9, 3.0)));
        assert!(!reached_goal(Vec2::new(14.0, 3.0)), "strict, as coded");
    }

    #[test]
    fn the_world_steps_and_is_not_won_at_the_start() {
        let mut sim = Simulation::for_trial(&GAME, &ParameterValue::Integer(25), None, 3).unwrap();
        for _ in 0..60 {
            assert!(!sim.step(ControlInput::keys(Keys::RIGHT)));
        }
        let (b, _) = sim.workpiece_pose(0);
        assert!(b.is_finite() && !reached_goal(b));
    }
}
