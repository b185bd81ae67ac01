//! The world a controller configuration runs in: the journal maze
//! ([`crate::games::journal_maze`]: its walls, start grid and materials) with the
//! configuration's robots, noise, object and goal. The sweeps, `/watch`'s custom worlds and
//! the headless trials build their scenes here; the journal maze's own file is the
//! VI+PF+OR configuration's, bit for bit (`shared/tests/journal_maze_file.rs`).

use crate::game::{robots_at, Goal, InputModel, Material, Materials, Scene, Shape, WinTest, Workpiece};
use crate::games::journal_maze::{start_grid, walls, WALL_MATERIAL};
use crate::visualization::Visualization;
use crate::Vec2;

use super::config::{ControllerConfig, Preset};

/// Control force of push mode in the original's units: Kp = 10 on a unit error. A unit
/// control input gives each robot this force, so the controller's u is given as
/// u / `PUSH_FORCE`.
pub const PUSH_FORCE: f32 = 10.0;

/// The journal maze at noise W, otherwise the VI+PF+OR configuration.
pub fn scene(noise: u32) -> Scene {
    scene_for(&ControllerConfig {
        noise_w: noise as f32,
        ..Preset::ViPfOr.config()
    })
}

/// The world a controller configuration ran in (C2, C3.10): its number and size of robots,
/// noise, robot damping, object shape, material, density and damping, start and goal.
pub fn scene_for(cfg: &ControllerConfig) -> Scene {
    Scene {
        walls: walls(),
        obstacles: vec![],
        robots: robots_at(
            start_grid(cfg.robot_count, cfg.robot_radius),
            cfg.robot_radius,
            PUSH_FORCE,
        ),
        workpieces: vec![Workpiece {
            shape: cfg.object.shape(),
            position: cfg.object_start,
            angle: 0.0,
            density: cfg.object_density,
            damping_box2d: cfg.object_damping,
        }],
        goals: vec![Goal {
            shape: Shape::Rect {
                half: Vec2::splat(cfg.goal_half),
            },
            position: cfg.goal_center,
        }],
        input: InputModel::Keyboard { ramp_ticks: 0 },
        noise_max_force: cfg.noise_w,
        win: WinTest::ObjectCentreInGoal { object: 0, goal: 0 },
        carriers: None,
        predation: None,
        visualization: Visualization::FullState,
        materials: Materials {
            robot_density: cfg.robot_density,
            robot_damping_box2d: cfg.robot_damping,
            robot: Material {
                friction: cfg.robot_friction,
                restitution: cfg.robot_restitution,
            },
            wall: WALL_MATERIAL,
            workpiece: Material {
                friction: cfg.object_friction,
                restitution: cfg.object_restitution,
            },
            box2d_mixing: true,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::config::ObjectShape;
    use crate::games::journal_maze::{DEFAULT_NOISE, HEXAGON_START, ROBOT_DENSITY, ROBOT_RADIUS};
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
        // Robot 95 at (6.0, 17.0) is ≈ 0.17 from the vertex (6.25, 16.8) (docs/original.md C2.3).
        assert!(nearest > 0.0, "a robot overlaps the hexagon: gap {nearest}");
        for r in &scene.robots {
            for w in &scene.walls {
                let gap = w.gap(r.position);
                let inside = (r.position - w.center).abs().cmplt(w.half).all();
                assert!(!inside && gap >= r.radius, "robot at {} touches wall {w:?}", r.position);
            }
        }
    }

    #[test]
    fn the_scene_is_won_exactly_when_the_centre_is_in_the_square() {
        // Put the hexagon just inside, then just outside, the tested square's left edge.
        for (x, won) in [(14.05, true), (13.95, false)] {
            let mut scene = scene(0);
            scene.workpieces[0].position = Vec2::new(x, 3.0);
            scene.robots.clear();
            let mut sim = Simulation::new(scene, 1);
            assert_eq!(sim.step(ControlInput::default()), won, "centre at x = {x}");
        }
    }

    #[test]
    fn configurations_change_the_world() {
        let vi = scene_for(&Preset::Vi.config());
        assert_eq!(vi.materials.robot_damping_box2d, 2.0);
        assert_eq!(vi.noise_max_force, 25.0);
        assert_eq!(vi.workpieces[0].density, 10.0);
        let bfs = scene_for(&Preset::BfsPfOr.config());
        assert_eq!(
            (bfs.workpieces[0].density, bfs.materials.workpiece.friction),
            (8.0, 2.0)
        );
        let square = scene_for(&ControllerConfig {
            object: ObjectShape::Square,
            robot_count: 20,
            ..Preset::ViPfOr.config()
        });
        assert_eq!(square.robots.len(), 20);
        assert_eq!(square.workpieces[0].shape, Shape::Rect { half: Vec2::splat(1.3) });
    }

    #[test]
    fn a_robot_has_the_original_mass_and_terminal_speed() {
        use crate::dynamics::box2d_terminal_speed;
        let mut scene = scene(0);
        scene.walls.clear();
        scene.workpieces.clear();
        scene.goals.clear();
        scene.win = WinTest::Never;
        scene.robots.truncate(1);
        let mut sim = Simulation::new(scene, 1);
        let mass = ROBOT_DENSITY * std::f32::consts::PI * ROBOT_RADIUS * ROBOT_RADIUS;
        assert!((sim.robot_mass(0) - 0.7069).abs() < 1e-4, "{}", sim.robot_mass(0));
        // Damping 1: a 1 s time constant, so 15 s to settle.
        for _ in 0..900 {
            sim.step(ControlInput::keys(Keys::RIGHT));
        }
        let original = box2d_terminal_speed(PUSH_FORCE, mass, 1.0);
        let v = sim.robot_velocity(0).x;
        assert!((v - original).abs() / original < 0.01, "{v} vs {original}");
    }
}
