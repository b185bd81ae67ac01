//! Whether a scene's walls form an S-maze, and its measures: a rectangular frame and two
//! horizontal bars, the upper one open on the left, the lower one open on the right (the
//! journal maze, our "Varying number" maze). The experiment checks ask it whether the
//! automatic controller can drive a setup; the controller lays its corners and regions out
//! on its measures (`crate::controller::layout`).

use crate::game::Wall;

/// The measures of an S-maze, world units (+y down).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SMaze {
    /// The free field [x0, x1] × [y0, y1] inside the frame.
    pub x0: f32,
    pub x1: f32,
    pub y0: f32,
    pub y1: f32,
    /// The upper bar's top and bottom (`u`).
    pub upper_top: f32,
    pub u: f32,
    /// The lower bar's top.
    pub l: f32,
    /// The openings: x ≤ `xl` from the middle corridor to the top one (left of the upper
    /// bar), x ≥ `xr` from the bottom corridor to the middle one (right of the lower bar).
    pub xl: f32,
    pub xr: f32,
}

impl SMaze {
    /// The S-maze of `walls`; `None` if they form none.
    pub fn of_walls(walls: &[Wall]) -> Option<Self> {
        let lo = |w: &Wall| w.center - w.half;
        let hi = |w: &Wall| w.center + w.half;
        // The frame: the free field is bounded by the walls that reach the field's edges.
        let field = (crate::Vec2::ZERO, crate::Vec2::splat(20.0));
        let x0 = walls
            .iter()
            .filter(|w| lo(w).x <= field.0.x && lo(w).y <= field.0.y + 1.0 && hi(w).y >= field.1.y - 1.0)
            .map(|w| hi(w).x)
            .fold(f32::NAN, f32::max);
        let x1 = walls
            .iter()
            .filter(|w| hi(w).x >= field.1.x && lo(w).y <= field.0.y + 1.0 && hi(w).y >= field.1.y - 1.0)
            .map(|w| lo(w).x)
            .fold(f32::NAN, f32::min);
        let y0 = walls
            .iter()
            .filter(|w| lo(w).y <= field.0.y && lo(w).x <= field.0.x + 1.0 && hi(w).x >= field.1.x - 1.0)
            .map(|w| hi(w).y)
            .fold(f32::NAN, f32::max);
        let y1 = walls
            .iter()
            .filter(|w| hi(w).y >= field.1.y && lo(w).x <= field.0.x + 1.0 && hi(w).x >= field.1.x - 1.0)
            .map(|w| lo(w).y)
            .fold(f32::NAN, f32::min);
        if ![x0, x1, y0, y1].iter().all(|v| v.is_finite()) || x0 >= x1 || y0 >= y1 {
            return None;
        }
        // The bars: horizontal walls strictly inside the field's rows, touching one side.
        let mut bars: Vec<&Wall> = walls
            .iter()
            .filter(|w| w.half.x > w.half.y && lo(w).y > y0 && hi(w).y < y1)
            .collect();
        if bars.len() != 2 {
            return None;
        }
        bars.sort_by(|a, b| a.center.y.total_cmp(&b.center.y));
        let (upper, lower) = (bars[0], bars[1]);
        // Upper bar reaches the right wall, open on the left up to its left end; the lower
        // bar reaches the left wall, open on the right from its right end.
        let (xl, xr) = (lo(upper).x, hi(lower).x);
        if !(hi(upper).x >= x1 && lo(lower).x <= x0 && x0 < xl && xr < x1) {
            return None;
        }
        Some(Self {
            x0,
            x1,
            y0,
            y1,
            upper_top: lo(upper).y,
            u: hi(upper).y,
            l: lo(lower).y,
            xl,
            xr,
        })
    }
}
