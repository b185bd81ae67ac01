//! Drawing a simulation onto the canvas with the original's look: 600 × 600 px, 30 px per
//! world unit, origin top-left, +y down (world and canvas axes agree, so no flips).

use std::f64::consts::TAU;

use swarm_core::game::{Scene, Shape, WinTest};
use swarm_core::sim::Simulation;
use swarm_core::swarm_stats::{convex_hull, Moments, ELLIPSE_SIGMA_SCALE};
use swarm_core::visualization::Visualization;
use swarm_core::Vec2;
use wasm_bindgen::JsValue;
use web_sys::CanvasRenderingContext2d;

use crate::text;

/// Canvas pixels per world unit.
pub const PX_PER_UNIT: f64 = 30.0;

const BACKGROUND: &str = "#EEEEEE";
const WALL: &str = "rgb(95,96,98)";
const GOAL: &str = "green";
/// A goal with a robot on it (robot positioning).
const GOAL_TAKEN: &str = "lightgreen";
/// A robot on a goal.
const ROBOT_AT_GOAL: &str = "lightblue";
const OBJECT_FILL: &str = "green";
const OBJECT_EDGE: &str = "darkgreen";
const ROBOT_FILL: &str = "blue";
const ROBOT_EDGE: &str = "rgb(50,50,255)";
/// Hull, mean marker and ellipse of the summary modes.
const SWARM_SUMMARY: &str = "lightblue";
const MEAN_RADIUS_PX: f64 = 15.0;
const OVERLAY: &str = "rgba(200,200,200,0.5)";
const INK: &str = "#222222";
const CALL_TO_ACTION: &str = "#B00000";
const LABEL_BACKGROUND: &str = "rgba(255,255,255,0.85)";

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
    width: f64,
    height: f64,
    /// Robot centres, reused every frame so drawing allocates nothing.
    positions: Vec<f32>,
}

impl Renderer {
    pub fn new(ctx: CanvasRenderingContext2d, width: u32, height: u32) -> Self {
        Self {
            ctx,
            width: f64::from(width),
            height: f64::from(height),
            positions: Vec::new(),
        }
    }

    /// Background, goals, walls, workpieces and robots, in that order (later on top).
    pub fn draw_scene(&mut self, sim: &Simulation) -> Draw {
        let ctx = &self.ctx;
        let scene = sim.scene();
        ctx.set_fill_style_str(BACKGROUND);
        ctx.fill_rect(0.0, 0.0, self.width, self.height);

        ctx.set_line_join("round");
        ctx.set_line_width(2.0);
        let occupancy = match scene.win {
            WinTest::RobotsOnGoals { capture_radius } => Some(sim.goal_occupancy(capture_radius)),
            _ => None,
        };
        for (i, goal) in scene.goals.iter().enumerate() {
            let taken = occupancy.as_ref().is_some_and(|o| o.goals[i]);
            ctx.set_stroke_style_str(if taken { GOAL_TAKEN } else { GOAL });
            ctx.begin_path();
            self.shape_path(&goal.shape, goal.position, 0.0)?;
            ctx.stroke();
        }
        ctx.set_fill_style_str(GOAL);
        ctx.set_font("bold 20px sans-serif");
        ctx.set_text_align("center");
        ctx.set_text_baseline("middle");
        // Only goals big enough to hold the word are labelled (not robot positioning's dots).
        for goal in scene.goals.iter().filter(|g| shape_reach(&g.shape) >= 1.5) {
            ctx.fill_text("Goal", px(goal.position.x), px(goal.position.y))?;
        }

        ctx.set_fill_style_str(WALL);
        for wall in &scene.walls {
            let min = wall.center - wall.half;
            ctx.fill_rect(px(min.x), px(min.y), px(2.0 * wall.half.x), px(2.0 * wall.half.y));
        }

        ctx.set_fill_style_str(OBJECT_FILL);
        ctx.set_stroke_style_str(OBJECT_EDGE);
        ctx.set_line_width(2.0);
        for (i, piece) in scene.workpieces.iter().enumerate() {
            let (position, angle) = sim.workpiece_pose(i);
            ctx.begin_path();
            self.shape_path(&piece.shape, position, angle)?;
            ctx.fill();
            ctx.stroke();
        }

        sim.robot_positions_into(&mut self.positions);
        if scene.visualization == Visualization::FullState {
            return self.draw_robots(scene, occupancy.as_ref().map(|o| o.robots.as_slice()));
        }
        // The summary modes: positions and moments once per frame, shared by what is drawn.
        let points = self.points();
        let Some(moments) = Moments::of(&points) else {
            return Ok(());
        };
        match scene.visualization {
            Visualization::ConvexHull => self.draw_hull(&points),
            Visualization::Mean => self.draw_mean(&moments),
            Visualization::MeanVariance => {
                self.draw_ellipse(&moments)?;
                self.draw_mean(&moments)
            }
            Visualization::FullState => unreachable!("drawn above"),
        }
    }

