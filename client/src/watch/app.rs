//! The browser side of `/watch`: builds the run from the canvas's settings, draws it with
//! the overlays every frame something changed, wires the keys (a direction key takes over,
//! H hands back, Space pauses, N steps, R watches again) and the page's buttons and
//! checkboxes, stores the finished run as an AI trial when it is one, and installs the
//! `window.swarmControl` test hook (`state()`, and `advance(n)` with `?clock=manual`).

use std::cell::RefCell;
use std::rc::Rc;

use serde_json::json;
use swarm_core::record::TrialRecord;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Element, HtmlCanvasElement, KeyboardEvent, Window};

use super::overlay::{self, Arrow, Toggles};
use super::session::{Driver, Watch};
use super::text;
use super::world::WatchSettings;
use crate::api;
use crate::canvas_fit;
use crate::controls::Controls;
use crate::game_loop::{context_2d, drive, log_draw_error, manual_clock_requested, status_element, window, PageApp};
use crate::key_target::{on_screen, target_of};
use crate::keyboard::{direction_bit, game_takes_activation, game_takes_direction, game_takes_shortcut, is_plain};
use crate::listeners::{on, reload};
use crate::outbox;
use crate::render::{Line, Renderer, FIELD_PX};
use crate::trial::Save;

struct WatchApp {
    watch: Watch,
    renderer: Renderer,
    controls: Rc<Controls>,
    toggles: Toggles,
    /// The grid's policy: fixed for the run, computed once.
    policy: Vec<Arrow>,
    status: Option<Element>,
    last_status: String,
    dirty: bool,
    manual_clock: bool,
    save: Save,
    document: Option<web_sys::Document>,
}

impl PageApp for WatchApp {
    /// One animation frame; returns the record when the run has just ended and is to be
    /// stored.
    fn frame(&mut self, now_ms: f64) -> Option<TrialRecord> {
        if !self.manual_clock {
            let controls = Rc::clone(&self.controls);
            self.dirty |= self.watch.frame(now_ms, || controls.sample()) > 0;
        }
        let record = self.end_if_finished();
        if std::mem::take(&mut self.dirty) {
            log_draw_error(self.render());
        }
        record
    }

    fn advance(&mut self, n: u32) -> u32 {
        if !self.manual_clock {
            return 0;
        }
        let controls = Rc::clone(&self.controls);
        let ran = self.watch.run_ticks(n, || controls.sample());
        self.dirty |= ran > 0;
        ran
    }

    fn redraw(&mut self) {
        log_draw_error(self.render());
    }

    /// Hidden, the run stands still (no backlog of ticks when it is back) and goes on by
    /// itself once the page is shown again: a viewer's own pause is left as it is.
    fn page_hidden(&mut self, hidden: bool) {
        if hidden {
            self.controls.clear();
        }
        self.watch.set_hidden(hidden);
        self.dirty = true;
    }

    fn state(&self) -> serde_json::Value {
        let sim = self.watch.sim();
        let (object, _) = sim.workpiece_pose(0);
        let key = self.watch.key();
        let phase = match (&self.save, self.watch.is_finished(), self.watch.is_paused()) {
            (_, false, true) => "paused",
            (_, false, false) => "running",
            (Save::Saved(_), true, _) => "saved",
            (Save::Queued { .. }, true, _) => "queued",
            (Save::Failed(_), true, _) => "error",
            (Save::NotRecorded, true, _) => "finished",
            _ => "saving",
        };
        json!({
            "phase": phase,
            "tick": sim.tick(),
            "outcome": self.watch.outcome().map(|o| o.as_str()),
            "record_outcome": self.watch.record().map(|r| r.outcome.as_str()),
            "mode": self.watch.decision().map(|d| overlay::mode_id(d.mode)),
            "driver": match self.watch.driver() { Driver::Ai => "ai", Driver::Human => "human" },
            "speed": self.watch.speed(),
            "paused": self.watch.is_paused(),
            "robots": sim.robot_count(),
            "swarm_mean": sim.swarm_moments().map(|m| json!([m.mean.x, m.mean.y])),
            "object": [object.x, object.y],
            "game": key.game,
            "variant": key.variant,
            "parameter": key.parameter,
            "seed": key.seed,
            "controller": self.watch.preset(),
            "stored": self.watch.not_stored_reason().is_none(),
            "not_stored_reason": self.watch.not_stored_reason(),
            "saved_id": match &self.save { Save::Saved(id) => Some(id.as_str()), _ => None },
            "error": match &self.save { Save::Failed(m) => Some(m.as_str()), _ => None },
            "queued": match &self.save {
                Save::Queued { reason, on_device } => json!({"reason": reason, "on_device": on_device}),
                _ => serde_json::Value::Null,
            },
        })
    }
}

