//! The on-screen arrows under the field of a keyboard game and of `/watch`. The CSS shows
//! them on touch screens only (`pointer: coarse`); the client holds them like the
//! direction keys (client/src/page/arrows.rs).

use maud::{html, Markup};

pub fn touch_arrows() -> Markup {
    html! {
        div class="touch-arrows" aria-label="Direction buttons" {
            button type="button" data-arrow="up" aria-label="Up" { "▲" }
            button type="button" data-arrow="left" aria-label="Left" { "◀" }
            button type="button" data-arrow="down" aria-label="Down" { "▼" }
            button type="button" data-arrow="right" aria-label="Right" { "▶" }
        }
    }
}
