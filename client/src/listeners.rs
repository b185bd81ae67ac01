//! The browser events a trial listens to: keys on `window` (the player need not click the
//! canvas first), pointer events on the canvas (mouse games), device tilt (keyboard games on
//! phones), the on-screen arrow buttons (keyboard games on touch screens), blur, and the
//! click or Enter that plays again. Every listener lives as long as the page, so their
//! closures are leaked on purpose.
//!
//! Keys are the game's only when it can use them ([`crate::keyboard::game_takes_direction`]);
//! otherwise they do what they do on any page, scrolling first of all.

use std::cell::RefCell;
use std::rc::Rc;

use swarm_core::game::InputModel;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Element, Event, EventTarget, HtmlCanvasElement, KeyboardEvent, Window};

use crate::controls::Controls;
use crate::game_loop::App;
use crate::key_target::{on_screen, reveal, target_of};
use crate::keyboard::{direction_bit, game_takes_activation, game_takes_direction, is_plain};
use crate::pointer::to_world;
use crate::trial::Phase;

/// A number field of a JS object (`clientX`, `beta`…): read generically so fractional
/// pointer positions survive (web-sys gives integer `clientX`).
fn number(target: &JsValue, field: &str) -> Option<f64> {
    js_sys::Reflect::get(target, &field.into()).ok()?.as_f64()
}

pub(crate) fn on(target: &EventTarget, kind: &str, f: impl FnMut(Event) + 'static) -> Result<(), JsValue> {
    let closure = Closure::<dyn FnMut(Event)>::new(f);
    target.add_event_listener_with_callback(kind, closure.as_ref().unchecked_ref())?;
    closure.forget();
    Ok(())
}

pub(crate) fn reload(window: &Window) {
    if let Err(e) = window.location().reload() {
        web_sys::console::error_2(&"SwarmControl: reload failed:".into(), &e);
    }
}

/// Starts (or resumes) the trial on a player's first action.
fn begin(app: &Rc<RefCell<App>>) {
    if let Ok(mut app) = app.try_borrow_mut() {
        if app.trial.begin() {
            app.dirty = true;
        }
    }
}

pub(crate) fn listen(window: &Window, canvas: &HtmlCanvasElement, app: &Rc<RefCell<App>>) -> Result<(), JsValue> {
    let controls = Rc::clone(&app.borrow().controls);
    let input = app.borrow().trial.sim().scene().input;
    keyboard(window, canvas, app, &controls)?;
    match input {
        InputModel::Mouse { .. } => pointer(canvas, app, &controls)?,
        InputModel::Keyboard { .. } => {
            tilt(window, app, &controls)?;
            arrow_buttons(window, app, &controls)?;
        }
    }
    let blur_controls = Rc::clone(&controls);
    on(window, "blur", move |_| blur_controls.clear())?;

    let (click_app, click_window) = (Rc::clone(app), window.clone());
    on(canvas, "click", move |_| {
        if click_app.try_borrow().is_ok_and(|a| a.can_restart()) {
            reload(&click_window);
        }
    })
}

fn keyboard(
    window: &Window,
    canvas: &HtmlCanvasElement,
    app: &Rc<RefCell<App>>,
    controls: &Rc<Controls>,
) -> Result<(), JsValue> {
    let (down_app, down_controls, down_window, down_canvas) =
        (Rc::clone(app), Rc::clone(controls), window.clone(), canvas.clone());
    on(window, "keydown", move |e| {
        let Some(e) = e.dyn_ref::<KeyboardEvent>() else { return };
        if !is_plain(e.ctrl_key(), e.meta_key(), e.alt_key()) {
            return;
        }
        let Ok(app) = down_app.try_borrow() else { return };
        let target = target_of(e);
        let field_on_screen = on_screen(&down_window, &down_canvas);
        if let Some(bit) = direction_bit(&e.code(), &e.key()) {
            if !game_takes_direction(app.wants_direction_keys(), target, field_on_screen) {
                return;
            }
            // The game's: steering must not scroll the page.
            e.prevent_default();
            let starts = app.trial.phase() == Phase::Overview;
            drop(app);
            down_controls.keys.press(bit);
            down_controls.tilt.keyboard_used();
            begin(&down_app);
            if starts {
                reveal(&down_window, &down_canvas);
            }
        } else if e.key() == "Enter" && game_takes_activation(app.can_restart(), target, field_on_screen) {
            e.prevent_default();
            reload(&down_window);
        }
    })?;
    let up_controls = Rc::clone(controls);
    on(window, "keyup", move |e| {
        let Some(e) = e.dyn_ref::<KeyboardEvent>() else { return };
        // Released whatever the modifiers and wherever the focus: a key must never stay
        // stuck down.
        if let Some(bit) = direction_bit(&e.code(), &e.key()) {
            up_controls.keys.release(bit);
        }
    })
}

