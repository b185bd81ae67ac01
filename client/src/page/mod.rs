//! One shell for every page with a game canvas: the play page ([`crate::play`]) and `/watch`
//! ([`crate::watch::app`]) each implement [`PageApp`] for what is theirs, and the shell does
//! the rest the same way for both: the frame loop (the frame clock, or the manual clock of
//! browser tests), drawing only when something changed, `#game-status` touched only when
//! its text changes, the canvas's backing store following its size ([`canvas_fit`]), the
//! hidden page, the `window.swarmControl` test hook, and the keys ([`keys`]). [`dom`] is the
//! few DOM calls every page makes, below everything else here.

pub(crate) mod arrows;
pub(crate) mod canvas_fit;
pub(crate) mod dom;
pub(crate) mod experiments;
pub(crate) mod keys;

use std::cell::RefCell;
use std::rc::Rc;

use swarm_core::input::ControlInput;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Element, HtmlCanvasElement, Window};

use crate::api::js_error_text;
use crate::controls::Controls;
use crate::density::Governor;

/// What is a page's own: its run, its picture, its texts and its test-hook state.
pub(crate) trait PageApp: 'static {
    /// What a finished run hands over to be stored: the play page's submission, `/watch`'s
    /// record (its trial is registered only then).
    type Finished: 'static;
    /// Runs the ticks the frame clock grants at `now_ms`, each with one `input()` sample,
    /// while `more(ran)` allows another (the frame's time budget); the number run.
    fn clock_ticks(
        &mut self,
        now_ms: f64,
        input: &mut dyn FnMut() -> ControlInput,
        more: &mut dyn FnMut(u32) -> bool,
    ) -> u32;
    /// Runs `n` ticks now (the manual clock's `advance(n)`); the number run.
    fn run_ticks(&mut self, n: u32, input: &mut dyn FnMut() -> ControlInput) -> u32;
    /// Once a frame after its ticks: a pause's countdown, the end.
    fn settle(&mut self, now_ms: f64) -> Settled<Self::Finished>;
    /// Draws the picture.
    fn render(&mut self) -> Result<(), JsValue>;
    /// The text of `#game-status`.
    fn status_text(&self) -> String;
    /// The test hook's `state()`.
    fn state(&self) -> serde_json::Value;
    /// The page was hidden (`true`) or shown again (`false`); whether the picture changed.
    fn page_hidden(&mut self, hidden: bool) -> bool;
}

/// What a frame's [`PageApp::settle`] found.
pub(crate) struct Settled<F> {
    /// The picture changed.
    pub(crate) changed: bool,
    /// The run has just ended (a key held now must not act on what comes next).
    pub(crate) ended: bool,
    /// What it hands over to store (none for a run that is not recorded).
    pub(crate) record: Option<F>,
}

impl<F> Default for Settled<F> {
    fn default() -> Self {
        Self {
            changed: false,
            ended: false,
            record: None,
        }
    }
}

/// A page: its app and what the shell keeps for it.
pub(crate) struct Page<A> {
    pub(crate) app: A,
    /// The keys, pointer and tilt held, sampled once a tick.
    pub(crate) controls: Rc<Controls>,
    /// Test mode (`?clock=manual`): ticks run only when a test calls
    /// `window.swarmControl.advance(n)`, never from frame timestamps, so a browser test can
    /// replay a key sequence tick-exactly through real keyboard events.
    manual_clock: bool,
    /// Something changed since the last drawing.
    pub(crate) dirty: bool,
    status: Option<Element>,
    /// What `#game-status` shows, to touch the DOM (and screen readers) only on change.
    last_status: String,
    /// The canvas's density under the frame budget (none under the manual clock, whose
    /// frames are a test's, not the device's).
    density: Option<Density>,
}

/// A canvas and the governor of the device pixels it is drawn at.
struct Density {
    window: Window,
    canvas: HtmlCanvasElement,
    governor: Governor,
}

