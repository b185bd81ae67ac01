//! The run's buttons, keys and overlay checkboxes of `/watch`, for both kinds of run on it:
//! the controller's ([`super::app`]) and the lab's ([`super::lab_app`]). Their words are
//! `swarm_core::watch_protocol`'s.

use std::cell::RefCell;
use std::rc::Rc;

use swarm_core::watch_protocol::{Overlay, Speed, WatchAction};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Element, KeyboardEvent, Window};

use super::overlay::Toggles;
use crate::keyboard::{game_takes_activation, game_takes_shortcut, Target};
use crate::page::dom::{on, reload};
use crate::page::{Page, PageApp};

/// What the run's buttons and the overlay checkboxes act on: the controller's run
/// ([`super::app`]) or a lab run ([`super::lab_app`]).
pub(super) trait Buttons: PageApp {
    /// A button or key; whether anything changed.
    fn act(&mut self, action: WatchAction) -> bool;
    fn toggles(&mut self) -> &mut Toggles;
}

/// The run's keys (H hands back, Space pauses, N steps, 1/2/3 the speeds, R restarts) when
/// they are the page's, as the button they stand for.
pub(super) fn run_key(e: &KeyboardEvent, target: Target, field_on_screen: bool) -> Option<WatchAction> {
    let space = e.code() == "Space" || e.key() == " ";
    let ours = if space {
        game_takes_activation(true, target, field_on_screen)
    } else {
        game_takes_shortcut(target, field_on_screen)
    };
    if !ours {
        return None;
    }
    Some(match (e.code().as_str(), e.key().as_str()) {
        ("KeyH", _) | (_, "h" | "H") => WatchAction::HandBack,
        _ if space => WatchAction::Pause,
        ("KeyN", _) | (_, "n" | "N" | ".") => WatchAction::Step,
        ("Digit1", _) => WatchAction::Speed(Speed::X1),
        ("Digit2", _) => WatchAction::Speed(Speed::X4),
        ("Digit3", _) => WatchAction::Speed(Speed::X16),
        ("KeyR", _) | (_, "r" | "R") => WatchAction::Restart,
        _ => return None,
    })
}

/// Keeps `speed` in the address bar (`history.replaceState`), so watching again keeps it.
pub(super) fn remember_speed(window: &Window, speed: Speed) {
    let search = window.location().search().unwrap_or_default();
    let url = super::speed_url::with_speed(&search, speed);
    if let Ok(history) = window.history() {
        let _ = history.replace_state_with_url(&JsValue::NULL, "", Some(&url));
    }
}

/// A run that could be built, or its error shown in `#game-status` ("Cannot watch this:
/// …") and returned.
pub(super) fn built_or_shown<T>(window: &Window, built: Result<T, String>) -> Result<T, String> {
    built.inspect_err(|message| {
        if let Some(el) = crate::page::dom::status_element(window) {
            el.set_text_content(Some(&format!("Cannot watch this: {message}.")));
        }
    })
}

/// The overlays as the page's checkboxes have them (all on without a document): a reload
/// keeps the boxes the viewer ticked.
pub(super) fn page_toggles(document: Option<&web_sys::Document>) -> Toggles {
    let mut toggles = Toggles::ALL_ON;
    if let Some(doc) = document {
        read_toggles(doc, &mut toggles);
    }
    toggles
}

/// The speed the address asks for (a run watched again), if any.
pub(super) fn asked_speed(window: &Window) -> Option<Speed> {
    super::speed_url::speed_in(&window.location().search().unwrap_or_default())
}

/// Shows the run's state on the page's `data-watch` buttons: the speed pressed, Pause or
/// Resume, and each button `disabled(action)` says (Restart never: it is how to watch again).
pub(super) fn sync_buttons(
    document: Option<&web_sys::Document>,
    speed: u32,
    paused: bool,
    disabled: impl Fn(WatchAction) -> bool,
) {
    let Some(document) = document else { return };
    let Ok(buttons) = document.query_selector_all("[data-watch]") else {
        return;
    };
    for i in 0..buttons.length() {
        let Some(el) = buttons.item(i).and_then(|n| n.dyn_into::<Element>().ok()) else {
            continue;
        };
        let Some(action) = el.get_attribute("data-watch").and_then(|a| WatchAction::from_name(&a)) else {
            continue;
        };
        let pressed = match action {
            WatchAction::Speed(s) => Some(s.ticks() == speed),
            WatchAction::Pause => Some(paused),
            _ => None,
        };
        if let Some(p) = pressed {
            let _ = el.set_attribute("aria-pressed", if p { "true" } else { "false" });
        }
        if action == WatchAction::Pause {
            el.set_text_content(Some(if paused { "Resume" } else { "Pause" }));
        }
        let _ = if action != WatchAction::Restart && disabled(action) {
            el.set_attribute("disabled", "")
        } else {
            el.remove_attribute("disabled")
        };
    }
}

/// The overlay checkboxes' current state (a reload keeps the boxes the viewer ticked).
fn read_toggles(document: &web_sys::Document, toggles: &mut Toggles) {
    let Ok(boxes) = document.query_selector_all("[data-overlay]") else {
        return;
    };
    for i in 0..boxes.length() {
        let Some(el) = boxes.item(i).and_then(|n| n.dyn_into::<Element>().ok()) else {
            continue;
        };
        let checked = js_sys::Reflect::get(&el, &"checked".into())
            .ok()
            .and_then(|v| v.as_bool());
        let overlay = el.get_attribute("data-overlay").and_then(|n| Overlay::from_name(&n));
        if let (Some(overlay), Some(on)) = (overlay, checked) {
            toggles.set(overlay, on);
        }
    }
}

/// The page's buttons (`data-watch`) and overlay checkboxes (`data-overlay`).
pub(super) fn listen<A: Buttons>(window: &Window, page: &Rc<RefCell<Page<A>>>) -> Result<(), JsValue> {
    let Some(document) = window.document() else {
        return Ok(());
    };
    let buttons = document.query_selector_all("[data-watch]")?;
    for i in 0..buttons.length() {
        let Some(button) = buttons.item(i).and_then(|n| n.dyn_into::<Element>().ok()) else {
            continue;
        };
        let Some(action) = button
            .get_attribute("data-watch")
            .and_then(|a| WatchAction::from_name(&a))
        else {
            continue;
        };
        let (button_page, button_window) = (Rc::clone(page), window.clone());
        on(&button, "click", move |_| {
            if action == WatchAction::Restart {
                reload(&button_window);
            } else if let Ok(mut page) = button_page.try_borrow_mut() {
                page.dirty |= page.app.act(action);
            }
        })?;
    }
    let boxes = document.query_selector_all("[data-overlay]")?;
    for i in 0..boxes.length() {
        let Some(el) = boxes.item(i).and_then(|n| n.dyn_into::<Element>().ok()) else {
            continue;
        };
        let (box_page, box_document) = (Rc::clone(page), document.clone());
        on(&el, "change", move |_| {
            if let Ok(mut page) = box_page.try_borrow_mut() {
                read_toggles(&box_document, page.app.toggles());
                page.dirty = true;
            }
        })?;
    }
    Ok(())
}
