//! The keys, the window's blur and a click on the finished field, wired the same way on
//! every page with a game: plain direction keys are the game's while it wants them, its
//! field is on screen and no form field or focused control needs them ([`crate::keyboard`],
//! [`crate::key_target`]); they go into the controls, and the page is told. Any other plain
//! key, or a direction key the game does not take, is offered to the page. Released keys
//! always come out (a key must never stay stuck down), a blurred window releases
//! everything, and a click on a finished field plays again.

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{HtmlCanvasElement, KeyboardEvent, Window};

use super::dom::{on, reload};
use super::{Page, PageApp};
use crate::controls::Controls;
use crate::key_target::{on_screen, target_of};
use crate::keyboard::{direction_bit, game_takes_direction, is_plain, Target};

/// What a page does with its keys.
pub(crate) trait KeyPage: PageApp {
    /// Whether the game uses the direction keys now (they must not scroll the page then).
    fn wants_direction_keys(&self) -> bool;
    /// A direction key went down and is held in the controls now.
    fn direction_pressed(&mut self, window: &Window, canvas: &HtmlCanvasElement);
    /// Any other plain key went down: whether the page took it (its default is then
    /// prevented).
    fn other_key(&mut self, e: &KeyboardEvent, window: &Window, target: Target, field_on_screen: bool) -> bool;
    /// Whether a click on the field (or Enter) plays again: the run is over.
    fn can_restart(&self) -> bool;
}

pub(crate) fn listen<A: KeyPage>(
    window: &Window,
    canvas: &HtmlCanvasElement,
    page: &Rc<RefCell<Page<A>>>,
) -> Result<(), JsValue> {
    let (down_page, down_window, down_canvas) = (Rc::clone(page), window.clone(), canvas.clone());
    on(window, "keydown", move |e| {
        if let Some(e) = e.dyn_ref::<KeyboardEvent>() {
            key_down(&down_page, &down_window, &down_canvas, e);
        }
    })?;
    let up_controls = Rc::clone(&page.borrow().controls);
    on(window, "keyup", move |e| {
        if let Some(e) = e.dyn_ref::<KeyboardEvent>() {
            key_up(&up_controls, e);
        }
    })?;
    let blur_controls = Rc::clone(&page.borrow().controls);
    on(window, "blur", move |_| blur_controls.clear())?;
    let (click_page, click_window) = (Rc::clone(page), window.clone());
    on(canvas, "click", move |_| {
        if click_page.try_borrow().is_ok_and(|p| p.app.can_restart()) {
            reload(&click_window);
        }
    })
}

fn key_down<A: KeyPage>(page: &Rc<RefCell<Page<A>>>, window: &Window, canvas: &HtmlCanvasElement, e: &KeyboardEvent) {
    if !is_plain(e.ctrl_key(), e.meta_key(), e.alt_key()) {
        return;
    }
    let Ok(mut page) = page.try_borrow_mut() else {
        return;
    };
    let target = target_of(e);
    let field_on_screen = on_screen(window, canvas);
    if let Some(bit) = direction_bit(&e.code(), &e.key()) {
        if game_takes_direction(page.app.wants_direction_keys(), target, field_on_screen) {
            // The game's: steering must not scroll the page.
            e.prevent_default();
            page.controls.keys.press(bit);
            page.controls.tilt.keyboard_used();
            page.app.direction_pressed(window, canvas);
            page.dirty = true;
            return;
        }
    }
    // Any other plain key, and a direction key the game does not take now (the replay
    // page steps with the arrows), is the page's to take or leave.
    if page.app.other_key(e, window, target, field_on_screen) {
        e.prevent_default();
        page.dirty = true;
    }
}

fn key_up(controls: &Controls, e: &KeyboardEvent) {
    // Released whatever the modifiers and wherever the focus.
    if let Some(bit) = direction_bit(&e.code(), &e.key()) {
        controls.keys.release(bit);
    }
}

/// The keys pressed while the module loaded (static/js/early-keys.js kept them: `events`,
/// and `stop()` to end its keeping), played through the page's own key handling now that
/// it listens, in their order: a direction key pressed then starts the trial as it would
/// have, and one released since is released. Call it right after [`listen`]: nothing runs
/// between the two, so no key is missed or seen twice.
pub(crate) fn replay_early<A: KeyPage>(
    window: &Window,
    canvas: &HtmlCanvasElement,
    page: &Rc<RefCell<Page<A>>>,
    early: &JsValue,
) {
    if early.is_undefined() || early.is_null() {
        return;
    }
    if let Ok(stop) = js_sys::Reflect::get(early, &"stop".into()).and_then(|f| f.dyn_into::<js_sys::Function>()) {
        let _ = stop.call0(early);
    }
    let Ok(events) = js_sys::Reflect::get(early, &"events".into()).and_then(|a| a.dyn_into::<js_sys::Array>()) else {
        return;
    };
    let controls = Rc::clone(&page.borrow().controls);
    for event in events.iter() {
        let Some(e) = event.dyn_ref::<KeyboardEvent>() else {
            continue;
        };
        match e.type_().as_str() {
            "keydown" => key_down(page, window, canvas, e),
            "keyup" => key_up(&controls, e),
            _ => {}
        }
    }
}
