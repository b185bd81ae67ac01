//! The mouse games' pointer (docs/original.md P1.3): attractive and repulsive show a dark-blue "+"
//! crosshair at the pointer and a "−" (attractive) or "+" (repulsive) on every robot, the
//! sign of its charge; global shows a translucent arrow at the centre pointing toward the
//! pointer. Drawn only while the button is held, where the last tick had it.

use swarm_core::game::InputModel;
use swarm_core::mouse::{MouseController, FIELD_CENTRE};
use swarm_core::sim::Simulation;
use swarm_core::Vec2;

use super::{px, Draw, Renderer};

pub(super) const CURSOR: &str = "rgb(0,0,153)";
const GLYPH: &str = "white";
const ARROW: &str = "rgba(0,0,153,0.5)";
/// The original's arrow outline, in world units, pointing along +x.
const ARROW_X: [f32; 9] = [-1.0, -1.0, 0.2, 0.2, 1.0, 0.2, 0.2, -1.0, -1.0];
const ARROW_Y: [f32; 9] = [0.0, 0.25, 0.25, 0.5, 0.0, -0.5, -0.25, -0.25, 0.0];

impl Renderer {
    pub(super) fn draw_pointer(&self, sim: &Simulation) -> Draw {
        let InputModel::Mouse { controller } = sim.scene().input else {
            return Ok(());
        };
        let Some(pointer) = sim.pointer() else {
            return Ok(());
        };
        match controller {
            MouseController::Global => self.draw_arrow(pointer),
            MouseController::Attractive => self.draw_charges(pointer, false),
            MouseController::Repulsive => self.draw_charges(pointer, true),
        }
    }

    fn draw_charges(&self, pointer: Vec2, repulsive: bool) -> Draw {
        let ctx = &self.ctx;
        ctx.set_stroke_style_str(GLYPH);
        ctx.set_line_width(2.0);
        ctx.begin_path();
        // ±0.2 units: inside the smallest robot (radius 0.3).
        let arm = px(0.2);
        for xy in self.positions.chunks_exact(2) {
            let (x, y) = (px(xy[0]), px(xy[1]));
            ctx.move_to(x - arm, y);
            ctx.line_to(x + arm, y);
            if repulsive {
                ctx.move_to(x, y - arm);
                ctx.line_to(x, y + arm);
            }
        }
        ctx.stroke();
        ctx.set_stroke_style_str(CURSOR);
        ctx.set_line_width(3.0);
        ctx.begin_path();
        let (x, y) = (px(pointer.x), px(pointer.y));
        ctx.move_to(x - arm, y);
        ctx.line_to(x + arm, y);
        ctx.move_to(x, y - arm);
        ctx.line_to(x, y + arm);
        ctx.stroke();
        Ok(())
    }

    fn draw_arrow(&self, pointer: Vec2) -> Draw {
        let d = pointer - FIELD_CENTRE;
        let len = d.length();
        let (cos, sin) = if len > 0.0 { (d.x / len, d.y / len) } else { (1.0, 0.0) };
        let ctx = &self.ctx;
        ctx.set_stroke_style_str(ARROW);
        ctx.set_fill_style_str(ARROW);
        ctx.set_line_width(18.0);
        ctx.set_line_join("round");
        ctx.begin_path();
        for (i, (x, y)) in ARROW_X.iter().zip(ARROW_Y).enumerate() {
            let p = FIELD_CENTRE + Vec2::new(cos * x - sin * y, sin * x + cos * y);
            if i == 0 {
                ctx.move_to(px(p.x), px(p.y));
            } else {
                ctx.line_to(px(p.x), px(p.y));
            }
        }
        ctx.close_path();
        ctx.stroke();
        ctx.fill();
        Ok(())
    }
}
