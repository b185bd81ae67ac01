//! A still picture of a scene: what the game's canvas draws on a trial's first frame
//! (the colours, line widths and labels of `swarm_core::look`; every robot, as the
//! full-state view shows them), as SVG. The landing page shows it until the wasm draws the
//! live preview over it (`/preview/GAME`), and `check-experiment` draws its panels with it.

use maud::{html, Markup};
use swarm_core::game::{Scene, Shape};
use swarm_core::look;
use swarm_core::Vec2;

use crate::svg::{px, Fixed};

/// The scene's 20 × 20 field at `scale` px per world unit, from (0, 0).
pub fn field(scene: &Scene, scale: f64) -> Markup {
    let at = |v: f32| px(f64::from(v) * scale);
    // Line widths and the label are in the canvas's drawing pixels (30 per unit).
    let line = Fixed(look::LINE_PX * scale / look::FIELD_PX_PER_UNIT, 2);
    let label = Fixed(look::GOAL_LABEL_PX * scale / look::FIELD_PX_PER_UNIT, 1);
    let goal_scale = look::goal_draw_scale(scene);
    let side = px(look::FIELD_UNITS * scale);
    html! {
        rect x="0" y="0" width=(side) height=(side) fill=(look::BACKGROUND) {}
        g fill="none" stroke=(look::GOAL) stroke-width=(line) {
            @for goal in &scene.goals { (shape(&goal.shape.scaled(goal_scale), goal.position, 0.0, scale)) }
        }
        g fill=(look::GOAL) font-family="sans-serif" font-weight="bold" font-size=(label) text-anchor="middle" dominant-baseline="central" {
            @for goal in scene.goals.iter().filter(|g| look::goal_is_labelled(g)) {
                text x=(at(goal.position.x)) y=(at(goal.position.y)) { (look::goal_label(scene)) }
            }
        }
        g fill=(look::WALL) {
            @for wall in &scene.walls { (shape(&Shape::Rect { half: wall.half }, wall.center, 0.0, scale)) }
            @for obstacle in &scene.obstacles { (polygon(obstacle, Vec2::ZERO, (0.0, 1.0), scale)) }
        }
        g fill=(look::OBJECT_FILL) stroke=(look::OBJECT_EDGE) stroke-width=(line) stroke-linejoin="round" {
            @for piece in &scene.workpieces { (shape(&piece.shape, piece.position, piece.angle, scale)) }
        }
        g fill=(look::ROBOT_FILL) stroke=(look::ROBOT_EDGE) stroke-width=(line) {
            @for robot in &scene.robots {
                circle class="robot" cx=(at(robot.position.x)) cy=(at(robot.position.y)) r=(at(robot.radius)) {}
            }
        }
    }
}

/// The field alone as an SVG file, in the canvas's 600 drawing pixels (scaled by whoever
/// shows it), named for assistive technology.
pub fn still(scene: &Scene, name: &str) -> Markup {
    let side = look::FIELD_UNITS * look::FIELD_PX_PER_UNIT;
    html! {
        svg xmlns="http://www.w3.org/2000/svg" viewBox={ "0 0 " (side) " " (side) } width=(side) height=(side) role="img" {
            title { (name) }
            (field(scene, look::FIELD_PX_PER_UNIT))
        }
    }
}

fn shape(s: &Shape, position: Vec2, angle: f32, scale: f64) -> Markup {
    // Drawing only, not the simulation: the platform's trigonometry is fine here.
    let turn = angle.sin_cos();
    let at = |v: f32| px(f64::from(v) * scale);
    html! {
        @match s {
            Shape::Circle { radius } => { circle cx=(at(position.x)) cy=(at(position.y)) r=(at(*radius)) {} }
            Shape::Rect { half } => {
                @let corners = [(-half.x, -half.y), (half.x, -half.y), (half.x, half.y), (-half.x, half.y)];
                (polygon(&corners.map(|(x, y)| Vec2::new(x, y)), position, turn, scale))
            }
            Shape::Polygon { vertices } => { (polygon(vertices, position, turn, scale)) }
            Shape::Compound { parts } => {
                @for part in parts { (polygon(part, position, turn, scale)) }
            }
        }
    }
}

/// A polygon's vertices turned by (sin, cos) and moved to `position`.
fn polygon(vertices: &[Vec2], position: Vec2, (sin, cos): (f32, f32), scale: f64) -> Markup {
    let points: Vec<String> = vertices
        .iter()
        .map(|v| {
            let p = position + Vec2::new(v.x * cos - v.y * sin, v.x * sin + v.y * cos);
            format!("{:.1},{:.1}", f64::from(p.x) * scale, f64::from(p.y) * scale)
        })
        .collect();
    html! { polygon points=(points.join(" ")) {} }
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarm_core::games;

    #[test]
    fn a_still_draws_every_robot_wall_goal_and_piece_of_the_scene() {
        let game = games::find("varying-number").unwrap();
        let scene = game.scene(&game.preview_level(), None, 1).unwrap();
        let svg = still(&scene, "Varying number").into_string();
        assert_eq!(svg.matches("class=\"robot\"").count(), scene.robots.len());
        assert_eq!(
            svg.matches("<polygon").count(),
            scene.walls.len() + scene.obstacles.len() + scene.workpieces.len()
        );
        assert!(svg.contains(">Goal</text>"), "{svg}");
        assert!(
            svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 600 600\""),
            "{svg}"
        );
    }

    #[test]
    fn foraging_labels_its_goal_home() {
        let game = games::find("foraging").unwrap();
        let scene = game.scene(&game.preview_level(), None, 1).unwrap();
        assert!(field(&scene, 30.0).into_string().contains(">Home</text>"));
    }
}
