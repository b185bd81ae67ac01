//! The replay page's overlays: the swarm mean's and the object's paths so far, the
//! covariance ellipse in any view, the input of the tick (the keys held, lit on an arrow
//! cross; the pointer is the scene's own, [`super::pointer`]), and the automatic
//! controller's race as a ghost swarm and object.

use std::f64::consts::TAU;

use swarm_core::input::Keys;
use swarm_core::sim::Simulation;
use swarm_core::Vec2;

use super::{px, Draw, Renderer};

/// The mean's path: the swarm's own blue; the object's: a dark green like its edge.
const MEAN_PATH: &str = "rgba(47,128,237,0.8)";
const OBJECT_PATH: &str = "rgba(0,100,0,0.8)";
/// The race's ghost: a translucent orange, apart from the swarm's blues and the object's
/// green for every vision.
const GHOST: &str = "rgba(230,120,0,0.45)";
const GHOST_EDGE: &str = "rgba(200,90,0,0.9)";
const KEY_OFF: &str = "rgba(255,255,255,0.85)";
const KEY_ON: &str = "#222222";
const KEY_EDGE: &str = "#555555";

impl Renderer {
    /// The mean's path, then the object's, each a polyline through the ticks so far.
    pub fn draw_paths(&self, mean: Option<&[Vec2]>, object: Option<&[Vec2]>) -> Draw {
        for (path, colour, dash) in [(mean, MEAN_PATH, [6.0, 4.0]), (object, OBJECT_PATH, [0.0, 0.0])] {
            let Some(path) = path.filter(|p| p.len() > 1) else {
                continue;
            };
            let ctx = &self.ctx;
            ctx.set_stroke_style_str(colour);
            ctx.set_line_width(2.5);
            ctx.set_line_dash(&dashes(if dash[0] > 0.0 { &dash[..] } else { &[] }))?;
            ctx.begin_path();
            ctx.move_to(px(path[0].x), px(path[0].y));
            for p in &path[1..] {
                ctx.line_to(px(p.x), px(p.y));
            }
            ctx.stroke();
            ctx.set_line_dash(&dashes(&[]))?;
        }
        Ok(())
    }

    /// The covariance ellipse of the robots present, as the mean + variance view draws it.
    pub fn draw_covariance(&self, sim: &Simulation) -> Draw {
        match sim.swarm_moments() {
            Some(m) => self.draw_ellipse(&m),
            None => Ok(()),
        }
    }

    /// The arrow keys held in the tick, lit on a cross in the bottom-right corner.
    pub fn draw_keys(&self, keys: Keys) -> Draw {
        let ctx = &self.ctx;
        let (size, gap) = (22.0, 3.0);
        let centre = (
            self.width - 20.0 - 1.5 * size - gap,
            self.height - 20.0 - 1.5 * size - gap,
        );
        // left, right, up, down: each key's square's offset from the centre, in squares.
        for (bit, (dx, dy)) in [
            (Keys::LEFT, (-1.0, 0.0)),
            (Keys::RIGHT, (1.0, 0.0)),
            (Keys::UP, (0.0, -1.0)),
            (Keys::DOWN, (0.0, 1.0)),
        ] {
            let x = centre.0 + dx * (size + gap) - size / 2.0;
            let y = centre.1 + dy * (size + gap) - size / 2.0;
            ctx.set_fill_style_str(if keys.held(bit) { KEY_ON } else { KEY_OFF });
            ctx.fill_rect(x, y, size, size);
            ctx.set_stroke_style_str(KEY_EDGE);
            ctx.set_line_width(1.5);
            ctx.stroke_rect(x, y, size, size);
            // The arrowhead, in the key's opposite colour.
            ctx.set_fill_style_str(if keys.held(bit) { KEY_OFF } else { KEY_EDGE });
            let (cx, cy, r) = (x + size / 2.0, y + size / 2.0, size * 0.28);
            ctx.begin_path();
            ctx.move_to(cx + dx * r, cy + dy * r);
            ctx.line_to(cx - dx * r - dy * r, cy - dy * r - dx * r);
            ctx.line_to(cx - dx * r + dy * r, cy - dy * r + dx * r);
            ctx.close_path();
            ctx.fill();
        }
        Ok(())
    }

    /// The race's swarm and object, translucent over the replay: every robot a disc, the
    /// object's outline.
    pub fn draw_ghost(&mut self, sim: &Simulation) -> Draw {
        sim.robot_positions_into(&mut self.positions);
        let ctx = &self.ctx;
        ctx.set_fill_style_str(GHOST);
        ctx.begin_path();
        for (i, xy) in self.positions.chunks_exact(2).enumerate() {
            if sim.robot_present(i) {
                let (x, y, r) = (px(xy[0]), px(xy[1]), px(sim.robot_radius(i)));
                ctx.move_to(x + r, y);
                ctx.arc(x, y, r, 0.0, TAU)?;
            }
        }
        ctx.fill();
        ctx.set_stroke_style_str(GHOST_EDGE);
        ctx.set_line_width(3.0);
        ctx.set_line_dash(&dashes(&[8.0, 5.0]))?;
        for (i, piece) in sim.scene().workpieces.iter().enumerate() {
            if sim.workpiece_present(i) {
                let (position, angle) = sim.workpiece_pose(i);
                ctx.begin_path();
                self.shape_path(&piece.shape, position, angle)?;
                ctx.stroke();
            }
        }
        ctx.set_line_dash(&dashes(&[]))
    }
}

fn dashes(segments: &[f64]) -> js_sys::Array {
    segments.iter().map(|s| wasm_bindgen::JsValue::from_f64(*s)).collect()
}
