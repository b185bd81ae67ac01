//! The journal maze (spec `automatic-controller.md` §2): the world in which the automatic
//! controller of "Steering a Particle Swarm Using Global Inputs and Swarm Statistics" pushed
//! a hexagon through an S-maze, built as a scene so the controller and the sweeps can run
//! it. It is not a player experiment and is not listed in [`crate::games::all`].
//!
//! As in the original (`RegionBasedBlockPushing_Complete.html`, blob `69113b9`): the walls of
//! §2.2 with their half-extents, frames included; 100 robots of radius 0.15 on the start grid
//! of §2.3; the hexagon of §2.4 (circumradius 1.5, pointy left and right, density 6, linear
//! and angular damping 1) at (7, 15.5); Brownian noise W (the parameter, default 5), a force
//! of magnitude U[0, W) in a uniform direction per robot per tick.
//!
//! Where the engine cannot say what the original did (each is a fixed property of
//! [`crate::sim`] or [`crate::dynamics`], shared by every game):
//! * **Robot density and damping.** The engine gives every robot density 1 and Box2D damping
//!   10; the original had density 10 (mass 0.707) and damping 1. What the swarm's motion
//!   depends on in this overdamped regime is the drag per unit velocity (m·c): it sets both
//!   the terminal speed under the control force and the long-run spread under the noise. So
//!   every force of the original, control and noise alike, is multiplied by
//!   [`FORCE_SCALE`] (≈ 1.18), which gives the original's terminal speed; the velocity time
//!   constant stays the engine's (≈ 0.1 s instead of ≈ 1 s), and collisions see a robot ten
//!   times lighter, so robots push the hexagon with their force, not their momentum.
//! * **Materials.** The engine has one material (friction 0.5, restitution 0.2, rapier's
//!   averaging rules); the original had robots 2 / 0.5, walls 0.5 / 0.25, hexagon 0.8 / 0.2,
//!   mixed as √(f1·f2) and max(e1, e2) (robot–robot friction 2, robot–hexagon 1.265).
//! * **Win test.** The original won when the hexagon's *centre* entered the 4 × 4 square
//!   centred (16, 3) ([`reached_goal`]). The engine's [`WinTest::ObjectInGoal`] asks for the
//!   object's bounding box inside the goal's, so the scene's goal is that square grown by
//!   the hexagon's half-extents at angle 0 ([`win_box_half`]): the same test at angles
//!   k·60°, off by at most 0.2 units in between (the box is 3.0 × 2.6 at 0°, 2.6 × 3.0 at
//!   30°). The controller and the sweeps should test [`reached_goal`] on the centre.
//! * **Integration.** Rapier, not Box2DWeb 2.1a: damping is translated (see
//!   [`crate::dynamics`]), but solver iterations, sleeping and restitution thresholds differ.
//! * **Input.** The keyboard model is a placeholder until the controller drives the swarm; a
//!   unit input is the controller's push force (Kp = 10 on a unit error) times
//!   [`FORCE_SCALE`].

use crate::dynamics::{box2d_terminal_speed, ROBOT_DAMPING_BOX2D};
use crate::game::{
    robots_at, GameDefinition, Goal, InputModel, ParameterDomain, ParameterValue, Scene, Shape, Wall, WinTest,
    Workpiece,
};
use crate::rng::SimRng;
use crate::time::TICK_HZ;
use crate::visualization::Visualization;
use crate::Vec2;

/// Number of robots of the table's runs.
pub const ROBOTS: u32 = 100;
/// Robot radius (`robotrad`).
pub const ROBOT_RADIUS: f32 = 0.15;
/// The original's robot density and damping, for the force scale.
pub const ORIGINAL_ROBOT_DENSITY: f32 = 10.0;
pub const ORIGINAL_ROBOT_DAMPING: f32 = 1.0;
/// The engine's robot density (`sim::ROBOT_DENSITY`, private there; a test checks it).
const ENGINE_ROBOT_DENSITY: f32 = 1.0;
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
/// Control force of push mode in the original's units: Kp = 10 on a unit error.
pub const PUSH_FORCE: f32 = 10.0;

pub static GAME: GameDefinition = GameDefinition {
    name: "journal-maze",
    title: "Journal maze (automatic controller)",
    parameter_label: "Brownian noise W",
    how_to_play: &[
        "This world is driven by the automatic controller, not by a player.",
        "The swarm pushes the hexagon through the S-maze into the square goal at the top right.",
    ],
    science: &[
        "The world of the journal paper's simulations: 100 small robots, one hexagon, an S-shaped maze, random kicks of strength W.",
    ],
    domain: ParameterDomain::Integer { min: 0, max: 25, step: 1 },
    variants: &["original"],
    // The original's timeout: 1000 s.
    max_ticks: 1000 * TICK_HZ,
    build,
};

/// Factor on every force of the original so the engine's robot (mass π·r², damping 10)
/// reaches the original's terminal speed (mass 10·π·r², damping 1): ≈ 1.18.
pub fn force_scale() -> f32 {
    let area = std::f32::consts::PI * ROBOT_RADIUS * ROBOT_RADIUS;
    let original = box2d_terminal_speed(1.0, ORIGINAL_ROBOT_DENSITY * area, ORIGINAL_ROBOT_DAMPING);
    let engine = box2d_terminal_speed(1.0, ENGINE_ROBOT_DENSITY * area, ROBOT_DAMPING_BOX2D);
    original / engine
}

/// [`force_scale`] as a constant: (59/60)/(10·A) ÷ (50/60)/(10·A) = 59/50 = 1.18 exactly.
pub const FORCE_SCALE: f32 = 1.18;