    /// The whole swarm as one path: one fill and one stroke however many robots there are
    /// (per-robot fill calls cost more than the physics at N = 500).
    fn draw_robots(&self, scene: &Scene, on_goal: Option<&[bool]>) -> Draw {
        let ctx = &self.ctx;
        ctx.set_stroke_style_str(ROBOT_EDGE);
        ctx.set_line_width(2.0);
        // Robots on a goal (robot positioning) are drawn in their own colour, in their own path.
        for (fill, wanted) in [(ROBOT_FILL, false), (ROBOT_AT_GOAL, true)] {
            ctx.set_fill_style_str(fill);
            ctx.begin_path();
            for (i, (xy, robot)) in self.positions.chunks_exact(2).zip(&scene.robots).enumerate() {
                if on_goal.is_some_and(|g| g[i]) != wanted {
                    continue;
                }
                let (x, y, r) = (px(xy[0]), px(xy[1]), px(robot.radius));
                // moveTo the arc's start so the path has no connecting line between robots.
                ctx.move_to(x + r, y);
                ctx.arc(x, y, r, 0.0, TAU)?;
            }
            ctx.fill();
            ctx.stroke();
        }
        Ok(())
    }

    fn points(&self) -> Vec<Vec2> {
        self.positions
            .chunks_exact(2)
            .map(|xy| Vec2::new(xy[0], xy[1]))
            .collect()
    }

    /// Convex-hull mode: the closed hull of the robot centres, no robots (spec §3).
    fn draw_hull(&self, points: &[Vec2]) -> Draw {
        let ctx = &self.ctx;
        let hull = convex_hull(points);
        ctx.set_stroke_style_str(SWARM_SUMMARY);
        ctx.set_line_width(4.0);
        ctx.begin_path();
        for (i, p) in hull.iter().enumerate() {
            if i == 0 {
                ctx.move_to(px(p.x), px(p.y));
            } else {
                ctx.line_to(px(p.x), px(p.y));
            }
        }
        ctx.close_path();
        ctx.stroke();
        Ok(())
    }

    /// Mean mode: a 15 px disc at the swarm's mean.
    fn draw_mean(&self, m: &Moments) -> Draw {
        let ctx = &self.ctx;
        ctx.set_fill_style_str(SWARM_SUMMARY);
        ctx.set_stroke_style_str(ROBOT_FILL);
        ctx.set_line_width(2.0);
        ctx.begin_path();
        ctx.arc(px(m.mean.x), px(m.mean.y), MEAN_RADIUS_PX, 0.0, TAU)?;
        ctx.fill();
        ctx.stroke();
        Ok(())
    }

    /// Mean + variance mode: the covariance ellipse, semi-axes ELLIPSE_SIGMA_SCALE·σ.
    fn draw_ellipse(&self, m: &Moments) -> Draw {
        let e = m.ellipse(ELLIPSE_SIGMA_SCALE);
        let ctx = &self.ctx;
        ctx.set_stroke_style_str(SWARM_SUMMARY);
        ctx.set_line_width(4.0);
        ctx.begin_path();
        ctx.ellipse(
            px(e.center.x),
            px(e.center.y),
            px(e.semi_major),
            px(e.semi_minor),
            f64::from(e.angle),
            0.0,
            TAU,
        )?;
        ctx.stroke();
        Ok(())
    }

