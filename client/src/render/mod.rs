//! Drawing a simulation onto the canvas with the original's look: a field of 600 × 600
//! px, 30 px per world unit, origin top-left, +y down (world and canvas axes agree, so no
//! flips). Those are the drawing's own pixels: the canvas's backing store may have any
//! size (its on-screen size in device pixels, [`crate::page::canvas_fit`]) and the field is
//! scaled to fill it, so lines and text stay sharp on every screen.
//!
//! This file draws the world (goals, walls, workpieces); [`swarm`] the robots in the four
//! visualisation modes; [`pointer`] the mouse games' cursor and glyphs; [`hud`] foraging's
//! progress bar; [`overlay`] the timer, the overview and the messages over the scene;
//! [`controller`] the automatic controller's overlays of `/watch`.

#[cfg(test)]
mod colour_check;
pub mod controller;
mod hud;
mod overlay;
mod pointer;
mod replay;
mod swarm;

use std::f64::consts::TAU;

use swarm_core::game::{Shape, WinTest};
use swarm_core::look::{self, BACKGROUND, GOAL, GOAL_TAKEN, OBJECT_EDGE, OBJECT_FILL, WALL};
use swarm_core::sim::{Occupancy, Simulation};
use swarm_core::visualization::Visualization;
use swarm_core::Vec2;
use wasm_bindgen::JsValue;
use web_sys::CanvasRenderingContext2d;

/// Drawing pixels per world unit.
pub const PX_PER_UNIT: f64 = look::FIELD_PX_PER_UNIT;
/// The field's side in drawing pixels (20 world units), the canvas's size on every page.
pub const FIELD_PX: u32 = look::FIELD_PX;

const INK: &str = "#222222";

type Draw = Result<(), JsValue>;

fn px(v: f32) -> f64 {
    f64::from(v) * PX_PER_UNIT
}

/// A line of overlay text and its size.
pub struct Line {
    pub text: String,
    pub size_px: u32,
}

pub struct Renderer {
    ctx: CanvasRenderingContext2d,
    /// The drawing's size in its own pixels (the field's [`FIELD_PX`] for the games).
    width: f64,
    height: f64,
    /// Robot centres, reused every frame so drawing allocates nothing.
    positions: Vec<f32>,
    /// The robots of one colour, `[x, y, r]` in drawing pixels, reused every frame.
    discs: Vec<f64>,
    /// The robot centres as points for the summary views, reused every frame.
    points: Vec<Vec2>,
    /// The view the swarm is drawn in instead of its scene's (the replay page's choice).
    view: Option<Visualization>,
}

impl Renderer {
    /// A renderer drawing `width × height` of its own pixels, scaled to the canvas's backing
    /// store whatever its size.
    pub fn new(ctx: CanvasRenderingContext2d, width: u32, height: u32) -> Self {
        Self {
            ctx,
            width: f64::from(width),
            height: f64::from(height),
            positions: Vec::new(),
            discs: Vec::new(),
            points: Vec::new(),
            view: None,
        }
    }

    /// Draws the swarm in `view` from now on, whatever its scene's (`None`: the scene's).
    pub fn set_view(&mut self, view: Option<Visualization>) {
        self.view = view;
    }

    /// Scales the drawing to the canvas's backing store. Set at the start of every
    /// picture (a call per frame): resizing a canvas resets its context's transform, and
    /// this way the next picture fits whoever resized it and however often.
    fn fit_backing(&self) -> Draw {
        let Some(canvas) = self.ctx.canvas() else {
            return Ok(());
        };
        let sx = f64::from(canvas.width()) / self.width;
        let sy = f64::from(canvas.height()) / self.height;
        self.ctx.set_transform(sx, 0.0, 0.0, sy, 0.0, 0.0)
    }

    /// Background, goals, walls, workpieces, robots and the mouse games' cursor, in that
    /// order (later on top), and foraging's progress bar.
    pub fn draw_scene(&mut self, sim: &Simulation) -> Draw {
        self.fit_backing()?;
        let ctx = &self.ctx;
        let scene = sim.scene();
        ctx.set_fill_style_str(BACKGROUND);
        ctx.fill_rect(0.0, 0.0, self.width, self.height);

        ctx.set_line_join("round");
        let occupancy = match scene.win {
            WinTest::RobotsOnGoals { capture_radius } => Some(sim.goal_occupancy(capture_radius)),
            _ => None,
        };
        let cover = (scene.win == WinTest::BlocksCoverGoals).then(|| sim.block_cover());
        self.draw_goals(sim, occupancy.as_ref().or(cover.as_ref()))?;

        ctx.set_fill_style_str(WALL);
        for wall in &scene.walls {
            let min = wall.center - wall.half;
            ctx.fill_rect(px(min.x), px(min.y), px(2.0 * wall.half.x), px(2.0 * wall.half.y));
        }
        if !scene.obstacles.is_empty() {
            ctx.begin_path();
            for polygon in &scene.obstacles {
                polygon_path(ctx, polygon, Vec2::ZERO, (0.0, 1.0));
            }
            ctx.fill();
        }
        self.draw_workpieces(sim, cover.as_ref())?;

        sim.robot_positions_into(&mut self.positions);
        self.draw_swarm(sim, occupancy.as_ref().map(|o| o.robots.as_slice()))?;
        self.draw_pointer(sim)?;
        if scene.carriers.is_some() {
            self.draw_food_progress(sim)?;
        }
        if scene.predation.is_some() {
            self.draw_rescue_tally(sim)?;
        }
        Ok(())
    }

