//! How many device pixels a canvas's backing store gets, so the field is drawn at the
//! screen's own resolution: CSS size × devicePixelRatio, rounded, within a cap. Pure, so it
//! is tested natively; [`crate::page::canvas_fit`] measures the canvas and applies it.

/// Largest backing store side. A 4K monitor at 200 % shows the game's square at about
/// 1,600 device pixels; past this the compositor scales up rather than every frame
/// rasterising more (Chromium's software rasteriser pays for every pixel, see
/// docs/performance.md).
pub const MAX_BACKING_PX: u32 = 2048;

/// The backing store for a canvas `css_w × css_h` CSS pixels on screen at `dpr` device
/// pixels per CSS pixel: at least 1 × 1, the larger side at most [`MAX_BACKING_PX`], the
/// aspect kept when capped. A missing or nonsensical ratio counts as 1.
pub fn backing_size(css_w: f64, css_h: f64, dpr: f64) -> (u32, u32) {
    let dpr = if dpr.is_finite() && dpr > 0.0 { dpr } else { 1.0 };
    let side = |css: f64| if css.is_finite() && css > 0.0 { css * dpr } else { 0.0 };
    capped(side(css_w), side(css_h))
}

/// Device-pixel sizes as the browser reports them (ResizeObserver's
/// `devicePixelContentBoxSize`, exact), rounded and capped like [`backing_size`].
pub fn capped(w: f64, h: f64) -> (u32, u32) {
    let largest = w.max(h);
    let shrink = if largest > f64::from(MAX_BACKING_PX) {
        f64::from(MAX_BACKING_PX) / largest
    } else {
        1.0
    };
    let px = |v: f64| ((v * shrink).round() as u32).clamp(1, MAX_BACKING_PX);
    (px(w), px(h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_backing_store_is_css_size_times_the_pixel_ratio() {
        assert_eq!(backing_size(600.0, 600.0, 1.0), (600, 600));
        assert_eq!(backing_size(600.0, 600.0, 2.0), (1200, 1200));
        // A phone: 366 CSS px at 3 device pixels each.
        assert_eq!(backing_size(366.0, 366.0, 3.0), (1098, 1098));
        // Fractional sizes and ratios (zoom 110 %, Windows at 125 %) round to whole pixels.
        assert_eq!(backing_size(599.5, 599.5, 1.25), (749, 749));
        assert_eq!(backing_size(672.0, 672.0, 1.1), (739, 739));
    }

    #[test]
    fn huge_screens_are_capped_and_keep_the_aspect() {
        assert_eq!(backing_size(1400.0, 1400.0, 2.0), (MAX_BACKING_PX, MAX_BACKING_PX));
        assert_eq!(backing_size(4000.0, 2000.0, 1.0), (2048, 1024));
        assert_eq!(capped(3000.0, 3000.0), (2048, 2048));
    }

    #[test]
    fn nonsense_gives_a_usable_canvas() {
        assert_eq!(backing_size(0.0, 0.0, 2.0), (1, 1), "display: none");
        assert_eq!(backing_size(300.0, 300.0, 0.0), (300, 300));
        assert_eq!(backing_size(300.0, 300.0, f64::NAN), (300, 300));
        assert_eq!(backing_size(f64::NAN, 300.0, 1.0), (1, 300));
    }
}