/// Where the density chosen is kept for the session, so the next trial starts at it.
const DENSITY_KEY: &str = "swarmcontrol.density";

impl<A: PageApp> Page<A> {
    pub(crate) fn new(window: &Window, app: A, controls: Rc<Controls>) -> Self {
        Self {
            app,
            controls,
            manual_clock: dom::manual_clock_requested(window),
            dirty: true,
            status: dom::status_element(window),
            last_status: String::new(),
            density: None,
        }
    }

    /// Lets the frames decide the canvas's density from now on (real clock only).
    fn govern_density(&mut self, window: &Window, canvas: &HtmlCanvasElement) {
        if self.manual_clock {
            return;
        }
        let storage = window.session_storage().ok().flatten();
        let kept = storage
            .and_then(|s| s.get_item(DENSITY_KEY).ok().flatten())
            .and_then(|v| v.parse().ok());
        let governor = Governor::new(window.device_pixel_ratio(), kept);
        canvas_fit::set_density(window, canvas, governor.density());
        self.density = Some(Density {
            window: window.clone(),
            canvas: canvas.clone(),
            governor,
        });
    }

    /// A frame drew at `now_ms`: the governor's measure, and its new density applied.
    fn drew(&mut self, now_ms: f64) {
        let Some(d) = &mut self.density else { return };
        let Some(density) = d.governor.drew(now_ms) else { return };
        if let Ok(Some(storage)) = d.window.session_storage() {
            let _ = storage.set_item(DENSITY_KEY, &density.to_string());
        }
        if canvas_fit::set_density(&d.window, &d.canvas, density) {
            self.redraw();
        }
    }

    /// One animation frame; what to store when the run has just ended.
    pub(crate) fn frame(&mut self, now_ms: f64) -> Option<A::Finished> {
        if !self.manual_clock {
            let controls = Rc::clone(&self.controls);
            let started = dom::now_ms();
            let mut more = |ran| crate::clock::within_budget(ran, dom::now_ms() - started);
            self.dirty |= self.app.clock_ticks(now_ms, &mut || controls.sample(), &mut more) > 0;
        }
        let settled = self.app.settle(now_ms);
        self.dirty |= settled.changed;
        if settled.ended {
            self.controls.clear();
        }
        if std::mem::take(&mut self.dirty) {
            self.redraw();
            self.drew(now_ms);
        }
        settled.record
    }

    /// `advance(n)` of the test hook: n ticks now with what is held (manual clock only).
    fn advance(&mut self, n: u32) -> u32 {
        if !self.manual_clock {
            return 0;
        }
        let controls = Rc::clone(&self.controls);
        let ran = self.app.run_ticks(n, &mut || controls.sample());
        self.dirty |= ran > 0;
        ran
    }

    /// Draws the picture and the status line now.
    pub(crate) fn redraw(&mut self) {
        dom::log_draw_error(self.app.render());
        dom::mark_first_frame();
        let status = self.app.status_text();
        if status != self.last_status {
            if let Some(el) = &self.status {
                el.set_text_content(Some(&status));
            }
            self.last_status = status;
        }
    }

    fn page_hidden(&mut self, hidden: bool) {
        if hidden {
            // The keyup of a key held now would never arrive.
            self.controls.clear();
        }
        if let Some(d) = &mut self.density {
            d.governor.paused();
        }
        self.dirty |= self.app.page_hidden(hidden);
    }
}

/// Stores what a page's finished run hands over.
type Save<A, F> = fn(Rc<RefCell<Page<A>>>, <A as PageApp>::Finished) -> F;