impl WatchApp {
    fn end_if_finished(&mut self) -> Option<TrialRecord> {
        if !self.watch.is_finished() || self.save != Save::NotYet {
            return None;
        }
        self.dirty = true;
        self.controls.clear();
        self.sync_buttons();
        if self.watch.not_stored_reason().is_some() {
            self.save = Save::NotRecorded;
            return None;
        }
        self.save = Save::Saving;
        self.watch.record()
    }

    fn render(&mut self) -> Result<(), JsValue> {
        let sim = self.watch.sim();
        self.renderer.draw_scene(sim)?;
        if self.toggles.policy {
            self.renderer.draw_policy(&self.policy)?;
        }
        if let Some(d) = self.watch.decision() {
            let marks = overlay::marks(self.watch.pilot(), d, sim.workpiece_pose(0).0, self.toggles);
            self.renderer.draw_marks(&marks)?;
        }
        self.renderer.draw_timer(sim.tick())?;
        if self.toggles.control {
            self.renderer.draw_mode(&self.mode_label())?;
        }
        if self.watch.is_finished() {
            let lines = self.end_lines();
            let lines: Vec<Line> = lines
                .into_iter()
                .zip([32, 22, 20])
                .map(|(text, size_px)| Line { text, size_px })
                .collect();
            self.renderer.draw_end_overlay(&lines)?;
        }
        crate::bench_frames::mark_first_frame();
        let status = self.status_text();
        if status != self.last_status {
            if let Some(el) = &self.status {
                el.set_text_content(Some(&status));
            }
            self.last_status = status;
        }
        Ok(())
    }

    fn mode_name(&self) -> &'static str {
        self.watch.decision().map_or("Starting", |d| overlay::mode_name(d.mode))
    }

    fn mode_label(&self) -> String {
        let who = match self.watch.driver() {
            Driver::Ai => "AI",
            Driver::Human => "You",
        };
        let pace = if self.watch.is_paused() {
            "paused".to_owned()
        } else {
            format!("{}x", self.watch.speed())
        };
        format!("{who}: {} · {pace}", self.mode_name())
    }

    fn save_line(&self) -> String {
        match (&self.save, self.watch.not_stored_reason()) {
            (_, Some(reason)) => text::not_stored(reason),
            (Save::Saved(_), None) => text::SAVED_AI.to_owned(),
            (Save::Queued { reason, on_device }, None) => crate::text::save_queued(reason, *on_device),
            (Save::Failed(message), None) => crate::text::save_failed(message),
            _ => crate::text::SAVING.to_owned(),
        }
    }

    fn end_lines(&self) -> Vec<String> {
        let Some(outcome) = self.watch.outcome() else {
            return Vec::new();
        };
        let headline = text::headline(outcome, self.watch.sim().tick(), self.watch.timeout_ticks());
        vec![headline, self.save_line(), text::WATCH_AGAIN.to_owned()]
    }

    fn status_text(&self) -> String {
        if self.watch.is_finished() {
            return self.end_lines().join(" ");
        }
        let preset = self.watch.preset();
        format!(
            "{} {}",
            crate::text::timer(self.watch.sim().tick()),
            text::status(
                self.watch.driver(),
                preset,
                self.mode_name(),
                self.watch.speed(),
                self.watch.is_paused()
            )
        )
    }

    /// A button, key or checkbox; returns whether anything changed.
    fn act(&mut self, action: &str) -> bool {
        let controls = Rc::clone(&self.controls);
        let changed = match action {
            "pause" => {
                self.watch.toggle_pause();
                true
            }
            "step" => {
                if !self.watch.is_paused() {
                    self.watch.toggle_pause();
                }
                self.watch.step(|| controls.sample());
                true
            }
            "hand-back" => {
                self.controls.clear();
                self.watch.hand_back()
            }
            "take-over" => self.watch.take_over(),
            _ => match action.strip_prefix("speed-").and_then(|s| s.parse::<u32>().ok()) {
                Some(speed) => self.watch.set_speed(speed),
                None => false,
            },
        };
        if changed {
            self.dirty = true;
            self.sync_buttons();
        }
        changed
    }

    /// The buttons show the state: the speed pressed, Pause or Resume, Hand back only while
    /// a human steers, only Restart once the run is over.
    fn sync_buttons(&self) {
        let Some(document) = &self.document else { return };
        let Ok(buttons) = document.query_selector_all("[data-watch]") else {
            return;
        };
        let over = self.watch.is_finished();
        for i in 0..buttons.length() {
            let Some(el) = buttons.item(i).and_then(|n| n.dyn_into::<Element>().ok()) else {
                continue;
            };
            let action = el.get_attribute("data-watch").unwrap_or_default();
            let pressed = match action.strip_prefix("speed-") {
                Some(s) => Some(s == self.watch.speed().to_string()),
                None => (action == "pause").then(|| self.watch.is_paused()),
            };
            if let Some(p) = pressed {
                let _ = el.set_attribute("aria-pressed", if p { "true" } else { "false" });
            }
            if action == "pause" {
                el.set_text_content(Some(if self.watch.is_paused() { "Resume" } else { "Pause" }));
            }
            // Restart stays: it is how to watch again.
            let disabled =
                action != "restart" && (over || (action == "hand-back" && self.watch.driver() != Driver::Human));
            let _ = if disabled {
                el.set_attribute("disabled", "")
            } else {
                el.remove_attribute("disabled")
            };
        }
    }
}

