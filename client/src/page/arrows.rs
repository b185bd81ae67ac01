//! The on-screen arrows (`<button data-arrow="left">` …) that the page's CSS shows on touch
//! screens only: held like the direction keys, into the same controls. The play page's
//! keyboard games have them, where a press starts the trial, and `/watch`, where a press
//! takes the swarm over from the controller; `pressed` is that page's part.

use std::rc::Rc;

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Element, Window};

use super::dom::on;
use crate::controls::Controls;
use crate::key_target::reveal;
use crate::keyboard::direction_bit;

/// Whether the page shows its arrows, and if so scrolls the least that brings them into
/// view, with the field right above them: on a phone the page's text and settings come
/// first, and a player must see both to play. The CSS shows `.touch-arrows` where the
/// primary pointer is coarse (phones, tablets), so the same media query. Called once at
/// the start: a device does not change its primary pointer while a page runs.
pub(crate) fn show(window: &Window) -> bool {
    reveal_on_touch(window, ".touch-arrows")
}

/// On a touch screen (the primary pointer coarse, as the CSS asks), scrolls the least that
/// brings the element `selector` finds into view; whether it did. The replay page does so
/// for its controls under the field.
pub(crate) fn reveal_on_touch(window: &Window, selector: &str) -> bool {
    let Some(block) = window
        .document()
        .and_then(|d| d.query_selector(selector).ok().flatten())
    else {
        return false;
    };
    let coarse = window
        .match_media("(pointer: coarse)")
        .ok()
        .flatten()
        .is_some_and(|m| m.matches());
    if coarse {
        reveal(window, &block);
    }
    coarse
}

/// Wires every arrow of the page to `controls`; `pressed` runs after each press.
pub(crate) fn listen(
    window: &Window,
    controls: &Rc<Controls>,
    pressed: impl Fn() + Clone + 'static,
) -> Result<(), JsValue> {
    let Some(document) = window.document() else {
        return Ok(());
    };
    let buttons = document.query_selector_all("[data-arrow]")?;
    for i in 0..buttons.length() {
        let Some(button) = buttons.item(i) else { continue };
        let Some(element) = button.dyn_ref::<Element>() else {
            continue;
        };
        let Some(bit) = element
            .get_attribute("data-arrow")
            .and_then(|name| direction_bit("", arrow_key(&name)))
        else {
            continue;
        };
        let (down_controls, down_element, down_pressed) = (Rc::clone(controls), element.clone(), pressed.clone());
        on(&button, "pointerdown", move |e| {
            e.prevent_default();
            if let Some(id) = js_sys::Reflect::get(&e, &"pointerId".into())
                .ok()
                .and_then(|v| v.as_f64())
            {
                let _ = down_element.set_pointer_capture(id as i32);
            }
            down_controls.keys.press(bit);
            down_pressed();
        })?;
        for kind in ["pointerup", "pointercancel", "lostpointercapture"] {
            let up_controls = Rc::clone(controls);
            on(&button, kind, move |_| up_controls.keys.release(bit))?;
        }
        // No long-press menu or text selection on the arrows.
        on(&button, "contextmenu", |e| e.prevent_default())?;
    }
    Ok(())
}

fn arrow_key(name: &str) -> &'static str {
    match name {
        "left" => "ArrowLeft",
        "right" => "ArrowRight",
        "up" => "ArrowUp",
        "down" => "ArrowDown",
        _ => "",
    }
}
