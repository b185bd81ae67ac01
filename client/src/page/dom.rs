//! The few DOM calls every page of the client makes: the window, the canvas's 2-D context,
//! `#game-status`, event listeners, a reload, `?clock=manual`, and the first-frame mark the
//! page-weight benchmark reads. No module of the client's below this one.

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, Element, EventTarget, HtmlCanvasElement, Window};

pub(crate) fn window() -> Result<Window, String> {
    web_sys::window().ok_or_else(|| "there is no browser window".to_owned())
}

pub(crate) fn context_2d(canvas: &HtmlCanvasElement) -> Result<CanvasRenderingContext2d, String> {
    canvas
        .get_context("2d")
        .ok()
        .flatten()
        .and_then(|c| c.dyn_into().ok())
        .ok_or_else(|| "this browser cannot draw on a canvas".to_owned())
}

pub(crate) fn status_element(window: &Window) -> Option<Element> {
    window.document()?.get_element_by_id("game-status")
}

/// Listens for `kind` on `target` for the page's lifetime.
pub(crate) fn on(target: &EventTarget, kind: &str, f: impl FnMut(web_sys::Event) + 'static) -> Result<(), JsValue> {
    let closure = Closure::<dyn FnMut(web_sys::Event)>::new(f);
    target.add_event_listener_with_callback(kind, closure.as_ref().unchecked_ref())?;
    closure.forget();
    Ok(())
}

/// The page's monotonic clock in ms (`performance.now()`), for the frame's tick budget.
pub(crate) fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or_else(js_sys::Date::now, |p| p.now())
}

pub(crate) fn reload(window: &Window) {
    if let Err(e) = window.location().reload() {
        web_sys::console::error_2(&"SwarmControl: reload failed:".into(), &e);
    }
}

/// Whether the page was opened with `?clock=manual` (browser tests: ticks run only when
/// the test calls `window.swarmControl.advance(n)`).
pub(crate) fn manual_clock_requested(window: &Window) -> bool {
    window
        .location()
        .search()
        .is_ok_and(|q| q.trim_start_matches('?').split('&').any(|kv| kv == "clock=manual"))
}

/// A failed drawing goes to the console; the next frame tries again.
pub(crate) fn log_draw_error(result: Result<(), JsValue>) {
    if let Err(e) = result {
        web_sys::console::error_2(&"SwarmControl: drawing failed:".into(), &e);
    }
}

/// Marks the first drawn frame of a page, `performance.mark("swarmcontrol:first-frame")`
/// (read by `bench/page-weight.mjs`), once per page.
pub(crate) fn mark_first_frame() {
    #[cfg(target_arch = "wasm32")]
    {
        use std::cell::Cell;

        #[wasm_bindgen]
        extern "C" {
            #[wasm_bindgen(catch, js_namespace = performance, js_name = mark)]
            fn performance_mark(name: &str) -> Result<JsValue, JsValue>;
        }
        thread_local! {
            static MARKED: Cell<bool> = const { Cell::new(false) };
        }
        if !MARKED.with(|m| m.replace(true)) {
            let _ = performance_mark("swarmcontrol:first-frame");
        }
    }
}