    /// Goal outlines, light green once taken, drawn `look::goal_draw_scale` their size;
    /// big goals get a label ("Goal", or "Home" where food is brought).
    fn draw_goals(&self, sim: &Simulation, taken: Option<&Occupancy>) -> Draw {
        let ctx = &self.ctx;
        let scene = sim.scene();
        let scale = look::goal_draw_scale(scene);
        ctx.set_line_width(look::LINE_PX);
        for (i, goal) in scene.goals.iter().enumerate() {
            let is_taken = taken.is_some_and(|o| o.goals[i]);
            ctx.set_stroke_style_str(if is_taken { GOAL_TAKEN } else { GOAL });
            ctx.begin_path();
            self.shape_path(&goal.shape.scaled(scale), goal.position, 0.0)?;
            ctx.stroke();
        }
        ctx.set_fill_style_str(GOAL);
        ctx.set_font(&font(look::GOAL_LABEL_PX as u32));
        ctx.set_text_align("center");
        ctx.set_text_baseline("middle");
        let word = look::goal_label(scene);
        for goal in scene.goals.iter().filter(|g| look::goal_is_labelled(g)) {
            ctx.fill_text(word, px(goal.position.x), px(goal.position.y))?;
        }
        Ok(())
    }

    /// The hexagon, the blocks (light green while covering a goal) or the food still in
    /// the field.
    fn draw_workpieces(&self, sim: &Simulation, cover: Option<&Occupancy>) -> Draw {
        let ctx = &self.ctx;
        ctx.set_stroke_style_str(OBJECT_EDGE);
        ctx.set_line_width(look::LINE_PX);
        for (i, piece) in sim.scene().workpieces.iter().enumerate() {
            if !sim.workpiece_present(i) {
                continue;
            }
            let covering = cover.is_some_and(|c| c.robots[i]);
            ctx.set_fill_style_str(if covering { GOAL_TAKEN } else { OBJECT_FILL });
            let (position, angle) = sim.workpiece_pose(i);
            ctx.begin_path();
            self.shape_path(&piece.shape, position, angle)?;
            ctx.fill();
            ctx.stroke();
        }
        Ok(())
    }

    /// Adds a shape at a pose to the current path.
    fn shape_path(&self, shape: &Shape, position: Vec2, angle: f32) -> Draw {
        let ctx = &self.ctx;
        let turn = angle.sin_cos();
        let polygon = |points: &[Vec2]| polygon_path(ctx, points, position, turn);
        match shape {
            Shape::Circle { radius } => {
                let (x, y, r) = (px(position.x), px(position.y), px(*radius));
                ctx.move_to(x + r, y);
                ctx.arc(x, y, r, 0.0, TAU)?;
            }
            Shape::Rect { half } => polygon(&[
                Vec2::new(-half.x, -half.y),
                Vec2::new(half.x, -half.y),
                Vec2::new(half.x, half.y),
                Vec2::new(-half.x, half.y),
            ]),
            Shape::Polygon { vertices } => polygon(vertices),
            // Each part its own closed subpath: one fill shows their union.
            Shape::Compound { parts } => parts.iter().for_each(|p| polygon(p)),
        }
        Ok(())
    }
}

/// Adds a closed polygon, its vertices turned by (sin, cos) and moved to `position`, to the
/// current path.
fn polygon_path(ctx: &CanvasRenderingContext2d, points: &[Vec2], position: Vec2, (sin, cos): (f32, f32)) {
    for (i, v) in points.iter().enumerate() {
        let (x, y) = (
            px(cos * v.x - sin * v.y + position.x),
            px(sin * v.x + cos * v.y + position.y),
        );
        if i == 0 {
            ctx.move_to(x, y);
        } else {
            ctx.line_to(x, y);
        }
    }
    ctx.close_path();
}

/// The square of half-side `reach` around `center`.
fn reach_box(center: Vec2, reach: f32) -> (Vec2, Vec2) {
    (center - Vec2::splat(reach), center + Vec2::splat(reach))
}

fn font(size_px: u32) -> String {
    format!("bold {size_px}px sans-serif")
}