/// Runs `/watch` on `canvas`. The error is also shown on the page.
pub async fn start(canvas: HtmlCanvasElement) -> Result<(), String> {
    let window = window()?;
    let status = status_element(&window);
    let built = WatchSettings::from_attributes(|name| canvas.get_attribute(name))
        .and_then(|s| s.prepare())
        .and_then(Watch::new);
    let watch = match built {
        Ok(w) => w,
        Err(message) => {
            if let Some(el) = &status {
                el.set_text_content(Some(&format!("Cannot watch this: {message}.")));
            }
            return Err(message);
        }
    };
    let ctx = context_2d(&canvas)?;
    canvas_fit::apply(&canvas, canvas_fit::measure(&window, &canvas));
    let policy = overlay::policy_arrows(watch.pilot());
    let mut toggles = Toggles::ALL_ON;
    let document = window.document();
    if let Some(doc) = &document {
        read_toggles(doc, &mut toggles);
    }
    let app = Rc::new(RefCell::new(WatchApp {
        watch,
        renderer: Renderer::new(ctx, FIELD_PX, FIELD_PX),
        controls: Rc::new(Controls::default()),
        toggles,
        policy,
        status,
        last_status: String::new(),
        dirty: true,
        manual_clock: manual_clock_requested(&window),
        save: Save::NotYet,
        document,
    }));
    app.borrow().sync_buttons();
    listen(&window, &canvas, &app).map_err(|e| api::js_error_text(&e))?;
    drive(&window, &canvas, app, save)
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
        if let (Some(name), Some(on)) = (el.get_attribute("data-overlay"), checked) {
            toggles.set(&name, on);
        }
    }
}