/// Mouse, pen and touch through Pointer Events. The pointer is captured on press, so a drag
/// that leaves the canvas keeps steering until the button is released.
fn pointer(canvas: &HtmlCanvasElement, app: &Rc<RefCell<App>>, controls: &Rc<Controls>) -> Result<(), JsValue> {
    let world_of = {
        let canvas = canvas.clone();
        move |e: &Event| {
            let rect = canvas.get_bounding_client_rect();
            let x = number(e, "clientX").unwrap_or(0.0) - rect.left();
            let y = number(e, "clientY").unwrap_or(0.0) - rect.top();
            to_world(x, y, rect.width(), rect.height())
        }
    };
    let (down_app, down_controls, down_canvas, down_world) =
        (Rc::clone(app), Rc::clone(controls), canvas.clone(), world_of.clone());
    on(canvas, "pointerdown", move |e| {
        if down_app.try_borrow().is_ok_and(|a| a.can_restart()) {
            return; // the click that follows plays again
        }
        e.prevent_default();
        if let Some(id) = number(&e, "pointerId") {
            let _ = Element::set_pointer_capture(&down_canvas, id as i32);
        }
        down_controls.pointer.press(down_world(&e));
        begin(&down_app);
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
fn tilt(window: &Window, app: &Rc<RefCell<App>>, controls: &Rc<Controls>) -> Result<(), JsValue> {
    let (tilt_app, tilt_controls, tilt_window) = (Rc::clone(app), Rc::clone(controls), window.clone());
    on(window, "deviceorientation", move |e| {
        let (Some(beta), Some(gamma)) = (number(&e, "beta"), number(&e, "gamma")) else {
            return; // desktops fire one event with nulls
        };
        let running = tilt_app.try_borrow().is_ok_and(|a| a.trial.phase() == Phase::Running);
        let keys = tilt_controls
            .tilt
            .reading(beta, gamma, screen_angle(&tilt_window), running);
        if keys != 0 {
            begin(&tilt_app);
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

/// The on-screen arrows (`<button data-arrow="left">` …), shown on touch screens by the
/// page's CSS: held like keys.
fn arrow_buttons(window: &Window, app: &Rc<RefCell<App>>, controls: &Rc<Controls>) -> Result<(), JsValue> {
    let Some(document) = window.document() else {
        return Ok(());
    };
    let buttons = document.query_selector_all("[data-arrow]")?;
    for i in 0..buttons.length() {
        let Some(button) = buttons.item(i) else { continue };
        let Some(element) = button.dyn_ref::<Element>() else {
            continue;
        };
        let bit = match element.get_attribute("data-arrow").as_deref() {
            Some(name) => direction_bit("", arrow_key(name)),
            None => None,
        };
        let Some(bit) = bit else { continue };
        let (down_app, down_controls, down_element) = (Rc::clone(app), Rc::clone(controls), element.clone());
        on(&button, "pointerdown", move |e| {
            e.prevent_default();
            if let Some(id) = number(&e, "pointerId") {
                let _ = down_element.set_pointer_capture(id as i32);
            }
            down_controls.keys.press(bit);
            begin(&down_app);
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
