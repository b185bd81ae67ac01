//! The browser side of a trial: asks the server for a trial (or builds a sandbox one),
//! wires the listeners ([`crate::listeners`]), runs the requestAnimationFrame loop over the
//! [`Trial`] state machine, hands the record to the [`outbox`] at the end (which sends it
//! until the server acknowledges it) and then shows the end screen, and installs the
//! `window.swarmControl` test hook. For every page with a game canvas ([`drive`]): the
//! canvas's backing store follows its size on screen ([`crate::canvas_fit`]), and the game
//! pauses while the page is hidden.

use std::cell::RefCell;
use std::rc::Rc;

use swarm_core::record::{Outcome, TrialRecord};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, Element, HtmlCanvasElement, Window};

use crate::api;
use crate::canvas_fit;
use crate::controls::Controls;
use crate::end_screen;
use crate::listeners;
use crate::outbox::{self, Delivery};
use crate::page_config::{self, Mode};
use crate::render::{Line, Renderer, FIELD_PX, PX_PER_UNIT};
use crate::text;
use crate::trial::{AbandonReason, PauseReason, Phase, Save, Trial};

pub(crate) struct App {
    pub(crate) trial: Trial,
    renderer: Renderer,
    status: Option<Element>,
    /// What #game-status shows, to touch the DOM (and screen readers) only on change.
    last_status: String,
    /// Something changed since the last drawing.
    pub(crate) dirty: bool,
    pub(crate) controls: Rc<Controls>,
    /// Test mode (`?clock=manual`): ticks run only when a test calls
    /// `window.swarmControl.advance(n)`, never from frame timestamps, so a browser test can
    /// replay a key sequence tick-exactly through real keyboard events.
    manual_clock: bool,
    /// The page shows its on-screen arrows (a touch screen), so the instructions name them.
    on_screen_arrows: bool,
    /// Time of the latest frame, for the pause countdown.
    now_ms: f64,
}

impl PageApp for App {
    /// One animation frame. Returns the record when the trial has just finished, for the
    /// caller to submit (it needs the `Rc` to update the app when the answer comes).
    fn frame(&mut self, now_ms: f64) -> Option<TrialRecord> {
        let controls = Rc::clone(&self.controls);
        self.now_ms = now_ms;
        let was = self.trial.phase();
        if self.manual_clock {
            // Ticks come from advance(); the pause still times out in real time.
            self.trial.check_pause(now_ms);
        } else if self.trial.frame(now_ms, || controls.sample()) > 0 {
            self.dirty = true;
        }
        // The pause shows a countdown; a phase change always needs a new picture.
        self.dirty |= was != self.trial.phase() || self.trial.phase() == Phase::Paused;
        let record = self.trial.start_saving();
        if record.is_some() || (self.trial.is_sandbox() && matches!(self.trial.phase(), Phase::Finished(_))) {
            self.controls.clear();
            self.dirty |= record.is_some();
        }
        if std::mem::take(&mut self.dirty) {
            log_draw_error(self.render());
        }
        record
    }

    /// Runs `n` ticks now with the keys and pointer currently held (manual-clock test mode
    /// only).
    fn advance(&mut self, n: u32) -> u32 {
        if !self.manual_clock {
            return 0;
        }
        let controls = Rc::clone(&self.controls);
        let ran = self.trial.run_ticks(n, || controls.sample());
        self.dirty |= ran > 0;
        ran
    }

    fn redraw(&mut self) {
        log_draw_error(self.render());
    }

    fn page_hidden(&mut self, hidden: bool) {
        if hidden {
            // The keyup of a key held now would never arrive.
            self.controls.clear();
            self.dirty |= self.trial.page_hidden();
        }
    }

    fn state(&self) -> serde_json::Value {
        let mut state = self.trial.state_json();
        state["keys_held"] = self.controls.keys.held().0.into();
        state["pointer_held"] = serde_json::to_value(self.controls.pointer.held()).unwrap_or_default();
        state["px_per_unit"] = PX_PER_UNIT.into();
        state
    }
}