fn listen(window: &Window, canvas: &HtmlCanvasElement, app: &Rc<RefCell<WatchApp>>) -> Result<(), JsValue> {
    let controls = Rc::clone(&app.borrow().controls);
    let (down_app, down_controls, down_window, down_canvas) =
        (Rc::clone(app), Rc::clone(&controls), window.clone(), canvas.clone());
    on(window, "keydown", move |e| {
        let Some(e) = e.dyn_ref::<KeyboardEvent>() else { return };
        if !is_plain(e.ctrl_key(), e.meta_key(), e.alt_key()) {
            return;
        }
        let Ok(mut app) = down_app.try_borrow_mut() else { return };
        // The keys follow the play page's rules (crate::keyboard): the run's while its
        // field is on screen and no form field or focused button needs them.
        let target = target_of(e);
        let field_on_screen = on_screen(&down_window, &down_canvas);
        if let Some(bit) = direction_bit(&e.code(), &e.key()) {
            if game_takes_direction(!app.watch.is_finished(), target, field_on_screen) {
                e.prevent_default();
                down_controls.keys.press(bit);
                app.act("take-over");
            }
            return;
        }
        let space = e.code() == "Space" || e.key() == " ";
        let ours = if space {
            game_takes_activation(true, target, field_on_screen)
        } else {
            game_takes_shortcut(target, field_on_screen)
        };
        if !ours {
            return;
        }
        let action = match (e.code().as_str(), e.key().as_str()) {
            ("KeyH", _) | (_, "h" | "H") => "hand-back",
            _ if space => "pause",
            ("KeyN", _) | (_, "n" | "N" | ".") => "step",
            ("Digit1", _) => "speed-1",
            ("Digit2", _) => "speed-4",
            ("Digit3", _) => "speed-16",
            ("KeyR", _) | (_, "r" | "R") => {
                reload(&down_window);
                return;
            }
            _ => return,
        };
        e.prevent_default();
        app.act(action);
    })?;
    let up_controls = Rc::clone(&controls);
    on(window, "keyup", move |e| {
        let Some(e) = e.dyn_ref::<KeyboardEvent>() else { return };
        if let Some(bit) = direction_bit(&e.code(), &e.key()) {
            up_controls.keys.release(bit);
        }
    })?;
    let blur_controls = Rc::clone(&controls);
    on(window, "blur", move |_| blur_controls.clear())?;
    let (click_app, click_window) = (Rc::clone(app), window.clone());
    on(canvas, "click", move |_| {
        if click_app.try_borrow().is_ok_and(|a| a.watch.is_finished()) {
            reload(&click_window);
        }
    })?;

    let Some(document) = window.document() else {
        return Ok(());
    };
    let buttons = document.query_selector_all("[data-watch]")?;
    for i in 0..buttons.length() {
        let Some(button) = buttons.item(i).and_then(|n| n.dyn_into::<Element>().ok()) else {
            continue;
        };
        let action = button.get_attribute("data-watch").unwrap_or_default();
        let (button_app, button_window) = (Rc::clone(app), window.clone());
        on(&button, "click", move |_| {
            if action == "restart" {
                reload(&button_window);
            } else if let Ok(mut app) = button_app.try_borrow_mut() {
                app.act(&action);
            }
        })?;
    }
    let boxes = document.query_selector_all("[data-overlay]")?;
    for i in 0..boxes.length() {
        let Some(el) = boxes.item(i).and_then(|n| n.dyn_into::<Element>().ok()) else {
            continue;
        };
        let (box_app, box_document) = (Rc::clone(app), document.clone());
        on(&el, "change", move |_| {
            if let Ok(mut app) = box_app.try_borrow_mut() {
                read_toggles(&box_document, &mut app.toggles);
                app.dirty = true;
            }
        })?;
    }
    Ok(())
}

/// Registers the run as an AI trial with its world (that call needs the server: a run
/// that cannot be registered is not stored), then hands its record to the outbox, which
/// sends it until the server acknowledges it.
async fn save(app: Rc<RefCell<WatchApp>>, record: TrialRecord) {
    let body = {
        let app = app.borrow();
        let key = app.watch.key();
        api::ai_start_body(key.game, app.watch.preset(), key.variant, &key.parameter, key.seed)
    };
    let start = match api::start_ai_trial(&body).await {
        Ok(start) => start,
        Err(message) => {
            web_sys::console::error_1(&format!("SwarmControl: storing the AI trial failed: {message}").into());
            saved(&app, Save::Failed(message));
            return;
        }
    };
    let body = api::submit_body(&start.trial_id, &record);
    outbox::submit(&start.trial_id, body, move |delivery| saved(&app, delivery.into()));
}

/// Shows where the run's record is, on the field and in the links under it.
fn saved(app: &Rc<RefCell<WatchApp>>, save: Save) {
    let mut app = app.borrow_mut();
    app.save = save;
    app.dirty = true;
    let game = app.watch.key().game;
    if let Some(section) = app.document.as_ref().and_then(|d| d.get_element_by_id("end-screen")) {
        section.set_inner_html(&text::end_links(game, matches!(app.save, Save::Saved(_))));
        let _ = section.remove_attribute("hidden");
    }
}
