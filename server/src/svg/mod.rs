//! The server's SVG plots share this: one frame, one kind of axis and one way of writing
//! numbers, for the end screen's scatter (`end_screen/plot.rs`), the results pages' box
//! plots and scatter (`analysis/charts.rs`) and the sweep's file (`cli/sweep/svg.rs`).
//!
//! Plots are rendered with maud like the pages, so every text put into one (a game's
//! title, a level's name, a group's label) is escaped by construction. Their elements are
//! written with a closing tag (`circle … {}`), never in maud's void form (`circle …;`
//! renders `<circle …>`, which a page's HTML parser leaves open, drawing every element
//! after it inside the circle, that is not at all).

mod frame;
mod scale;

use std::fmt::Write;

use maud::Render;

pub use frame::{Frame, Layout};
pub use scale::Axis;

/// A number written with a fixed count of decimals, as coordinates and opacities are.
/// It is digits, a sign and a point, so it needs no escaping.
#[derive(Clone, Copy, Debug)]
pub struct Fixed(pub f64, pub usize);

impl Render for Fixed {
    fn render_to(&self, buffer: &mut String) {
        let _ = write!(buffer, "{:.*}", self.1, self.0);
    }
}

/// A coordinate in px: a tenth of a pixel is finer than any screen shows.
pub fn px(v: f64) -> Fixed {
    Fixed(v, 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_have_their_decimals() {
        assert_eq!(
            maud::html! { (px(12.345)) " " (Fixed(0.5, 2)) }.into_string(),
            "12.3 0.50"
        );
    }
}