impl App {
    fn render(&mut self) -> Result<(), JsValue> {
        let sim = self.trial.sim();
        self.renderer.draw_scene(sim)?;
        self.renderer.draw_timer(sim.tick())?;
        match self.trial.phase() {
            Phase::Overview => self.renderer.draw_overview(sim, self.play())?,
            Phase::Running => {}
            Phase::Paused => self.renderer.draw_end_overlay(&self.pause_lines())?,
            Phase::Finished(_) => self.renderer.draw_end_overlay(&self.end_lines())?,
        }
        let status = self.status_text();
        if status != self.last_status {
            if let Some(el) = &self.status {
                el.set_text_content(Some(&status));
            }
            self.last_status = status;
        }
        Ok(())
    }

    fn headline(&self) -> String {
        match self.trial.phase() {
            Phase::Finished(Outcome::Abandoned) if self.trial.abandon_reason() == Some(AbandonReason::Inactivity) => {
                text::INACTIVE_HEADLINE.to_owned()
            }
            Phase::Finished(Outcome::Abandoned) => text::abandoned_headline(self.trial.max_ticks()),
            _ => text::won_headline(self.trial.sim().tick()),
        }
    }

    fn save_line(&self) -> String {
        match self.trial.save() {
            Save::NotYet | Save::Saving => text::SAVING.to_owned(),
            Save::Saved(_) => text::SAVED.to_owned(),
            Save::Queued { reason, on_device } => text::save_queued(reason, *on_device),
            Save::Failed(message) => text::save_failed(message),
            Save::NotRecorded => text::SANDBOX_NOTE.to_owned(),
        }
    }

    fn pause_seconds_left(&self) -> u32 {
        (self.trial.pause_left_ms(self.now_ms) / 1000.0).ceil() as u32
    }

    fn pause_lines(&self) -> Vec<Line> {
        self.pause_text()
            .into_iter()
            .zip([32, 22, 20])
            .map(|(text, size_px)| Line { text, size_px })
            .collect()
    }

    /// The pause's lines: a countdown in an idle pause, none after the page was hidden.
    fn pause_text(&self) -> Vec<String> {
        match self.trial.pause_reason() {
            PauseReason::Idle => Vec::from(text::pause_lines(self.pause_seconds_left(), self.play())),
            PauseReason::Hidden => Vec::from(text::hidden_pause_lines(self.play())),
        }
    }

    fn end_lines(&self) -> Vec<Line> {
        let mut lines = vec![
            Line {
                text: self.headline(),
                size_px: 32,
            },
            Line {
                text: self.save_line(),
                size_px: 22,
            },
        ];
        if self.can_restart() {
            lines.push(Line {
                text: text::PLAY_AGAIN.to_owned(),
                size_px: 20,
            });
        }
        lines
    }

    fn status_text(&self) -> String {
        match self.trial.phase() {
            Phase::Overview => text::overview_status(self.trial.sim().robot_count(), self.play()),
            Phase::Running => text::timer(self.trial.sim().tick()),
            Phase::Paused => self.pause_text().join(" "),
            Phase::Finished(_) => {
                let mut s = format!("{} {}", self.headline(), self.save_line());
                if self.can_restart() {
                    s.push(' ');
                    s.push_str(text::PLAY_AGAIN);
                }
                s
            }
        }
    }

    fn input_model(&self) -> swarm_core::game::InputModel {
        self.trial.sim().scene().input
    }

    /// How this page is played, for the instructions.
    fn play(&self) -> text::Play {
        text::Play::of(self.input_model(), self.on_screen_arrows)
    }

    /// Whether the game uses the direction keys now: a keyboard game before or during play
    /// (a key starts it, steers it, ends a pause). Mouse games never do, and no game once
    /// it is over, so the keys scroll the page as usual then.
    pub(crate) fn wants_direction_keys(&self) -> bool {
        matches!(self.input_model(), swarm_core::game::InputModel::Keyboard { .. })
            && matches!(self.trial.phase(), Phase::Overview | Phase::Running | Phase::Paused)
    }

    /// Play again once the record is saved, refused, or queued on this device (the next
    /// page sends it); not while the first attempt is in flight (its answer is what the
    /// player came for), nor when the browser keeps it in this page's memory only, where a
    /// reload would lose it. A sandbox game restarts once it is over.
    pub(crate) fn can_restart(&self) -> bool {
        match self.trial.save() {
            Save::Saved(_) | Save::Failed(_) => true,
            Save::Queued { on_device, .. } => *on_device,
            Save::NotRecorded => matches!(self.trial.phase(), Phase::Finished(_)),
            Save::NotYet | Save::Saving => false,
        }
    }
}

