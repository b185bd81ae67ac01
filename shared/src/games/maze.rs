//! Pieces of the original's world shared by several games: the outer frame, the S-maze, the hexagon
//! and the maze goal (docs/original.md P1.1 and P2.1). Coordinates are world units on the 20 × 20
//! field, origin top-left, +y down.

use crate::dynamics::OBJECT_DAMPING_BOX2D;
use crate::game::{Goal, Shape, Wall, Workpiece};
use crate::Vec2;

/// Half thickness of every wall (`obsThick` = 1/5).
pub const WALL_HALF: f32 = 0.2;

/// The four border walls; the free interior is x, y ∈ [0.4, 19.6].
pub fn outer_frame() -> Vec<Wall> {
    let h = WALL_HALF;
    vec![
        Wall {
            center: Vec2::new(10.0, 20.0 - h),
            half: Vec2::new(10.0, h),
        },
        Wall {
            center: Vec2::new(10.0, h),
            half: Vec2::new(10.0, h),
        },
        Wall {
            center: Vec2::new(h, 10.0),
            half: Vec2::new(h, 10.0),
        },
        Wall {
            center: Vec2::new(20.0 - h, 10.0),
            half: Vec2::new(h, 10.0),
        },
    ]
}

/// The outer frame plus the two bars of the S-maze: bottom → middle corridor through the
/// right-hand opening x ∈ [15, 19.6], middle → top through the left-hand x ∈ [0.4, 5].
pub fn s_maze() -> Vec<Wall> {
    let mut walls = outer_frame();
    walls.push(Wall {
        center: Vec2::new(25.0, 6.66),
        half: Vec2::new(20.0, WALL_HALF),
    });
    walls.push(Wall {
        center: Vec2::new(-5.0, 13.33),
        half: Vec2::new(20.0, WALL_HALF),
    });
    walls
}

/// The green hexagon: circumradius 2, pointy left and right, density 1, at its start (10, 16.5).
pub fn hexagon() -> Workpiece {
    Workpiece {
        shape: Shape::regular_polygon(6, 2.0),
        position: Vec2::new(10.0, 16.5),
        angle: 0.0,
        density: 1.0,
        damping_box2d: OBJECT_DAMPING_BOX2D,
    }
}

/// The goal circle of the maze games: radius 3 at (17, 3.35), in the top corridor.
pub fn maze_goal() -> Goal {
    Goal {
        shape: Shape::Circle { radius: 3.0 },
        position: Vec2::new(17.0, 3.35),
    }
}
