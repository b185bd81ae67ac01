//! The browser side of a trial: asks the server for a trial, wires keyboard and mouse
//! listeners on `window`, runs the requestAnimationFrame loop over the [`Trial`] state
//! machine, submits the record at the end, and installs the `window.swarmControl` test hook.

use std::cell::RefCell;
use std::rc::Rc;

use swarm_core::record::{Outcome, TrialRecord};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, Element, HtmlCanvasElement, KeyboardEvent, MouseEvent, Window};

use crate::api;
use crate::keyboard::{direction_bit, is_plain, KeyState};
use crate::render::{Line, Renderer, PX_PER_UNIT};
use crate::text;
use crate::trial::{AbandonReason, Phase, Save, Trial};

struct App {
    trial: Trial,
    renderer: Renderer,
    status: Option<Element>,
    /// What #game-status shows, to touch the DOM (and screen readers) only on change.
    last_status: String,
    /// Something changed since the last drawing.
    dirty: bool,
    keys: Rc<KeyState>,
    /// Test mode (`?clock=manual`): ticks run only when a test calls
    /// `window.swarmControl.advance(n)`, never from frame timestamps, so a browser test can
    /// replay a key sequence tick-exactly through real keyboard events.
    manual_clock: bool,
    /// Time of the latest frame, for the pause countdown.
    now_ms: f64,
}

impl App {
    /// One animation frame. Returns the record when the trial has just finished, for the
    /// caller to submit (it needs the `Rc` to update the app when the answer comes).
    fn frame(&mut self, now_ms: f64) -> Option<TrialRecord> {
        let keys = Rc::clone(&self.keys);
        self.now_ms = now_ms;
        let was = self.trial.phase();
        if self.manual_clock {
            // Ticks come from advance(); the pause still times out in real time.
            self.trial.check_pause(now_ms);
        } else if self.trial.frame(now_ms, || keys.sample()) > 0 {
            self.dirty = true;
        }
        // The pause shows a countdown; a phase change always needs a new picture.
        self.dirty |= was != self.trial.phase() || self.trial.phase() == Phase::Paused;
        let record = self.trial.start_saving();
        if record.is_some() {
            self.keys.clear();
            self.dirty = true;
        }
        if self.dirty {
            self.dirty = false;
            if let Err(e) = self.render() {
                web_sys::console::error_2(&"SwarmControl: drawing failed:".into(), &e);
            }
        }
        record
    }

    fn render(&mut self) -> Result<(), JsValue> {
        let sim = self.trial.sim();
        self.renderer.draw_scene(sim)?;
        self.renderer.draw_timer(sim.tick())?;
        match self.trial.phase() {
            Phase::Overview => self.renderer.draw_overview(sim)?,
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
            Save::Failed(message) => text::save_failed(message),
        }
    }

    fn pause_seconds_left(&self) -> u32 {
        (self.trial.pause_left_ms(self.now_ms) / 1000.0).ceil() as u32
    }

