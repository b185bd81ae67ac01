//! Pieces of the original's world that tests and tools name: the outer frame, the S-maze, the
//! hexagon and the maze goal (docs/original.md P1.1 and P2.1), read from the Varying number
//! file, their one source of truth. Coordinates are world units on the 20 × 20 field, origin
//! top-left, +y down.

use crate::game::{Goal, ParameterValue, Scene, Wall, Workpiece};
use crate::games::varying_number;

fn scene() -> Scene {
    varying_number::GAME
        .scene(&ParameterValue::Integer(1), None, 1)
        .expect("level 1 is in the domain")
}

/// The four border walls (the file's first four); the free interior is x, y ∈ [0.4, 19.6].
pub fn outer_frame() -> Vec<Wall> {
    scene().walls[..4].to_vec()
}

/// The outer frame plus the two bars of the S-maze: bottom → middle corridor through the
/// right-hand opening x ∈ [15, 19.6], middle → top through the left-hand x ∈ [0.4, 5].
pub fn s_maze() -> Vec<Wall> {
    scene().walls
}

/// The green hexagon: circumradius 2, pointy left and right, density 1, at its start (10, 16.5).
pub fn hexagon() -> Workpiece {
    scene().workpieces.remove(0)
}

/// The goal circle of the maze games: radius 3 at (17, 3.35), in the top corridor.
pub fn maze_goal() -> Goal {
    scene().goals.remove(0)
}
