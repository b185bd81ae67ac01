//! "Varying visualization" (docs/original.md P2.2): the maze, hexagon, goal and win test of
//! "Varying number", with 100 robots of radius 0.2 placed uniformly at random in the bottom-left
//! corridor, Brownian noise always on, and the visualisation mode as the parameter.
//!
//! Forces as the original: control 40·r²/0.25 = 6.4 per robot (terminal ≈ 4.24 units/s),
//! a 2 s ramp, and per robot per tick a noise force of magnitude U[0, 5] (up to 78 % of the
//! control force) in a uniform direction.

use crate::game::{robots_at, GameDefinition, InputModel, Materials, ParameterDomain, ParameterValue, Scene, WinTest};
use crate::games::maze;
use crate::rng::SimRng;
use crate::time::TICK_HZ;
use crate::visualization::Visualization;
use crate::Vec2;

pub const ROBOTS: u32 = 100;
pub const RADIUS: f32 = 0.2;
/// 40·r²/0.25 at r = 0.2.
pub const ROBOT_FORCE: f32 = 6.4;
pub const NOISE_MAX_FORCE: f32 = 5.0;

pub static GAME: GameDefinition = GameDefinition {
    name: "varying-visualization",
    title: "Varying visualization",
    parameter_label: "Visualization",
    how_to_play: &[
        "The arrow keys or W, A, S, D move every robot at once, in the same direction.",
        "Push the green hexagon through the maze into the goal circle.",
        "You may not see every robot: this game shows the swarm in one of four ways.",
        "The robots jiggle on their own (Brownian noise). The timer starts at your first key press.",
    ],
    science: &[
        "Watching every particle of a microscopic swarm can be impossible: a microscope may see only a blur, and photobleaching fades fluorescent markers.",
        "Each trial here shows the swarm in one of four ways: every robot, only the outline (convex hull), only the average position (mean), or the mean with an ellipse for the spread (variance).",
        "In the original site's 2013 data, players were fastest seeing only the mean (median 111 s) or the mean and variance (119 s) and slower seeing every robot (138 s), a lesson the original team used to build automatic controllers.",
    ],
    domain: ParameterDomain::Choice(&Visualization::NAMES),
    variants: &["original"],
    max_ticks: 15 * 60 * TICK_HZ,
    build,
};

/// Uniform start positions in x ∈ [0.7, 7.7], y ∈ [14.2, 19.2] (overlaps are pushed apart by
/// the physics on the first steps, as Box2D did).
pub fn start_positions(layout: &mut SimRng) -> Vec<Vec2> {
    (0..ROBOTS)
        .map(|_| Vec2::new(layout.range_f32(0.7, 7.7), layout.range_f32(14.2, 19.2)))
        .collect()
}

fn build(value: &ParameterValue, _variant: &str, layout: &mut SimRng) -> Scene {
    let ParameterValue::Choice(mode) = value else {
        unreachable!("the domain check admits only mode names")
    };
    let visualization = Visualization::from_name(mode).expect("the domain holds only known modes");
    Scene {
        walls: maze::s_maze(),
        robots: robots_at(start_positions(layout), RADIUS, ROBOT_FORCE),
        workpieces: vec![maze::hexagon()],
        goals: vec![maze::maze_goal()],
        input: InputModel::Keyboard {
            ramp_ticks: 2 * TICK_HZ,
        },
        noise_max_force: NOISE_MAX_FORCE,
        carriers: None,
        win: WinTest::ObjectInGoal { object: 0, goal: 0 },
        visualization,
        materials: Materials::SWARMCONTROL,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Simulation;

    #[test]
    fn each_mode_gives_the_same_physics_and_its_own_visualization() {
        let mut hashes = Vec::new();
        for name in Visualization::NAMES {
            let scene = GAME.scene(&ParameterValue::Choice(name.into()), None, 77).unwrap();
            assert_eq!(scene.visualization.name(), name);
            assert_eq!(scene.robots.len(), 100);
            let mut sim = Simulation::new(scene, 77);
            for _ in 0..120 {
                sim.step(Default::default());
            }
            hashes.push(sim.state_hash());
        }
        assert!(
            hashes.windows(2).all(|w| w[0] == w[1]),
            "the mode must not change the physics"
        );
    }

    #[test]
    fn robots_start_in_the_corridor_and_noise_moves_them_without_input() {
        let scene = GAME.scene(&ParameterValue::Choice("mean".into()), None, 5).unwrap();
        for r in &scene.robots {
            assert!((0.7..7.7).contains(&r.position.x) && (14.2..19.2).contains(&r.position.y));
        }
        let start: Vec<Vec2> = scene.robots.iter().map(|r| r.position).collect();
        let mut sim = Simulation::new(scene, 5);
        for _ in 0..60 {
            sim.step(Default::default());
        }
        let moved = (0..100)
            .filter(|&i| (sim.robot_position(i) - start[i]).length() > 0.01)
            .count();
        assert!(moved > 90, "Brownian noise is always on: {moved} of 100 moved");
    }

    #[test]
    fn different_seeds_lay_out_different_swarms() {
        let a = GAME.scene(&ParameterValue::Choice("mean".into()), None, 1).unwrap();
        let b = GAME.scene(&ParameterValue::Choice("mean".into()), None, 2).unwrap();
        assert_ne!(a.robots[0].position, b.robots[0].position);
    }
}
