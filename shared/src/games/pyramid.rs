//! The world of the two block games, "Varying noise" (the original's pyramid building) and
//! "Varying control" (spec §2.3, §2.4): the outer frame, a short wall across the middle,
//! six square blocks below it and a pyramid of goal squares sitting on top of it.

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
