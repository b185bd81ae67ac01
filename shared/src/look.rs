//! How the game field looks, the original's look: the colours, line widths and labels that
//! the browser's canvas renderer (`client/src/render/`) and the server's still pictures of
//! a scene (the landing page's start scenes, `check-experiment`'s panels) both draw with,
//! so a still and the live drawing that replaces it look the same. Colours are CSS colour
//! strings, as both take them.

use crate::game::{Goal, Scene, WinTest};
use crate::games::pyramid::GOAL_DRAW_SCALE;

pub const BACKGROUND: &str = "#EEEEEE";
pub const WALL: &str = "rgb(95,96,98)";
/// A goal's outline, and its label.
pub const GOAL: &str = "green";
/// A goal with a robot on it (robot positioning), a block covering a goal (pyramids).
pub const GOAL_TAKEN: &str = "lightgreen";
pub const OBJECT_FILL: &str = "green";
pub const OBJECT_EDGE: &str = "darkgreen";
pub const ROBOT_FILL: &str = "blue";
pub const ROBOT_EDGE: &str = "rgb(50,50,255)";
/// The width of goal outlines, object edges and robot edges, in the field's drawing pixels
/// (30 per world unit, [`FIELD_PX_PER_UNIT`]).
pub const LINE_PX: f64 = 2.0;
/// Drawing pixels per world unit of the original's 600 px field.
pub const FIELD_PX_PER_UNIT: f64 = 30.0;
/// The field's side in world units (600 px at 30 per unit).
pub const FIELD_UNITS: f64 = 20.0;
/// The field's side in drawing pixels: the canvas's own size, which the pages give it and
/// the renderer draws in.
pub const FIELD_PX: u32 = (FIELD_UNITS * FIELD_PX_PER_UNIT) as u32;

/// The goals' label, bold, this many drawing pixels high.
pub const GOAL_LABEL_PX: f64 = 20.0;

/// How much larger than its shape a goal is drawn: the pyramids' small goal squares 2.2×,
/// as the original did, so they show around a block.
pub fn goal_draw_scale(scene: &Scene) -> f32 {
    if scene.win == WinTest::BlocksCoverGoals {
        GOAL_DRAW_SCALE
    } else {
        1.0
    }
}

/// The word on big goals: "Home" where food is brought or prey rescued, else "Goal".
pub fn goal_label(scene: &Scene) -> &'static str {
    if scene.carriers.is_some() || scene.predation.is_some() {
        "Home"
    } else {
        "Goal"
    }
}

/// Whether a goal is big enough to hold its label (robot positioning's dots are not).
pub fn goal_is_labelled(goal: &Goal) -> bool {
    goal.shape.reach() >= 1.5
}
