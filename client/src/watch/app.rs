//! The browser side of `/watch`, on the page shell ([`crate::page`]): builds the run from
//! the canvas's settings, draws it with the overlays, takes the keys (a direction key takes
//! over, H hands back, Space pauses, N steps, 1/2/3 the speeds, R watches again) and the
//! page's buttons and checkboxes (their words: `swarm_core::watch_protocol`), and stores
//! the finished run as an AI trial when it is one.

use std::cell::RefCell;
use std::rc::Rc;

use serde_json::json;
use swarm_core::input::ControlInput;
use swarm_core::record::TrialRecord;
use swarm_core::trial_protocol::Submission;
use swarm_core::watch_protocol::WatchAction;
use wasm_bindgen::prelude::*;
use web_sys::{HtmlCanvasElement, KeyboardEvent, Window};

use super::buttons::{
    asked_speed, built_or_shown, listen, page_toggles, remember_speed, run_key, sync_buttons, Buttons,
};
use super::overlay::{self, Toggles};
use super::session::{Driver, Watch};
use super::text;
use super::world::WatchSettings;
use crate::api;
use crate::controls::Controls;
use crate::keyboard::Target;
use crate::outbox;
use crate::page::arrows;
use crate::page::canvas_fit;
use crate::page::dom::{context_2d, reload, window};
use crate::page::keys::{self, KeyPage};
use crate::page::{drive, Page, PageApp, Settled};
use crate::render::controller::Arrow;
use crate::render::{Line, Renderer, FIELD_PX};
use crate::trial::Save;

struct WatchApp {
    watch: Watch,
    renderer: Renderer,
    /// The keys held (the same the shell samples), cleared when the human hands back.
    controls: Rc<Controls>,
    toggles: Toggles,
    /// The grid's policy: fixed for the run, computed once.
    policy: Vec<Arrow>,
    save: Save,
    document: Option<web_sys::Document>,
}

type WatchPage = Page<WatchApp>;

impl PageApp for WatchApp {
    type Finished = TrialRecord;

    fn clock_ticks(
        &mut self,
        now_ms: f64,
        input: &mut dyn FnMut() -> ControlInput,
        more: &mut dyn FnMut(u32) -> bool,
    ) -> u32 {
        self.watch.frame_within(now_ms, input, more)
    }

    fn run_ticks(&mut self, n: u32, input: &mut dyn FnMut() -> ControlInput) -> u32 {
        self.watch.run_ticks(n, input)
    }

    fn settle(&mut self, _now_ms: f64) -> Settled<TrialRecord> {
        self.end_if_finished()
    }

    fn render(&mut self) -> Result<(), JsValue> {
        self.draw()
    }

    fn status_text(&self) -> String {
        self.status_line()
    }