/// A failed drawing goes to the console; the next frame tries again.
pub(crate) fn log_draw_error(result: Result<(), JsValue>) {
    if let Err(e) = result {
        web_sys::console::error_2(&"SwarmControl: drawing failed:".into(), &e);
    }
}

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
pub(crate) fn install_advance(hook: &js_sys::Object, advance: impl Fn(u32) -> u32 + 'static) -> Result<(), JsValue> {
    let advance = Closure::<dyn Fn(u32) -> u32>::new(advance);
    js_sys::Reflect::set(hook, &"advance".into(), &advance.into_js_value())?;
    Ok(())
}

/// Whether the page shows its on-screen arrows: the CSS shows `.touch-arrows` where the
/// primary pointer is coarse (phones, tablets), so the same media query. Read once: a
/// device does not change its primary pointer during a trial.
fn on_screen_arrows_shown(window: &Window) -> bool {
    let has_arrows = window
        .document()
        .and_then(|d| d.query_selector(".touch-arrows").ok().flatten())
        .is_some();
    has_arrows
        && window
            .match_media("(pointer: coarse)")
            .ok()
            .flatten()
            .is_some_and(|m| m.matches())
}

/// Whether the page was opened with `?clock=manual`.
pub(crate) fn manual_clock_requested(window: &Window) -> bool {
    window
        .location()
        .search()
        .is_ok_and(|q| q.trim_start_matches('?').split('&').any(|kv| kv == "clock=manual"))
}

/// Shows why no trial could be started, on the canvas and in #game-status, and exposes it to
/// the test hook as phase "error".
fn show_start_failure(window: &Window, canvas: &HtmlCanvasElement, message: &str) {
    let full = format!("Could not start a trial: {message}");
    if let Some(el) = status_element(window) {
        el.set_text_content(Some(&format!("{full}. Reload the page to try again.")));
    }
    if let Ok(ctx) = context_2d(canvas) {
        canvas_fit::apply(canvas, canvas_fit::measure(window, canvas));
        let renderer = Renderer::new(ctx, FIELD_PX, FIELD_PX);
        let _ = renderer.draw_message(&[
            Line {
                text: "Could not start a trial".to_owned(),
                size_px: 28,
            },
            Line {
                text: message.to_owned(),
                size_px: 20,
            },
            Line {
                text: "Reload the page to try again.".to_owned(),
                size_px: 20,
            },
        ]);
    }
    let message = message.to_owned();
    let _ = install_test_hook(window, move || {
        serde_json::json!({
            "phase": "error", "tick": 0, "robots": 0, "swarm_mean": null, "object": null,
            "goal": null, "trial_id": null, "saved_id": null, "error": message,
        })
    });
}

/// Starts a trial of the game named by the canvas's `data-game` and runs it.
/// Resolves once the overview is on screen; the rest runs from callbacks. The error is the
/// sentence also shown on the canvas and in #game-status.
pub async fn start(canvas: HtmlCanvasElement) -> Result<(), String> {
    let window = window()?;
    let (trial, ctx) = match prepare(&window, &canvas).await {
        Ok(ready) => ready,
        Err(message) => {
            show_start_failure(&window, &canvas, &message);
            return Err(format!("Could not start a trial: {message}"));
        }
    };
    // Focus before the app exists: focus() can dispatch events synchronously. It also
    // scrolls the field into view.
    let _ = canvas.focus();
    // The backing store at the screen's resolution before the first picture.
    canvas_fit::apply(&canvas, canvas_fit::measure(&window, &canvas));

    let controls = Rc::new(Controls::default());
    let app = Rc::new(RefCell::new(App {
        trial,
        renderer: Renderer::new(ctx, FIELD_PX, FIELD_PX),
        status: status_element(&window),
        last_status: String::new(),
        dirty: true,
        controls,
        manual_clock: manual_clock_requested(&window),
        on_screen_arrows: on_screen_arrows_shown(&window),
        now_ms: 0.0,
    }));
    // Draw the overview now rather than on the first frame.
    app.borrow_mut().frame(0.0);
    crate::bench_frames::mark_first_frame();

    listeners::listen(&window, &canvas, &app).map_err(|e| api::js_error_text(&e))?;
    drive(&window, &canvas, app, save)
}

