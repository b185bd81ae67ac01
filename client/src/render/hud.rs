//! Progress drawn on the field: foraging's share of food brought home, as a bar along the
//! top with a red mark at the 90 % needed to win; the predator game's robots saved, caught
//! and still out.

use swarm_core::game::WinTest;
use swarm_core::sim::Simulation;

use super::{Draw, Renderer, INK};

pub(super) const BAR_BACKGROUND: &str = "rgba(255,255,255,0.85)";
pub(super) const BAR_FILL: &str = "lightgreen";
pub(super) const TARGET_MARK: &str = "red";

impl Renderer {
    pub(super) fn draw_food_progress(&self, sim: &Simulation) -> Draw {
        let total = sim.scene().workpieces.len().max(1) as f64;
        let needed = match sim.scene().win {
            WinTest::FoodHome { needed } => f64::from(needed),
            _ => total,
        };
        let collected = f64::from(sim.food_collected());
        let ctx = &self.ctx;
        let (w, h) = (200.0, 16.0);
        let (x, y) = (self.width - w - 20.0, 22.0);
        ctx.set_fill_style_str(BAR_BACKGROUND);
        ctx.fill_rect(x, y, w, h);
        ctx.set_fill_style_str(BAR_FILL);
        ctx.fill_rect(x, y, w * (collected / total).min(1.0), h);
        ctx.set_stroke_style_str(INK);
        ctx.set_line_width(1.0);
        ctx.stroke_rect(x, y, w, h);
        ctx.set_stroke_style_str(TARGET_MARK);
        ctx.set_line_width(3.0);
        ctx.begin_path();
        let mark = x + w * needed / total;
        ctx.move_to(mark, y - 4.0);
        ctx.line_to(mark, y + h + 4.0);
        ctx.stroke();
        ctx.set_font("bold 16px sans-serif");
        let percent = (100.0 * collected / total).round();
        self.plated_text(&format!("Food home: {percent} %"), x - 14.0, y + h / 2.0, "right")
    }

    /// "Saved 12 · caught 3 · out 85" in the top right corner (predator).
    pub(super) fn draw_rescue_tally(&self, sim: &Simulation) -> Draw {
        let (saved, caught) = (sim.robots_saved(), sim.robots_caught());
        let out = sim.robot_count() as u32 - saved - caught;
        self.ctx.set_font("bold 16px sans-serif");
        let text = format!("Saved {saved} · caught {caught} · out {out}");
        self.plated_text(&text, self.width - 20.0, 30.0, "right")
    }
}
