//! What the key rules of [`crate::keyboard`] need to know of the page: which kind of
//! element a key event is aimed at, and whether the game's field is on screen.

use wasm_bindgen::JsCast;
use web_sys::{Element, HtmlElement, KeyboardEvent, ScrollIntoViewOptions, ScrollLogicalPosition, Window};

use crate::keyboard::Target;

/// The kind of element that has the key event (the focused one, else the body).
pub(crate) fn target_of(e: &KeyboardEvent) -> Target {
    let Some(el) = e.target().and_then(|t| t.dyn_into::<Element>().ok()) else {
        return Target::Page;
    };
    if el.dyn_ref::<HtmlElement>().is_some_and(|h| h.is_content_editable()) {
        return Target::TextEntry;
    }
    match el.tag_name().to_ascii_uppercase().as_str() {
        "INPUT" | "SELECT" | "TEXTAREA" => Target::TextEntry,
        "BUTTON" | "SUMMARY" => Target::Control,
        "A" if el.has_attribute("href") => Target::Control,
        _ => Target::Page,
    }
}

/// The viewport's size in CSS pixels.
fn viewport(window: &Window) -> (f64, f64) {
    let size = |v: Result<wasm_bindgen::JsValue, wasm_bindgen::JsValue>| v.ok().and_then(|v| v.as_f64());
    (
        size(window.inner_width()).unwrap_or(f64::INFINITY),
        size(window.inner_height()).unwrap_or(f64::INFINITY),
    )
}

/// Whether any part of `element` is inside the viewport.
pub(crate) fn on_screen(window: &Window, element: &Element) -> bool {
    let rect = element.get_bounding_client_rect();
    let (w, h) = viewport(window);
    rect.bottom() > 0.0 && rect.right() > 0.0 && rect.top() < h && rect.left() < w
}

/// Scrolls the least needed to show all of `element` (if it fits), for a game that starts
/// while its field is only partly on screen: the keys that start it no longer scroll.
pub(crate) fn reveal(window: &Window, element: &Element) {
    let rect = element.get_bounding_client_rect();
    let (w, h) = viewport(window);
    let whole = rect.top() >= 0.0 && rect.left() >= 0.0 && rect.bottom() <= h && rect.right() <= w;
    if !whole {
        let options = ScrollIntoViewOptions::new();
        options.set_block(ScrollLogicalPosition::Nearest);
        options.set_inline(ScrollLogicalPosition::Nearest);
        element.scroll_into_view_with_scroll_into_view_options(&options);
    }
}
