//! The field's palette judged as players see it (tests only): every pair of things a player
//! must tell apart stays apart for typical vision and for protanopes, deuteranopes and
//! tritanopes (simulated, [`crate::colour`]); the lines and shapes that carry the game have
//! 3:1 contrast on the field (WCAG 1.4.11); the text drawn on the canvas has 4.5:1, or 3:1
//! where it is large (WCAG 1.4.3).
//!
//! The original changed its palette after testing with a colour-blindness filter (docs/original.md P3);
//! this keeps its blue robots, green object and goals and grey walls, and checks them.

use super::controller::{BAND_MAX, BAND_MIN, FIELD, VARIANCE};
use super::hud::{BAR_BACKGROUND, BAR_FILL, TARGET_MARK};
use super::overlay::{CALL_TO_ACTION, LABEL_BACKGROUND, OVERLAY};
use super::pointer::CURSOR;
use super::swarm::{CARRIED_FOOD, ROBOT_EDGE, ROBOT_FILL, ROBOT_MARKED, SWARM_OUTLINE, SWARM_SUMMARY};
use super::{BACKGROUND, GOAL, GOAL_TAKEN, INK, OBJECT_EDGE, OBJECT_FILL, WALL};
use crate::colour::{contrast, difference, parse, Rgba, Vision};

/// Least CIEDE2000 difference between two things a player must tell apart, for every
/// vision. About 1 is just noticeable between two large patches side by side; robots are
/// a few pixels across and move, so the bar is far higher. The original's blue robots and
/// grey walls, the closest pair the game needs, are 18.5 apart for tritanopes.
const MIN_APART: f64 = 15.0;

fn colour(css: &str) -> Rgba {
    parse(css).unwrap_or_else(|e| panic!("{e}"))
}

/// `css` as it ends up on the field: composited over the field's background if translucent.
fn on_field(css: &str) -> Rgba {
    colour(css).over(colour(BACKGROUND))
}

#[test]
fn what_players_tell_apart_stays_apart_for_every_vision() {
    let pairs = [
        ("robot", ROBOT_FILL, "object", OBJECT_FILL),
        ("robot", ROBOT_FILL, "goal", GOAL),
        ("robot", ROBOT_FILL, "wall", WALL),
        ("object", OBJECT_FILL, "wall", WALL),
        ("robot", ROBOT_FILL, "robot on a goal / carrier", ROBOT_MARKED),
        ("goal", GOAL, "goal taken", GOAL_TAKEN),
        ("block", OBJECT_FILL, "block on a goal", GOAL_TAKEN),
        ("carried food", CARRIED_FOOD, "carrier", ROBOT_MARKED),
        ("hull / ellipse", SWARM_OUTLINE, "object", OBJECT_FILL),
        ("hull / ellipse", SWARM_OUTLINE, "goal", GOAL),
        ("hull / ellipse", SWARM_OUTLINE, "wall", WALL),
        ("hull / ellipse", SWARM_OUTLINE, "mean disc", SWARM_SUMMARY),
        ("food bar", BAR_FILL, "bar background", BAR_BACKGROUND),
        ("food bar", BAR_FILL, "90 % mark", TARGET_MARK),
        ("variance (watch)", VARIANCE, "upper threshold", BAND_MAX),
        ("variance (watch)", VARIANCE, "lower threshold", BAND_MIN),
        ("upper threshold", BAND_MAX, "lower threshold", BAND_MIN),
        ("potential field", FIELD, "variance (watch)", VARIANCE),
        ("potential field", FIELD, "upper threshold", BAND_MAX),
        ("potential field", FIELD, "lower threshold", BAND_MIN),
    ];
    let mut failures = Vec::new();
    for (a_name, a, b_name, b) in pairs {
        for vision in Vision::ALL {
            let d = difference(on_field(a), on_field(b), vision);
            if d < MIN_APART {
                failures.push(format!("{a_name} {a} vs {b_name} {b}, {vision:?}: {d:.1}"));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "closer than CIEDE2000 {MIN_APART}:\n{}",
        failures.join("\n")
    );
}

#[test]
fn everything_on_the_field_stands_out_from_it_for_every_vision() {
    // A goal already taken fades on purpose (what is left to do stands out); the light
    // fills of marked robots and of the mean disc are edged in ROBOT_EDGE / ROBOT_FILL.
    for (name, css) in [
        ("robot edge", ROBOT_EDGE),
        ("robot", ROBOT_FILL),
        ("object", OBJECT_FILL),
        ("goal", GOAL),
        ("wall", WALL),
        ("hull / ellipse", SWARM_OUTLINE),
        ("cursor", CURSOR),
    ] {
        for vision in Vision::ALL {
            let d = difference(on_field(css), colour(BACKGROUND), vision);
            assert!(d >= MIN_APART, "{name} {css} on the field, {vision:?}: {d:.1}");
        }
    }
}

#[test]
fn the_shapes_that_carry_the_game_have_three_to_one_contrast() {
    let field = colour(BACKGROUND);
    for (name, css) in [
        ("robot edge", ROBOT_EDGE),
        ("object", OBJECT_FILL),
        ("object edge", OBJECT_EDGE),
        ("goal", GOAL),
        ("wall", WALL),
        ("hull / ellipse", SWARM_OUTLINE),
        ("mean disc edge", ROBOT_FILL),
        ("cursor", CURSOR),
        ("variance (watch)", VARIANCE),
        ("upper threshold", BAND_MAX),
        ("lower threshold", BAND_MIN),
        ("potential field", FIELD),
    ] {
        let ratio = contrast(on_field(css), field);
        assert!(ratio >= 3.0, "{name} {css}: {ratio:.2}:1 on {BACKGROUND}");
    }
}

#[test]
fn text_on_the_canvas_passes_wcag_aa() {
    let field = colour(BACKGROUND);
    let label = colour(LABEL_BACKGROUND).over(field);
    // (what, text colour, background, least ratio): 4.5 for text under 24 px (18.66 px
    // bold), 3 for large text.
    let mut cases = vec![
        ("timer and food count", colour(INK), field, 4.5),
        ("overview and /watch labels", colour(INK), label, 4.5),
        ("the call to start", colour(CALL_TO_ACTION), label, 4.5),
        ("\"Goal\" (bold 20 px)", colour(GOAL), field, 3.0),
    ];
    // The pause and end lines (bold 20–32 px) lie over the greyed scene, whatever is under.
    for (under, css) in [
        ("field", BACKGROUND),
        ("wall", WALL),
        ("robot", ROBOT_FILL),
        ("robot edge", ROBOT_EDGE),
        ("object", OBJECT_FILL),
        ("cursor", CURSOR),
    ] {
        let greyed = colour(OVERLAY).over(colour(css));
        cases.push((under, colour("black"), greyed, 3.0));
    }
    for (what, text, background, least) in cases {
        let ratio = contrast(text, background);
        assert!(ratio >= least, "{what}: {ratio:.2}:1, needs {least}:1");
    }
}
