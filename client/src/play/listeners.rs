//! The browser events only the play page listens to: pointer events on the canvas (mouse
//! games), device tilt (keyboard games on phones), the on-screen arrow buttons (keyboard
//! games on touch screens; [`crate::page::arrows`], where a press starts the trial) and the
//! page going away (a running trial is recorded as left).
//! The keys, the blur and the click that plays again are the page shell's
//! ([`crate::page::keys`]). Every listener lives as long as the page, so their
//! closures are leaked on purpose.

use std::cell::RefCell;
use std::rc::Rc;

use swarm_core::game::InputModel;
use wasm_bindgen::prelude::*;
use web_sys::{Element, Event, HtmlCanvasElement, Window};

use super::PlayPage;
use crate::outbox;
use crate::page::arrows;
use crate::page::dom::on;
use crate::page::keys::KeyPage;
use crate::pointer::to_world;
use crate::trial::Phase;

/// A number field of a JS object (`clientX`, `beta`…): read generically so fractional
/// pointer positions survive (web-sys gives integer `clientX`).
fn number(target: &JsValue, field: &str) -> Option<f64> {
    js_sys::Reflect::get(target, &field.into()).ok()?.as_f64()
}

/// Starts (or resumes) the trial on a player's first action.
fn begin(page: &Rc<RefCell<PlayPage>>) {
    if let Ok(mut page) = page.try_borrow_mut() {
        if page.app.trial.begin() {
            page.dirty = true;
        }
    }
}

pub(super) fn listen(window: &Window, canvas: &HtmlCanvasElement, page: &Rc<RefCell<PlayPage>>) -> Result<(), JsValue> {
    leaving(window, page)?;
    let input = page.borrow().app.trial.sim().scene().input;
    match input {
        InputModel::Mouse { .. } => pointer(canvas, page),
        InputModel::Keyboard { .. } => {
            tilt(window, page)?;
            let pressed = Rc::clone(page);
            arrows::listen(window, &page.borrow().controls, move || begin(&pressed))
        }
    }
}

/// `pagehide`: the page is going away (closed, reloaded, another page opened). A trial
/// that runs or is paused ends here as abandoned, reason `left`, and goes to the outbox,
/// sent by a request that outlives the page and otherwise at the next visit. Not when the
/// page enters the back-forward cache (`persisted`): it may come back, paused as when
/// hidden. A hidden tab is the shell's pause, not this.
fn leaving(window: &Window, page: &Rc<RefCell<PlayPage>>) -> Result<(), JsValue> {
    let leaving_page = Rc::clone(page);
    on(window, "pagehide", move |e| {
        if js_sys::Reflect::get(&e, &"persisted".into()).is_ok_and(|p| p.is_truthy()) {
            return;
        }
        let Ok(mut page) = leaving_page.try_borrow_mut() else {
            return;
        };
        if let Some(submission) = page.app.trial.page_left() {
            outbox::submit_on_leaving(&submission);
        }
    })
}

/// Mouse, pen and touch through Pointer Events. The pointer is captured on press, so a drag
/// that leaves the canvas keeps steering until the button is released.
fn pointer(canvas: &HtmlCanvasElement, page: &Rc<RefCell<PlayPage>>) -> Result<(), JsValue> {
    let controls = &Rc::clone(&page.borrow().controls);
    let world_of = {
        let canvas = canvas.clone();
        move |e: &Event| {
            let rect = canvas.get_bounding_client_rect();
            let x = number(e, "clientX").unwrap_or(0.0) - rect.left();
            let y = number(e, "clientY").unwrap_or(0.0) - rect.top();
            to_world(x, y, rect.width(), rect.height())
        }
    };
    let (down_page, down_controls, down_canvas, down_world) =
        (Rc::clone(page), Rc::clone(controls), canvas.clone(), world_of.clone());
    on(canvas, "pointerdown", move |e| {
        if down_page.try_borrow().is_ok_and(|p| p.app.can_restart()) {
            return; // the click that follows plays again
        }
        e.prevent_default();
        if let Some(id) = number(&e, "pointerId") {
            let _ = Element::set_pointer_capture(&down_canvas, id as i32);
        }
        down_controls.pointer.press(down_world(&e));
        begin(&down_page);
    })?;
    let (move_controls, move_world) = (Rc::clone(controls), world_of);
    on(canvas, "pointermove", move |e| {
        move_controls.pointer.moved(move_world(&e))
    })?;
    for kind in ["pointerup", "pointercancel", "lostpointercapture"] {
        let up_controls = Rc::clone(controls);
        on(canvas, kind, move |_| up_controls.pointer.release())?;
    }
    Ok(())
}

/// `deviceorientation` → direction keys (see [`crate::tilt`]).
fn tilt(window: &Window, page: &Rc<RefCell<PlayPage>>) -> Result<(), JsValue> {
    let (tilt_page, tilt_controls, tilt_window) = (Rc::clone(page), Rc::clone(&page.borrow().controls), window.clone());
    on(window, "deviceorientation", move |e| {
        let (Some(beta), Some(gamma)) = (number(&e, "beta"), number(&e, "gamma")) else {
            return; // desktops fire one event with nulls
        };
        let running = tilt_page
            .try_borrow()
            .is_ok_and(|p| p.app.trial.phase() == Phase::Running);
        let keys = tilt_controls
            .tilt
            .reading(beta, gamma, screen_angle(&tilt_window), running);
        if keys != 0 {
            begin(&tilt_page);
        }
    })
}

/// The screen's rotation in degrees: `screen.orientation.angle`, else the older
/// `window.orientation`.
fn screen_angle(window: &Window) -> i32 {
    let screen_angle = js_sys::Reflect::get(window, &"screen".into())
        .and_then(|s| js_sys::Reflect::get(&s, &"orientation".into()))
        .ok()
        .and_then(|o| number(&o, "angle"));
    screen_angle.or_else(|| number(window, "orientation")).unwrap_or(0.0) as i32
}
