//! The overlays of `/watch`: their shapes in world units ([`Marks`], which
//! `crate::watch::overlay` computes from the controller's decision) and their drawing: the
//! policy arrows, the region, the swarm's statistics and thresholds, the potential field, the
//! corner and the control vector (the mode goes on the corner plate, `draw_corner_label`).
//! Translucent, so the swarm and the object stay readable under them.

use std::f64::consts::TAU;

use swarm_core::Vec2;

use super::{px, Draw, Renderer};

/// An arrow from `from` to `to`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arrow {
    pub from: Vec2,
    pub to: Vec2,
}

/// An axis-aligned ellipse (a circle when the radii agree).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ellipse {
    pub center: Vec2,
    pub rx: f32,
    pub ry: f32,
}

/// One tick's overlay; each part `None` when its overlay is off or it does not apply.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Marks {
    pub region: Option<(Vec2, Vec2)>,
    pub mean: Option<Vec2>,
    /// Semi-axes √σx², √σy².
    pub variance: Option<Ellipse>,
    /// Circles of radius √σ²max and √σ²min around the mean: the swarm switches to gathering
    /// when its variance ellipse grows past the outer one on either axis, and back to
    /// pushing once it is inside the inner one on both.
    pub band_max: Option<Ellipse>,
    pub band_min: Option<Ellipse>,
    pub attractive: Option<Vec2>,
    /// The object's repulsion radius ρ0 while repulsion is active.
    pub repulsion: Option<Ellipse>,
    pub corner: Option<Vec2>,
    pub control: Option<Arrow>,
}

const POLICY: &str = "rgba(120,120,120,0.55)";
const REGION: &str = "rgba(255,200,0,0.13)";
const REGION_EDGE: &str = "rgba(200,150,0,0.7)";
pub(super) const VARIANCE: &str = "rgba(0,90,255,0.9)";
/// The two thresholds are a dark red and a mid green, and dashed differently: a red and a
/// green of equal lightness (as these were) look alike to deuteranopes (CIEDE2000 6).
pub(super) const BAND_MAX: &str = "rgba(150,0,0,0.9)";
pub(super) const BAND_MIN: &str = "rgba(0,150,0,0.9)";
const BAND_MAX_DASH: [f64; 2] = [12.0, 5.0];
const BAND_MIN_DASH: [f64; 2] = [3.0, 4.0];
/// A dark purple: the original magenta was too close to the variance's blue for
/// tritanopes and deuteranopes (CIEDE2000 8).
pub(super) const FIELD: &str = "rgba(100,0,100,0.9)";
const FIELD_DASH: [f64; 2] = [6.0, 4.0];
const CORNER: &str = "rgba(255,120,0,0.95)";
const CONTROL: &str = "rgba(0,0,0,0.85)";

impl Renderer {
    /// The grid's policy, under everything else of the overlay.
    pub fn draw_policy(&self, arrows: &[Arrow]) -> Draw {
        let ctx = &self.ctx;
        ctx.set_stroke_style_str(POLICY);
        ctx.set_line_width(1.5);
        ctx.begin_path();
        for a in arrows {
            self.arrow_path(a, 0.18);
        }
        ctx.stroke();
        Ok(())
    }

    /// One tick's marks.
    pub fn draw_marks(&self, m: &Marks) -> Draw {
        let ctx = &self.ctx;
        if let Some((min, max)) = m.region {
            ctx.set_fill_style_str(REGION);
            ctx.fill_rect(px(min.x), px(min.y), px(max.x - min.x), px(max.y - min.y));
            ctx.set_stroke_style_str(REGION_EDGE);
            ctx.set_line_width(2.0);
            ctx.set_line_dash(&dash(&[8.0, 6.0]))?;
            ctx.stroke_rect(px(min.x), px(min.y), px(max.x - min.x), px(max.y - min.y));
            ctx.set_line_dash(&dash(&[]))?;
        }
        for (e, colour, dashes) in [
            (m.band_max, BAND_MAX, &BAND_MAX_DASH[..]),
            (m.band_min, BAND_MIN, &BAND_MIN_DASH[..]),
            (m.variance, VARIANCE, &[][..]),
            (m.repulsion, FIELD, &FIELD_DASH[..]),
        ] {
            if let Some(e) = e {
                self.stroke_ellipse(&e, colour, dashes)?;
            }
        }
        if let Some(p) = m.mean {
            self.dot(p, 4.0, VARIANCE)?;
        }
        if let Some(p) = m.attractive {
            self.cross(p, FIELD);
        }
        if let Some(p) = m.corner {
            self.dot(p, 7.0, CORNER)?;
        }
        if let Some(a) = &m.control {
            ctx.set_stroke_style_str(CONTROL);
            ctx.set_line_width(3.0);
            ctx.begin_path();
            self.arrow_path(a, 0.4);
            ctx.stroke();
        }
        Ok(())
    }

    /// A shaft and a two-stroke head of `head` world units, added to the current path.
    fn arrow_path(&self, a: &Arrow, head: f32) {
        let ctx = &self.ctx;
        let d = a.to - a.from;
        let len = d.length();
        if len <= 0.0 {
            return;
        }
        ctx.move_to(px(a.from.x), px(a.from.y));
        ctx.line_to(px(a.to.x), px(a.to.y));
        let back = d / len * head.min(len);
        let side = Vec2::new(-back.y, back.x) * 0.6;
        for wing in [a.to - back + side, a.to - back - side] {
            ctx.move_to(px(a.to.x), px(a.to.y));
            ctx.line_to(px(wing.x), px(wing.y));
        }
    }

    /// An ellipse outline, dashed by `dashes` (solid if empty).
    fn stroke_ellipse(&self, e: &Ellipse, colour: &str, dashes: &[f64]) -> Draw {
        let ctx = &self.ctx;
        ctx.set_stroke_style_str(colour);
        ctx.set_line_width(2.0);
        ctx.set_line_dash(&dash(dashes))?;
        ctx.begin_path();
        ctx.ellipse(px(e.center.x), px(e.center.y), px(e.rx), px(e.ry), 0.0, 0.0, TAU)?;
        ctx.stroke();
        ctx.set_line_dash(&dash(&[]))
    }

    fn dot(&self, p: Vec2, radius_px: f64, colour: &str) -> Draw {
        let ctx = &self.ctx;
        ctx.set_fill_style_str(colour);
        ctx.begin_path();
        ctx.arc(px(p.x), px(p.y), radius_px, 0.0, TAU)?;
        ctx.fill();
        Ok(())
    }

    fn cross(&self, p: Vec2, colour: &str) {
        let ctx = &self.ctx;
        let (x, y, r) = (px(p.x), px(p.y), 7.0);
        ctx.set_stroke_style_str(colour);
        ctx.set_line_width(3.0);
        ctx.begin_path();
        ctx.move_to(x - r, y - r);
        ctx.line_to(x + r, y + r);
        ctx.move_to(x - r, y + r);
        ctx.line_to(x + r, y - r);
        ctx.stroke();
    }
}

/// A canvas dash pattern.
fn dash(segments: &[f64]) -> js_sys::Array {
    segments.iter().map(|s| wasm_bindgen::JsValue::from_f64(*s)).collect()
}