    /// Adds a shape at a pose to the current path.
    fn shape_path(&self, shape: &Shape, position: Vec2, angle: f32) -> Draw {
        let ctx = &self.ctx;
        let (sin, cos) = angle.sin_cos();
        let place = |v: Vec2| {
            (
                px(cos * v.x - sin * v.y + position.x),
                px(sin * v.x + cos * v.y + position.y),
            )
        };
        let polygon = |points: &[Vec2]| {
            for (i, v) in points.iter().enumerate() {
                let (x, y) = place(*v);
                if i == 0 {
                    ctx.move_to(x, y);
                } else {
                    ctx.line_to(x, y);
                }
            }
            ctx.close_path();
        };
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
        }
        Ok(())
    }

    /// "Time: 12.3 s" in the top-left corner, inside the frame.
    pub fn draw_timer(&self, ticks: u32) -> Draw {
        let ctx = &self.ctx;
        ctx.set_font("bold 20px sans-serif");
        ctx.set_text_align("left");
        ctx.set_text_baseline("top");
        ctx.set_fill_style_str(INK);
        ctx.fill_text(&text::timer(ticks), 20.0, 20.0)
    }

    /// The overview: labels by the object and the swarm, and the instructions in the empty
    /// middle corridor of the maze.
    pub fn draw_overview(&self, sim: &Simulation) -> Draw {
        let ctx = &self.ctx;
        let scene = sim.scene();
        ctx.set_font("bold 18px sans-serif");
        ctx.set_text_baseline("middle");
        if let Some(piece) = scene.workpieces.first() {
            let (p, _) = sim.workpiece_pose(0);
            let reach = shape_reach(&piece.shape);
            self.label("Object", px(p.x + reach) + 10.0, px(p.y), "left")?;
        }
        if let Some((min, max)) = self.swarm_bounds(sim) {
            let x = (px(min.x) + px(max.x)) / 2.0;
            // Below the swarm, but not under the bottom wall.
            let y = (px(max.y) + 16.0).min(self.height - 32.0);
            self.label(&text::robots_label(sim.robot_count()), x, y, "center")?;
        }

        let [first, second, third] = text::overview_lines(sim.robot_count());
        let lines = [(first, 26, INK), (second, 26, INK), (third, 24, CALL_TO_ACTION)];
        let mut widest: f64 = 0.0;
        for (t, size, _) in &lines {
            ctx.set_font(&format!("bold {size}px sans-serif"));
            widest = widest.max(ctx.measure_text(t)?.width());
        }
        let line_height = 38.0;
        let box_w = widest + 48.0;
        let box_h = line_height * lines.len() as f64 + 24.0;
        let (cx, cy) = self.free_spot(sim, box_w, box_h);
        ctx.set_fill_style_str(LABEL_BACKGROUND);
        ctx.fill_rect(cx - box_w / 2.0, cy - box_h / 2.0, box_w, box_h);
        ctx.set_stroke_style_str(INK);
        ctx.set_line_width(2.0);
        ctx.stroke_rect(cx - box_w / 2.0, cy - box_h / 2.0, box_w, box_h);
        ctx.set_text_align("center");
        ctx.set_text_baseline("middle");
        let top = cy - line_height * (lines.len() as f64 - 1.0) / 2.0;
        for (i, (t, size, colour)) in lines.iter().enumerate() {
            ctx.set_font(&format!("bold {size}px sans-serif"));
            ctx.set_fill_style_str(colour);
            ctx.fill_text(t, cx, top + i as f64 * line_height)?;
        }
        Ok(())
    }

    /// Where the overview's instruction box hides nothing of the scene: the centre if it is
    /// clear of walls, goals, workpieces and robots (the maze games' middle corridor), else
    /// the lower or the upper middle, else the centre anyway.
    fn free_spot(&self, sim: &Simulation, w: f64, h: f64) -> (f64, f64) {
        let scene = sim.scene();
        let mut occupied: Vec<(Vec2, Vec2)> = Vec::new();
        occupied.extend(
            scene
                .walls
                .iter()
                .map(|wall| (wall.center - wall.half, wall.center + wall.half)),
        );
        occupied.extend(scene.goals.iter().map(|g| reach_box(g.position, shape_reach(&g.shape))));
        for (i, piece) in scene.workpieces.iter().enumerate() {
            occupied.push(reach_box(sim.workpiece_pose(i).0, shape_reach(&piece.shape)));
        }
        for (xy, robot) in self.positions.chunks_exact(2).zip(&scene.robots) {
            occupied.push(reach_box(Vec2::new(xy[0], xy[1]), robot.radius));
        }
        let candidates = [self.height / 2.0, self.height * 0.75, self.height * 0.25];
        let cx = self.width / 2.0;
        let clear = |cy: f64| {
            occupied.iter().all(|(min, max)| {
                px(max.x) < cx - w / 2.0
                    || px(min.x) > cx + w / 2.0
                    || px(max.y) < cy - h / 2.0
                    || px(min.y) > cy + h / 2.0
            })
        };
        let cy = candidates.into_iter().find(|cy| clear(*cy)).unwrap_or(candidates[0]);
        (cx, cy)
    }

    /// The end overlay: the canvas greyed out and centred lines of text.
    pub fn draw_end_overlay(&self, lines: &[Line]) -> Draw {
        let ctx = &self.ctx;
        ctx.set_fill_style_str(OVERLAY);
        ctx.fill_rect(0.0, 0.0, self.width, self.height);
        self.centred_lines(lines)
    }

    /// A message on an empty field (when no trial could be started).
    pub fn draw_message(&self, lines: &[Line]) -> Draw {
        self.ctx.set_fill_style_str(BACKGROUND);
        self.ctx.fill_rect(0.0, 0.0, self.width, self.height);
        self.centred_lines(lines)
    }

    fn centred_lines(&self, lines: &[Line]) -> Draw {
        let ctx = &self.ctx;
        let max_width = self.width - 60.0;
        let mut wrapped = Vec::new();
        for line in lines {
            ctx.set_font(&font(line.size_px));
            let parts = text::wrap(&line.text, max_width, |s| {
                ctx.measure_text(s).map(|m| m.width()).unwrap_or(0.0)
            });
            wrapped.extend(parts.into_iter().map(|t| (t, line.size_px)));
        }
        let heights: Vec<f64> = wrapped.iter().map(|(_, size)| f64::from(*size) * 1.5).collect();
        let total: f64 = heights.iter().sum();
        let mut y = self.height / 2.0 - total / 2.0;
        ctx.set_fill_style_str("black");
        ctx.set_text_align("center");
        ctx.set_text_baseline("middle");
        for ((t, size), h) in wrapped.iter().zip(heights) {
            ctx.set_font(&font(*size));
            ctx.fill_text(t, self.width / 2.0, y + h / 2.0)?;
            y += h;
        }
        Ok(())
    }

    /// A small text label on a light box so it reads over walls and robots.
    fn label(&self, t: &str, x: f64, y: f64, align: &str) -> Draw {
        let ctx = &self.ctx;
        let w = ctx.measure_text(t)?.width();
        let h = 24.0;
        let left = match align {
            "center" => x - w / 2.0,
            _ => x,
        };
        ctx.set_fill_style_str(LABEL_BACKGROUND);
        ctx.fill_rect(left - 6.0, y - h / 2.0, w + 12.0, h);
        ctx.set_fill_style_str(INK);
        ctx.set_text_align(align);
        ctx.fill_text(t, x, y)
    }

    fn swarm_bounds(&self, sim: &Simulation) -> Option<(Vec2, Vec2)> {
        let robots = &sim.scene().robots;
        (0..sim.robot_count())
            .map(|i| reach_box(sim.robot_position(i), robots[i].radius))
            .reduce(|(a0, a1), (b0, b1)| (a0.min(b0), a1.max(b1)))
    }
}

/// The square of half-side `reach` around `center`.
fn reach_box(center: Vec2, reach: f32) -> (Vec2, Vec2) {
    (center - Vec2::splat(reach), center + Vec2::splat(reach))
}

fn font(size_px: u32) -> String {
    format!("bold {size_px}px sans-serif")
}

/// Farthest extent of a shape from its origin, to place a label beside it.
fn shape_reach(shape: &Shape) -> f32 {
    match shape {
        Shape::Circle { radius } => *radius,
        Shape::Rect { half } => half.length(),
        Shape::Polygon { vertices } => vertices.iter().map(|v| v.length()).fold(0.0, f32::max),
    }
}
