//! The world of the two block games, "Varying noise" (the original's pyramid building) and "Varying
//! control" (docs/original.md P2.3, P2.4): the outer frame, a short wall across the middle, six
//! square blocks below it and a pyramid of goal squares sitting on top of it.

use crate::dynamics::OBJECT_DAMPING_BOX2D;
use crate::game::{Goal, Shape, Wall, Workpiece};
use crate::games::maze;
use crate::Vec2;

/// Half size of a block (1 × 1 squares).
pub const BLOCK_HALF: f32 = 0.5;
pub const BLOCK_DENSITY: f32 = 5.0;
/// Half size of a goal square; a goal is covered when a block's box contains it.
pub const GOAL_HALF: f32 = 0.2;
/// The goals are drawn this many times their size (the original's 2.2×, 0.88 units).
pub const GOAL_DRAW_SCALE: f32 = 2.2;

/// The six goals of the full pyramid, apex first: three rows resting on the short wall.
pub const SIX_GOALS: [(f32, f32); 6] = [
    (10.0, 7.2),
    (9.5, 8.2),
    (10.5, 8.2),
    (9.0, 9.2),
    (10.0, 9.2),
    (11.0, 9.2),
];
/// The three goals of "Varying control" (the original found six "frustrating").
pub const THREE_GOALS: [(f32, f32); 3] = [(10.0, 8.2), (9.5, 9.2), (10.5, 9.2)];

/// The frame plus the short wall x ∈ [6, 14], y ∈ [9.8, 10.2].
pub fn walls() -> Vec<Wall> {
    let mut walls = maze::outer_frame();
    walls.push(Wall {
        center: Vec2::new(10.0, 10.0),
        half: Vec2::new(4.0, maze::WALL_HALF),
    });
    walls
}

/// Six blocks in a row below the wall, at (4.5 + 2i, 15).
pub fn blocks() -> Vec<Workpiece> {
    (0..6)
        .map(|i| Workpiece {
            shape: Shape::Rect {
                half: Vec2::splat(BLOCK_HALF),
            },
            position: Vec2::new(4.5 + 2.0 * i as f32, 15.0),
            angle: 0.0,
            density: BLOCK_DENSITY,
            damping_box2d: OBJECT_DAMPING_BOX2D,
        })
        .collect()
}

pub fn goals(centres: &[(f32, f32)]) -> Vec<Goal> {
    centres
        .iter()
        .map(|&(x, y)| Goal {
            shape: Shape::Rect {
                half: Vec2::splat(GOAL_HALF),
            },
            position: Vec2::new(x, y),
        })
        .collect()
}

/// `n` robots in rows of four, 1.2 apart, from (8, 4): above the wall, the blocks below it.
pub fn robot_grid(n: u32) -> Vec<Vec2> {
    (0..n)
        .map(|i| Vec2::new(8.0 + 1.2 * (i % 4) as f32, 4.0 + 1.2 * (i / 4) as f32))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::game::ParameterValue;
    use crate::games::{varying_control, varying_noise};
    use crate::input::ControlInput;
    use crate::sim::Simulation;

    /// The varying-noise scene (no noise) with block i placed at `place(i)`.
    fn placed(place: impl Fn(usize) -> Option<Vec2>) -> Simulation {
        let mut scene = varying_noise::GAME.scene(&ParameterValue::Integer(0), None, 1).unwrap();
        for (i, block) in scene.workpieces.iter_mut().enumerate() {
            if let Some(p) = place(i) {
                block.position = p;
            }
        }
        Simulation::new(scene, 1)
    }

    #[test]
    fn six_blocks_on_the_six_goals_win_and_five_do_not() {
        let goal = |i: usize| Vec2::new(SIX_GOALS[i].0, SIX_GOALS[i].1);
        // Each block exactly on its goal (the physics separates touching blocks a little,
        // well within the 0.3 slack).
        let mut sim = placed(|i| Some(goal(i)));
        assert!(sim.step(ControlInput::default()), "all six covered");
        let mut sim = placed(|i| (i != 2).then(|| goal(i)));
        sim.step(ControlInput::default());
        assert!(!sim.is_won());
        let cover = sim.block_cover();
        assert_eq!(cover.goals.iter().filter(|g| **g).count(), 5);
        assert!(!cover.robots[2], "the block left below the wall covers nothing");
    }

    #[test]
    fn a_block_off_by_more_than_the_slack_does_not_cover() {
        // A goal's half is 0.2 and a block's 0.5: the block's centre may be 0.3 off.
        let goal = |i: usize| Vec2::new(SIX_GOALS[i].0, SIX_GOALS[i].1);
        let sim = placed(|i| {
            Some(if i == 0 {
                goal(0) + Vec2::new(0.35, 0.0)
            } else {
                goal(i)
            })
        });
        assert!(!sim.block_cover().goals[0]);
        let sim = placed(|i| {
            Some(if i == 0 {
                goal(0) + Vec2::new(0.25, 0.0)
            } else {
                goal(i)
            })
        });
        assert!(sim.block_cover().goals[0]);
    }

    #[test]
    fn the_mouse_controllers_pull_push_and_steer_the_swarm() {
        let mean = |sim: &Simulation| sim.swarm_moments().unwrap().mean;
        let run = |name: &str, pointer: Vec2| {
            let scene = varying_control::GAME
                .scene(&ParameterValue::Choice(name.into()), None, 1)
                .unwrap();
            let mut sim = Simulation::new(scene, 1);
            let start = mean(&sim);
            for _ in 0..30 {
                sim.step(ControlInput::pointer(pointer));
            }
            (start, mean(&sim))
        };
        // The grid's mean is (9.8, 5.8); the pointer 3 units to its left.
        let left = Vec2::new(6.8, 5.8);
        let (start, end) = run("attractive", left);
        assert!(
            end.x < start.x - 0.5,
            "attractive pulls toward the pointer: {start} → {end}"
        );
        let (start, end) = run("repulsive", left);
        assert!(end.x > start.x + 0.5, "repulsive pushes away: {start} → {end}");
        // Global: the direction from the field's centre, wherever the robots are.
        let (start, end) = run("global", Vec2::new(10.0, 2.0));
        assert!(
            end.y < start.y - 0.5 && (end.x - start.x).abs() < 0.1,
            "global moves up: {start} → {end}"
        );
        // Button up: no force at all.
        let scene = varying_control::GAME
            .scene(&ParameterValue::Choice("global".into()), None, 1)
            .unwrap();
        let mut sim = Simulation::new(scene, 1);
        let before = sim.state_hash();
        sim.step(ControlInput::default());
        let mut still = Simulation::new(
            varying_control::GAME
                .scene(&ParameterValue::Choice("global".into()), None, 1)
                .unwrap(),
            1,
        );
        still.step(ControlInput::keys(crate::input::Keys::RIGHT));
        assert_eq!(sim.state_hash(), still.state_hash(), "keys do nothing in a mouse game");
        assert_ne!(before, sim.state_hash(), "the tick still counts");
    }
}