    /// Hidden, the run stands still (no backlog of ticks when it is back) and goes on by
    /// itself once the page is shown again: a viewer's own pause is left as it is.
    fn page_hidden(&mut self, hidden: bool) -> bool {
        self.watch.set_hidden(hidden);
        true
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
    /// The first frame after the run ended: its record to store, unless it is not one.
    fn end_if_finished(&mut self) -> Settled<TrialRecord> {
        if !self.watch.is_finished() || self.save != Save::NotYet {
            return Settled::default();
        }
        self.sync_buttons();
        let record = if self.watch.not_stored_reason().is_some() {
            self.save = Save::NotRecorded;
            None
        } else {
            self.save = Save::Saving;
            self.watch.record()
        };
        Settled {
            changed: true,
            ended: true,
            record,
        }
    }

    fn draw(&mut self) -> Result<(), JsValue> {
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
            self.renderer.draw_corner_label(&self.mode_label())?;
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

    fn status_line(&self) -> String {
        if self.watch.is_finished() {
            return self.end_lines().join(" ");
        }
        let preset = self.watch.preset();
        // No timer: the live region is read out at each change (the time is on the field).
        text::status(
            self.watch.driver(),
            preset,
            self.mode_name(),
            self.watch.speed(),
            self.watch.is_paused(),
        )
    }

    /// A button or key; returns whether anything changed.
    fn act(&mut self, action: WatchAction) -> bool {
        let controls = Rc::clone(&self.controls);
        let changed = match action {
            WatchAction::Pause => {
                self.watch.toggle_pause();
                true
            }
            WatchAction::Step => {
                if !self.watch.is_paused() {
                    self.watch.toggle_pause();
                }
                self.watch.step(|| controls.sample());
                true
            }
            WatchAction::HandBack => {
                self.controls.clear();
                self.watch.hand_back()
            }
            WatchAction::TakeOver => self.watch.take_over(),
            WatchAction::Speed(speed) => {
                if let Some(window) = web_sys::window() {
                    remember_speed(&window, speed);
                }
                self.watch.set_speed(speed)
            }
            // A reload, by the listener that has the window.
            WatchAction::Restart => false,
        };
        if changed {
            self.sync_buttons();
        }
        changed
    }

    /// The buttons show the state: the speed pressed, Pause or Resume, Hand back only while
    /// a human steers, only Restart once the run is over.
    fn sync_buttons(&self) {
        let over = self.watch.is_finished();
        let human = self.watch.driver() == Driver::Human;
        sync_buttons(
            self.document.as_ref(),
            self.watch.speed(),
            self.watch.is_paused(),
            |action| over || (action == WatchAction::HandBack && !human),
        );
    }
}

/// Runs `/watch` on `canvas`. The error is also shown on the page.
pub async fn start(canvas: HtmlCanvasElement) -> Result<(), String> {
    if canvas.has_attribute("data-lab") {
        return super::lab_app::start(canvas);
    }
    let window = window()?;
    let built = WatchSettings::from_attributes(|name| canvas.get_attribute(name))
        .and_then(|s| s.prepare())
        .and_then(Watch::new);
    let mut watch = built_or_shown(&window, built)?;
    if let Some(speed) = asked_speed(&window) {
        watch.set_speed(speed);
    }
    let ctx = context_2d(&canvas)?;
    canvas_fit::apply(&canvas, canvas_fit::measure(&window, &canvas));
    let policy = overlay::policy_arrows(watch.pilot());
    let document = window.document();
    let toggles = page_toggles(document.as_ref());
    let controls = Rc::new(Controls::default());
    let app = WatchApp {
        watch,
        renderer: Renderer::new(ctx, FIELD_PX, FIELD_PX),
        controls: Rc::clone(&controls),
        toggles,
        policy,
        save: Save::NotYet,
        document,
    };
    app.sync_buttons();
    let page = Rc::new(RefCell::new(Page::new(&window, app, Rc::clone(&controls))));
    keys::listen(&window, &canvas, &page).map_err(|e| api::js_error_text(&e))?;
    listen(&window, &page).map_err(|e| api::js_error_text(&e))?;
    // On a touch screen the field and the arrows under it come into view together.
    arrows::show(&window);
    // An on-screen arrow takes over as a direction key does (touch screens).
    let pressed = Rc::clone(&page);
    arrows::listen(&window, &controls, move || {
        if let Ok(mut page) = pressed.try_borrow_mut() {
            if page.app.wants_direction_keys() {
                page.dirty |= page.app.act(WatchAction::TakeOver);
            }
        }
    })
    .map_err(|e| api::js_error_text(&e))?;
    drive(&window, &canvas, page, save)
}

impl KeyPage for WatchApp {
    /// The run's while it runs (a direction key takes over).
    fn wants_direction_keys(&self) -> bool {
        !self.watch.is_finished()
    }

    fn direction_pressed(&mut self, _window: &Window, _canvas: &HtmlCanvasElement) {
        self.act(WatchAction::TakeOver);
    }

    fn other_key(&mut self, e: &KeyboardEvent, window: &Window, target: Target, field_on_screen: bool) -> bool {
        match run_key(e, target, field_on_screen) {
            None => false,
            Some(WatchAction::Restart) => {
                reload(window);
                true
            }
            Some(action) => {
                self.act(action);
                true
            }
        }
    }

    fn can_restart(&self) -> bool {
        self.watch.is_finished()
    }
}

impl Buttons for WatchApp {
    fn act(&mut self, action: WatchAction) -> bool {
        WatchApp::act(self, action)
    }

    fn toggles(&mut self) -> &mut Toggles {
        &mut self.toggles
    }
}

/// Registers the run as an AI trial with its world (that call needs the server: a run
/// that cannot be registered is not stored), then hands its record to the outbox, which
/// sends it until the server acknowledges it.
async fn save(page: Rc<RefCell<WatchPage>>, record: TrialRecord) {
    let body = {
        let app = &page.borrow().app;
        let key = app.watch.key();
        api::ai_start_body(key.game, app.watch.preset(), key.variant, &key.parameter, key.seed)
    };
    let start = match api::start_ai_trial(&body).await {
        Ok(start) => start,
        Err(message) => {
            web_sys::console::error_1(&format!("SwarmControl: storing the AI trial failed: {message}").into());
            saved(&page, Save::Failed(message));
            return;
        }
    };
    let submission = Submission {
        trial_id: start.trial_id,
        record,
        // No frame report: a run's speed is the viewer's choice (1x, 4x, 16x, steps).
        diagnostics: None,
    };
    outbox::submit(&submission, move |delivery| saved(&page, delivery.into()));
}

/// Shows where the run's record is, on the field and in the links under it.
fn saved(page: &Rc<RefCell<WatchPage>>, save: Save) {
    let mut page = page.borrow_mut();
    page.dirty = true;
    let app = &mut page.app;
    app.save = save;
    let game = app.watch.key().game;
    if let Some(section) = app.document.as_ref().and_then(|d| d.get_element_by_id("end-screen")) {
        section.set_inner_html(&text::end_links(game, matches!(app.save, Save::Saved(_))));
        let _ = section.remove_attribute("hidden");
    }
}