/// The static bodies of §2.2: four frames and the two maze bars, as `SetAsBox(hx, hy)`.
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

/// The start grid of §2.3: rows of floor(5/(2r)) = 16 from (1.5, 18.5), spaced 2r, upward.
pub fn start_positions(n: u32) -> Vec<Vec2> {
    let row = (5.0 / (2.0 * ROBOT_RADIUS)) as u32;
    let step = 2.0 * ROBOT_RADIUS;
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

/// Half-extents of the scene's goal box: the goal square grown by the hexagon's bounding
/// half-extents at angle 0 (1.5 and 1.5·sin 60°).
pub fn win_box_half() -> Vec2 {
    let Shape::Polygon { vertices } = Shape::regular_polygon(6, HEXAGON_RADIUS) else {
        unreachable!("a regular polygon is a polygon")
    };
    let extent = vertices.iter().fold(Vec2::ZERO, |m, v| m.max(v.abs()));
    Vec2::splat(GOAL_HALF) + extent
}

/// The scene at noise W.
pub fn scene(noise: u32) -> Scene {
    Scene {
        walls: walls(),
        robots: robots_at(start_positions(ROBOTS), ROBOT_RADIUS, PUSH_FORCE * FORCE_SCALE),
        workpieces: vec![hexagon()],
        goals: vec![Goal {
            shape: Shape::Rect { half: win_box_half() },
            position: GOAL_CENTER,
        }],
        input: InputModel::Keyboard { ramp_ticks: 0 },
        noise_max_force: noise as f32 * FORCE_SCALE,
        win: WinTest::ObjectInGoal { object: 0, goal: 0 },
        carriers: None,
        visualization: Visualization::FullState,
    }
}

fn build(value: &ParameterValue, _variant: &str, _layout: &mut SimRng) -> Scene {
    let ParameterValue::Integer(noise) = *value else {
        unreachable!("the domain check admits only integers")
    };
    scene(noise)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::{ControlInput, Keys};
    use crate::sim::Simulation;

    /// Distance from `p` to a convex polygon's boundary, negative inside.
    fn signed_distance(p: Vec2, vertices: &[Vec2]) -> f32 {
        let mut dist = f32::INFINITY;
        let mut inside = true;
        for (k, &a) in vertices.iter().enumerate() {
            let b = vertices[(k + 1) % vertices.len()];
            let (e, w) = (b - a, p - a);
            let t = (w.dot(e) / e.length_squared()).clamp(0.0, 1.0);
            dist = dist.min((w - e * t).length());
            inside &= e.perp_dot(w) >= 0.0;
        }
        if inside {
            -dist
        } else {
            dist
        }
    }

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
        assert!((scene.noise_max_force - 5.0 * FORCE_SCALE).abs() < 1e-6);
    }

    #[test]
    fn no_robot_overlaps_the_hexagon_or_a_wall() {
        let scene = scene(DEFAULT_NOISE);
        let Shape::Polygon { vertices } = &scene.workpieces[0].shape else {
            panic!("the hexagon is a polygon")
        };
        let hex: Vec<Vec2> = vertices.iter().map(|v| *v + HEXAGON_START).collect();
        let nearest = scene
            .robots
            .iter()
            .map(|r| signed_distance(r.position, &hex) - r.radius)
            .fold(f32::INFINITY, f32::min);
        // Robot 95 at (6.0, 17.0) is ≈ 0.17 from the vertex (6.25, 16.8) (spec §2.3).
        assert!(nearest > 0.0, "a robot overlaps the hexagon: gap {nearest}");
        for r in &scene.robots {
            for w in &scene.walls {
                let gap = ((r.position - w.center).abs() - w.half).max(Vec2::ZERO).length();
                let inside = (r.position - w.center).abs().cmplt(w.half).all();
                assert!(!inside && gap >= r.radius, "robot at {} touches wall {w:?}", r.position);
            }
        }
    }

    #[test]
    fn goal_tests() {
        assert!(reached_goal(Vec2::new(16.0, 3.0)));
        assert!(reached_goal(Vec2::new(14.1, 4.9)));
        assert!(!reached_goal(Vec2::new(13.9, 3.0)));
        let half = win_box_half();
        assert!((half - Vec2::new(3.5, 2.0 + 1.5 * 3f32.sqrt() / 2.0)).length() < 1e-5);
    }

    #[test]
    fn force_scale_gives_the_original_terminal_speed() {
        assert!((force_scale() - FORCE_SCALE).abs() < 1e-5, "{}", force_scale());
        // A lone robot under the scaled unit force reaches the original's terminal speed,
        // which also checks the engine's robot density assumed here.
        let mut scene = scene(0);
        scene.walls.clear();
        scene.workpieces.clear();
        scene.goals.clear();
        scene.win = WinTest::Never;
        scene.robots.truncate(1);
        scene.robots[0].max_force = FORCE_SCALE;
        let mut sim = Simulation::new(scene, 1);
        let area = std::f32::consts::PI * ROBOT_RADIUS * ROBOT_RADIUS;
        assert!((sim.robot_mass(0) - ENGINE_ROBOT_DENSITY * area).abs() < 1e-5);
        for _ in 0..120 {
            sim.step(ControlInput::keys(Keys::RIGHT));
        }
        let original = box2d_terminal_speed(1.0, ORIGINAL_ROBOT_DENSITY * area, ORIGINAL_ROBOT_DAMPING);
        let v = sim.robot_velocity(0).x;
        assert!((v - original).abs() / original < 0.02, "{v} vs {original}");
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