/// Installs the `window.swarmControl` test hook on `page`, keeps `canvas` sized to the
/// screen, tells the page when it is hidden or shown, and runs its frames for the page's
/// lifetime; what a finished run hands over goes to `save`.
pub(crate) fn drive<A: PageApp, F: std::future::Future<Output = ()> + 'static>(
    window: &Window,
    canvas: &HtmlCanvasElement,
    page: Rc<RefCell<Page<A>>>,
    save: Save<A, F>,
) -> Result<(), String> {
    // Redrawn at once, in the same task: waiting for the next frame would show the cleared
    // canvas for a frame at every step of a window resize.
    page.borrow_mut().govern_density(window, canvas);
    let resized = Rc::clone(&page);
    canvas_fit::follow(window, canvas, move || {
        if let Ok(mut page) = resized.try_borrow_mut() {
            page.redraw();
        }
    })
    .map_err(|e| js_error_text(&e))?;
    if let Some(document) = window.document() {
        let (hidden_page, hidden_document) = (Rc::clone(&page), document.clone());
        dom::on(&document, "visibilitychange", move |_| {
            if let Ok(mut page) = hidden_page.try_borrow_mut() {
                page.page_hidden(hidden_document.hidden());
            }
        })
        .map_err(|e| js_error_text(&e))?;
    }
    let hook_page = Rc::clone(&page);
    let hook = install_test_hook(window, move || hook_page.borrow().app.state()).map_err(|e| js_error_text(&e))?;
    let advance_page = Rc::clone(&page);
    install_advance(&hook, move |n| {
        advance_page.try_borrow_mut().map_or(0, |mut p| p.advance(n))
    })
    .map_err(|e| js_error_text(&e))?;
    run_frames(window, move |now_ms| {
        let record = page.borrow_mut().frame(now_ms);
        if let Some(record) = record {
            wasm_bindgen_futures::spawn_local(save(Rc::clone(&page), record));
        }
    })
    .map_err(|e| js_error_text(&e))
}

/// Sets `window.swarmControl = { state }`, `state()` returning a plain object.
pub(crate) fn install_test_hook(
    window: &Window,
    state: impl Fn() -> serde_json::Value + 'static,
) -> Result<js_sys::Object, JsValue> {
    let state =
        Closure::<dyn Fn() -> JsValue>::new(move || js_sys::JSON::parse(&state().to_string()).unwrap_or(JsValue::NULL));
    let hook = js_sys::Object::new();
    js_sys::Reflect::set(&hook, &"state".into(), &state.into_js_value())?;
    js_sys::Reflect::set(window, &"swarmControl".into(), &hook)?;
    Ok(hook)
}

/// Adds `advance(n)` to the test hook: runs n ticks with the keys held, returns the ticks run.
fn install_advance(hook: &js_sys::Object, advance: impl Fn(u32) -> u32 + 'static) -> Result<(), JsValue> {
    let advance = Closure::<dyn Fn(u32) -> u32>::new(advance);
    js_sys::Reflect::set(hook, &"advance".into(), &advance.into_js_value())?;
    Ok(())
}

/// The requestAnimationFrame loop, calling `on_frame` with each frame's timestamp. It runs
/// for the page's lifetime (cheap when idle: nothing is drawn unless something changed), so
/// a save answer arriving later is drawn by it too.
pub(crate) fn run_frames(window: &Window, mut on_frame: impl FnMut(f64) + 'static) -> Result<(), JsValue> {
    type Frame = Closure<dyn FnMut(f64)>;
    let slot: Rc<RefCell<Option<Frame>>> = Rc::new(RefCell::new(None));
    let again = Rc::clone(&slot);
    let frame_window = window.clone();
    *slot.borrow_mut() = Some(Frame::new(move |now_ms: f64| {
        on_frame(now_ms);
        if let Some(next) = again.borrow().as_ref() {
            if let Err(e) = frame_window.request_animation_frame(next.as_ref().unchecked_ref()) {
                web_sys::console::error_2(&"SwarmControl: requestAnimationFrame failed:".into(), &e);
            }
        }
    }));
    let first = slot.borrow();
    window.request_animation_frame(first.as_ref().expect("just set").as_ref().unchecked_ref())?;
    Ok(())
}