/// What [`drive`] needs of a page's app (the trial's here, `/watch`'s in
/// [`crate::watch::app`]).
pub(crate) trait PageApp: 'static {
    /// One animation frame; the record when the page's trial has just ended and is to be
    /// stored.
    fn frame(&mut self, now_ms: f64) -> Option<TrialRecord>;
    /// The test hook's `state()`.
    fn state(&self) -> serde_json::Value;
    /// The test hook's `advance(n)` (manual-clock test mode only).
    fn advance(&mut self, n: u32) -> u32;
    /// Draws the picture again now (the canvas was resized, which cleared it).
    fn redraw(&mut self);
    /// The page was hidden (`true`) or shown again (`false`).
    fn page_hidden(&mut self, hidden: bool);
}

/// Installs the `window.swarmControl` test hook on `app`, keeps `canvas` sized to the
/// screen, tells `app` when the page is hidden or shown, and runs its frames for the page's
/// lifetime; a finished record goes to `save`.
pub(crate) fn drive<A: PageApp, F: std::future::Future<Output = ()> + 'static>(
    window: &Window,
    canvas: &HtmlCanvasElement,
    app: Rc<RefCell<A>>,
    save: fn(Rc<RefCell<A>>, TrialRecord) -> F,
) -> Result<(), String> {
    // Redrawn at once, in the same task: waiting for the next frame would show the cleared
    // canvas for a frame at every step of a window resize.
    let resized_app = Rc::clone(&app);
    canvas_fit::follow(window, canvas, move || {
        if let Ok(mut app) = resized_app.try_borrow_mut() {
            app.redraw();
        }
    })
    .map_err(|e| api::js_error_text(&e))?;
    if let Some(document) = window.document() {
        let (hidden_app, hidden_document) = (Rc::clone(&app), document.clone());
        listeners::on(&document, "visibilitychange", move |_| {
            if let Ok(mut app) = hidden_app.try_borrow_mut() {
                app.page_hidden(hidden_document.hidden());
            }
        })
        .map_err(|e| api::js_error_text(&e))?;
    }
    let hook_app = Rc::clone(&app);
    let hook = install_test_hook(window, move || hook_app.borrow().state()).map_err(|e| api::js_error_text(&e))?;
    let advance_app = Rc::clone(&app);
    install_advance(&hook, move |n| {
        advance_app.try_borrow_mut().map_or(0, |mut a| a.advance(n))
    })
    .map_err(|e| api::js_error_text(&e))?;
    run_frames(window, move |now_ms| {
        let record = app.borrow_mut().frame(now_ms);
        if let Some(record) = record {
            wasm_bindgen_futures::spawn_local(save(Rc::clone(&app), record));
        }
    })
    .map_err(|e| api::js_error_text(&e))
}

/// Everything that can fail before the overview: the page's mode, the server's trial (or
/// the sandbox's), the simulation, the canvas context.
async fn prepare(window: &Window, canvas: &HtmlCanvasElement) -> Result<(Trial, CanvasRenderingContext2d), String> {
    let mode = page_config::mode(|name| canvas.get_attribute(name))?;
    let ctx = context_2d(canvas)?;
    let trial = match mode {
        Mode::Experiment { game } => {
            if let Some(el) = status_element(window) {
                el.set_text_content(Some("Starting a trial…"));
            }
            Trial::new(api::start_trial(&game).await?)?
        }
        Mode::Sandbox { start, view } => Trial::sandbox(start, view)?,
    };
    Ok((trial, ctx))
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

/// Hands the record to the outbox, which stores it and sends it until the server
/// acknowledges it; the end overlay follows every answer, and the end screen comes with the
/// acknowledgement (at once, or after a retry on this page).
async fn save(app: Rc<RefCell<App>>, record: TrialRecord) {
    let (trial_id, start) = {
        let app = app.borrow();
        (app.trial.trial_id().to_owned(), app.trial.start().clone())
    };
    let body = api::submit_body(&trial_id, &record);
    let id = trial_id.clone();
    outbox::submit(&trial_id, body, move |delivery| {
        {
            let mut app = app.borrow_mut();
            app.trial.delivered(delivery);
            app.dirty = true;
        }
        if matches!(delivery, Delivery::Stored(_)) {
            let (id, game, parameter) = (id.clone(), start.game.clone(), start.parameter.clone());
            wasm_bindgen_futures::spawn_local(async move { end_screen::show(&id, &game, &parameter).await });
        }
    });
}
