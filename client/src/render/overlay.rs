//! What is drawn over the scene: the timer, the overview with its labels and instruction
//! box, the pause and end overlays, and messages on an empty field.

use swarm_core::sim::Simulation;
use swarm_core::Vec2;

use super::{font, px, reach_box, Draw, Line, Renderer, BACKGROUND, INK};
use crate::text;

pub(super) const OVERLAY: &str = "rgba(200,200,200,0.5)";
pub(super) const CALL_TO_ACTION: &str = "#B00000";
pub(super) const LABEL_BACKGROUND: &str = "rgba(255,255,255,0.85)";

impl Renderer {
    /// "Time: 12.3 s" in the top-left corner, inside the frame, on a plate (robots and food
    /// pass under it).
    pub fn draw_timer(&self, ticks: u32) -> Draw {
        self.ctx.set_font("bold 20px sans-serif");
        self.plated_text(&text::timer(ticks), 20.0, 30.0, "left")
    }

    /// A plate in the top-right corner: a mouse game's controller, /watch's mode and speed.
    pub fn draw_corner_label(&self, t: &str) -> Draw {
        self.ctx.set_font("bold 18px sans-serif");
        self.plated_text(t, self.width - 20.0, 30.0, "right")
    }

    /// The heads-up texts: `t` in the current font on a light plate, vertically centred on
    /// `y`, starting at `x` (`align` "left") or ending there ("right"), so it reads over
    /// whatever moves under it.
    pub(super) fn plated_text(&self, t: &str, x: f64, y: f64, align: &str) -> Draw {
        let ctx = &self.ctx;
        let w = ctx.measure_text(t)?.width();
        let left = if align == "right" { x - w } else { x };
        ctx.set_fill_style_str(LABEL_BACKGROUND);
        ctx.fill_rect(left - 8.0, y - 13.0, w + 16.0, 26.0);
        ctx.set_fill_style_str(INK);
        ctx.set_text_align(align);
        ctx.set_text_baseline("middle");
        ctx.fill_text(t, x, y)
    }

    /// The overview: labels by the object and the swarm, and the instructions (for `play`,
    /// how this page is played) in the empty middle corridor of the maze.
    pub fn draw_overview(&self, sim: &Simulation, play: text::Play) -> Draw {
        let ctx = &self.ctx;
        let scene = sim.scene();
        ctx.set_font("bold 18px sans-serif");
        ctx.set_text_baseline("middle");
        // The object of the maze games, the first block of the pyramids; foraging's food is
        // everywhere and needs no label.
        let object_word = match (scene.workpieces.len(), scene.carriers) {
            (1, _) => Some("Object"),
            (_, None) => Some("Blocks"),
            (_, Some(_)) => None,
        };
        if let (Some(word), Some(piece)) = (object_word, scene.workpieces.first()) {
            let (p, _) = sim.workpiece_pose(0);
            let reach = piece.shape.reach();
            self.label(word, px(p.x + reach) + 10.0, px(p.y), "left")?;
        }
        if let Some((min, max)) = self.swarm_bounds(sim) {
            let x = (px(min.x) + px(max.x)) / 2.0;
            // Below the swarm, but not under the bottom wall.
            let y = (px(max.y) + 16.0).min(self.height - 32.0);
            self.label(&text::robots_label(sim.robot_count()), x, y, "center")?;
        }

        let [first, second, third] = text::overview_lines(sim.robot_count(), play);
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
        occupied.extend(scene.goals.iter().map(|g| reach_box(g.position, g.shape.reach())));
        for (i, piece) in scene.workpieces.iter().enumerate() {
            occupied.push(reach_box(sim.workpiece_pose(i).0, piece.shape.reach()));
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
        self.fit_backing()?;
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
