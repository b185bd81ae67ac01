//! Keeps a canvas's backing store at its size on screen in device pixels
//! ([`crate::backing`]), so the field is crisp on high-DPI screens and at any zoom: set once
//! before the first drawing, then again whenever the canvas's size or the screen's pixel
//! ratio changes. The page's CSS decides the size on screen (static/css/site.css); the
//! backing store never feeds back into it. The renderer scales its 600 × 600 field to
//! whatever the backing store is ([`crate::render::Renderer`]). Where frames are too slow
//! for the screen's pixel ratio, the page's density governor ([`crate::density`]) caps it
//! on the canvas ([`set_density`]), and every measure here honours the cap.

use std::rc::Rc;

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{
    AddEventListenerOptions, HtmlCanvasElement, ResizeObserver, ResizeObserverBoxOptions, ResizeObserverOptions, Window,
};

use super::dom::on;
use crate::backing::{backing_size, capped};

/// The canvas's content box in CSS pixels times the pixel ratio, as it is laid out now.
pub(crate) fn measure(window: &Window, canvas: &HtmlCanvasElement) -> (u32, u32) {
    let rect = canvas.get_bounding_client_rect();
    // The border box less the borders: client* is content plus padding, and a canvas has
    // no padding here.
    let border_x = f64::from(canvas.offset_width() - canvas.client_width());
    let border_y = f64::from(canvas.offset_height() - canvas.client_height());
    backing_size(rect.width() - border_x, rect.height() - border_y, ratio(window, canvas))
}

/// Where the density cap lives: on the canvas, so each canvas has its own and a test or
/// benchmark can read it.
const DENSITY_ATTRIBUTE: &str = "data-density";

/// Device pixels per CSS pixel for this canvas: the screen's ratio, or the cap below it.
fn ratio(window: &Window, canvas: &HtmlCanvasElement) -> f64 {
    let screen = window.device_pixel_ratio();
    match canvas
        .get_attribute(DENSITY_ATTRIBUTE)
        .and_then(|v| v.parse::<f64>().ok())
    {
        Some(cap) if cap > 0.0 && cap < screen => cap,
        _ => screen,
    }
}

/// Caps the canvas at `density` device pixels per CSS pixel (none at or above the screen's
/// ratio) and sizes it again; true if that changed the backing store (draw it again).
pub(crate) fn set_density(window: &Window, canvas: &HtmlCanvasElement, density: f64) -> bool {
    if density < window.device_pixel_ratio() {
        let _ = canvas.set_attribute(DENSITY_ATTRIBUTE, &density.to_string());
    } else {
        let _ = canvas.remove_attribute(DENSITY_ATTRIBUTE);
    }
    apply(canvas, measure(window, canvas))
}

/// Gives the canvas a backing store of `(w, h)`; true if that changed it (which also
/// cleared it: it has to be drawn again).
pub(crate) fn apply(canvas: &HtmlCanvasElement, (w, h): (u32, u32)) -> bool {
    if (canvas.width(), canvas.height()) == (w, h) {
        return false;
    }
    canvas.set_width(w);
    canvas.set_height(h);
    true
}

/// Sizes the canvas now, then follows its size for the page's lifetime, calling `redraw`
/// after every change.
pub(crate) fn follow(window: &Window, canvas: &HtmlCanvasElement, redraw: impl Fn() + 'static) -> Result<(), JsValue> {
    let redraw: Rc<dyn Fn()> = Rc::new(redraw);
    if apply(canvas, measure(window, canvas)) {
        redraw();
    }
    observe_size(window, canvas, Rc::clone(&redraw))?;
    watch_pixel_ratio(window, canvas, redraw);
    Ok(())
}

/// A ResizeObserver on the canvas, in exact device pixels where the browser reports them
/// (`device-pixel-content-box`: Chromium, Firefox), else measured; window resizes where
/// there is no ResizeObserver at all.
fn observe_size(window: &Window, canvas: &HtmlCanvasElement, redraw: Rc<dyn Fn()>) -> Result<(), JsValue> {
    let (w, c, r) = (window.clone(), canvas.clone(), Rc::clone(&redraw));
    let changed = Closure::<dyn FnMut(js_sys::Array)>::new(move |entries: js_sys::Array| {
        let measured = measure(&w, &c);
        let exact = entries.iter().last().and_then(|entry| device_pixels(&entry));
        if apply(&c, exact.filter(|e| agrees(*e, measured)).unwrap_or(measured)) {
            r();
        }
    });
    match ResizeObserver::new(changed.as_ref().unchecked_ref()) {
        Ok(observer) => {
            if device_pixel_box_supported() {
                let options = ResizeObserverOptions::new();
                options.set_box(ResizeObserverBoxOptions::DevicePixelContentBox);
                observer.observe_with_options(canvas, &options);
            } else {
                observer.observe(canvas);
            }
            // The observer lives on in the document while the canvas does; the callback
            // must live as long.
            changed.forget();
            Ok(())
        }
        Err(_) => {
            let (w, c) = (window.clone(), canvas.clone());
            on(window, "resize", move |_| {
                if apply(&c, measure(&w, &c)) {
                    redraw();
                }
            })
        }
    }
}

/// Whether ResizeObserver reports device-pixel sizes (it throws on the box option if not).
fn device_pixel_box_supported() -> bool {
    let global = js_sys::global();
    js_sys::Reflect::get(&global, &"ResizeObserverEntry".into())
        .and_then(|class| js_sys::Reflect::get(&class, &"prototype".into()))
        .and_then(|prototype| js_sys::Reflect::has(&prototype, &"devicePixelContentBoxSize".into()))
        .unwrap_or(false)
}

/// Whether the browser's device-pixel size is the measured one but for rounding. It is
/// the more exact, but Chromium's device emulation (DevTools, the phone viewport of the
/// browser tests) reports it at the real screen's ratio, not the emulated one, and under a
/// density cap it is not what is drawn.
fn agrees(exact: (u32, u32), measured: (u32, u32)) -> bool {
    exact.0.abs_diff(measured.0) <= 2 && exact.1.abs_diff(measured.1) <= 2
}

/// An entry's `devicePixelContentBoxSize`, if the browser gives one.
fn device_pixels(entry: &JsValue) -> Option<(u32, u32)> {
    let sizes = js_sys::Reflect::get(entry, &"devicePixelContentBoxSize".into()).ok()?;
    let first = js_sys::Reflect::get(&sizes, &0.into()).ok()?;
    let number = |field: &str| js_sys::Reflect::get(&first, &field.into()).ok()?.as_f64();
    // The canvas is laid out horizontally: inline is its width, block its height.
    Some(capped(number("inlineSize")?, number("blockSize")?))
}

/// The pixel ratio can change with nothing resized that every browser's observer sees (a
/// window dragged to another screen, where device pixels are not observed): a media query
/// on the current ratio fires once it no longer holds, and is then set up for the new one.
fn watch_pixel_ratio(window: &Window, canvas: &HtmlCanvasElement, redraw: Rc<dyn Fn()>) {
    let query = format!("(resolution: {}dppx)", window.device_pixel_ratio());
    let Ok(Some(list)) = window.match_media(&query) else {
        return;
    };
    let (w, c) = (window.clone(), canvas.clone());
    let changed = Closure::once_into_js(move || {
        if apply(&c, measure(&w, &c)) {
            redraw();
        }
        watch_pixel_ratio(&w, &c, redraw);
    });
    let once = AddEventListenerOptions::new();
    once.set_once(true);
    let _ =
        list.add_event_listener_with_callback_and_add_event_listener_options("change", changed.unchecked_ref(), &once);
}