    fn pause_lines(&self) -> Vec<Line> {
        let [a, b, c] = text::pause_lines(self.pause_seconds_left());
        vec![
            Line { text: a, size_px: 32 },
            Line { text: b, size_px: 22 },
            Line { text: c, size_px: 20 },
        ]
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
            Phase::Overview => text::overview_status(self.trial.sim().robot_count()),
            Phase::Running => text::timer(self.trial.sim().tick()),
            Phase::Paused => text::pause_lines(self.pause_seconds_left()).join(" "),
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

    /// Play again only once the record is saved (or failed to be): reloading while the
    /// submission is in flight could lose it.
    fn can_restart(&self) -> bool {
        matches!(self.trial.save(), Save::Saved(_) | Save::Failed(_))
    }

    /// Runs `n` ticks now with the keys currently held (manual-clock test mode only).
    fn advance(&mut self, n: u32) -> u32 {
        if !self.manual_clock {
            return 0;
        }
        let keys = Rc::clone(&self.keys);
        let ran = self.trial.run_ticks(n, || keys.sample());
        self.dirty |= ran > 0;
        ran
    }

    fn state(&self) -> serde_json::Value {
        let mut state = self.trial.state_json();
        state["keys_held"] = self.keys.held().0.into();
        state["px_per_unit"] = PX_PER_UNIT.into();
        state
    }
}

fn window() -> Result<Window, String> {
    web_sys::window().ok_or_else(|| "there is no browser window".to_owned())
}

fn context_2d(canvas: &HtmlCanvasElement) -> Result<CanvasRenderingContext2d, String> {
    canvas
        .get_context("2d")
        .ok()
        .flatten()
        .and_then(|c| c.dyn_into().ok())
        .ok_or_else(|| "this browser cannot draw on a canvas".to_owned())
}

fn status_element(window: &Window) -> Option<Element> {
    window.document()?.get_element_by_id("game-status")
}

fn reload(window: &Window) {
    if let Err(e) = window.location().reload() {
        web_sys::console::error_2(&"SwarmControl: reload failed:".into(), &e);
    }
}

/// Sets `window.swarmControl = { state }`, `state()` returning a plain object.
fn install_test_hook(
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
fn install_advance(hook: &js_sys::Object, app: Rc<RefCell<App>>) -> Result<(), JsValue> {
    let advance =
        Closure::<dyn Fn(u32) -> u32>::new(move |n: u32| app.try_borrow_mut().map_or(0, |mut a| a.advance(n)));
    js_sys::Reflect::set(hook, &"advance".into(), &advance.into_js_value())?;
    Ok(())
}

/// Whether the page was opened with `?clock=manual`.
fn manual_clock_requested(window: &Window) -> bool {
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
        let renderer = Renderer::new(ctx, canvas.width(), canvas.height());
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
    // Focus before the app exists: focus() can dispatch events synchronously.
    let _ = canvas.focus();

    let keys = Rc::new(KeyState::default());
    let app = Rc::new(RefCell::new(App {
        trial,
        renderer: Renderer::new(ctx, canvas.width(), canvas.height()),
        status: status_element(&window),
        last_status: String::new(),
        dirty: true,
        keys: Rc::clone(&keys),
        manual_clock: manual_clock_requested(&window),
        now_ms: 0.0,
    }));
    // Draw the overview now rather than on the first frame.
    app.borrow_mut().frame(0.0);

    listen(&window, &canvas, &app, &keys).map_err(|e| api::js_error_text(&e))?;
    let hook_app = Rc::clone(&app);
    let hook = install_test_hook(&window, move || hook_app.borrow().state()).map_err(|e| api::js_error_text(&e))?;
    install_advance(&hook, Rc::clone(&app)).map_err(|e| api::js_error_text(&e))?;
    run_frames(&window, app).map_err(|e| api::js_error_text(&e))?;
    Ok(())
}

/// Everything that can fail before the overview: the game name, the server's trial, the
/// simulation, the canvas context.
async fn prepare(window: &Window, canvas: &HtmlCanvasElement) -> Result<(Trial, CanvasRenderingContext2d), String> {
    let game = canvas
        .get_attribute("data-game")
        .filter(|g| !g.is_empty())
        .ok_or("the game canvas has no data-game attribute")?;
    let ctx = context_2d(canvas)?;
    if let Some(el) = status_element(window) {
        el.set_text_content(Some("Starting a trial…"));
    }
    let trial = Trial::new(api::start_trial(&game).await?)?;
    Ok((trial, ctx))
}

/// Keyboard on `window` (the player need not click the canvas first), blur, and click.
/// The listeners live as long as the page, so their closures are leaked on purpose.
fn listen(
    window: &Window,
    canvas: &HtmlCanvasElement,
    app: &Rc<RefCell<App>>,
    keys: &Rc<KeyState>,
) -> Result<(), JsValue> {
    let (down_app, down_keys, down_window) = (Rc::clone(app), Rc::clone(keys), window.clone());
    let keydown = Closure::<dyn FnMut(KeyboardEvent)>::new(move |e: KeyboardEvent| {
        if !is_plain(e.ctrl_key(), e.meta_key(), e.alt_key()) {
            return;
        }
        if let Some(bit) = direction_bit(&e.code(), &e.key()) {
            // Arrows would scroll the page.
            e.prevent_default();
            down_keys.press(bit);
            if let Ok(mut app) = down_app.try_borrow_mut() {
                if app.trial.begin() {
                    app.dirty = true;
                }
            }
        } else if e.key() == "Enter" && down_app.try_borrow().is_ok_and(|a| a.can_restart()) {
            e.prevent_default();
            reload(&down_window);
        }
    });
    window.add_event_listener_with_callback("keydown", keydown.as_ref().unchecked_ref())?;
    keydown.forget();

    let up_keys = Rc::clone(keys);
    let keyup = Closure::<dyn FnMut(KeyboardEvent)>::new(move |e: KeyboardEvent| {
        // Released whatever the modifiers: a key must never stay stuck down.
        if let Some(bit) = direction_bit(&e.code(), &e.key()) {
            e.prevent_default();
            up_keys.release(bit);
        }
    });
    window.add_event_listener_with_callback("keyup", keyup.as_ref().unchecked_ref())?;
    keyup.forget();

    let blur_keys = Rc::clone(keys);
    let blur = Closure::<dyn FnMut()>::new(move || blur_keys.clear());
    window.add_event_listener_with_callback("blur", blur.as_ref().unchecked_ref())?;
    blur.forget();

    let (click_app, click_window) = (Rc::clone(app), window.clone());
    let click = Closure::<dyn FnMut(MouseEvent)>::new(move |_: MouseEvent| {
        if click_app.try_borrow().is_ok_and(|a| a.can_restart()) {
            reload(&click_window);
        }
    });
    canvas.add_event_listener_with_callback("click", click.as_ref().unchecked_ref())?;
    click.forget();
    Ok(())
}

/// The requestAnimationFrame loop. It runs for the page's lifetime (cheap when idle: nothing
/// is drawn unless something changed), so a save answer arriving later is drawn by it too.
fn run_frames(window: &Window, app: Rc<RefCell<App>>) -> Result<(), JsValue> {
    type Frame = Closure<dyn FnMut(f64)>;
    let slot: Rc<RefCell<Option<Frame>>> = Rc::new(RefCell::new(None));
    let again = Rc::clone(&slot);
    let frame_window = window.clone();
    *slot.borrow_mut() = Some(Frame::new(move |now_ms: f64| {
        let record = app.borrow_mut().frame(now_ms);
        if let Some(record) = record {
            wasm_bindgen_futures::spawn_local(save(Rc::clone(&app), record));
        }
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

async fn save(app: Rc<RefCell<App>>, record: TrialRecord) {
    let trial_id = app.borrow().trial.trial_id().to_owned();
    let result = api::submit_trial(&trial_id, &record).await.map(|receipt| receipt.id);
    if let Err(message) = &result {
        web_sys::console::error_1(&format!("SwarmControl: saving the trial failed: {message}").into());
    }
    let mut app = app.borrow_mut();
    app.trial.save_done(result);
    app.dirty = true;
}
