//! The play page: asks the server for a trial (or builds a sandbox one), runs it on the
//! page shell ([`crate::page`]) over the [`Trial`] state machine, hands the record to the
//! [`outbox`] at the end (which sends it until the server acknowledges it) and then shows
//! the end screen. The events only this page listens to (pointer, tilt, the on-screen
//! arrows) are [`listeners`].

mod listeners;

use std::cell::RefCell;
use std::rc::Rc;

use swarm_core::input::ControlInput;
use swarm_core::trial_protocol::Submission;
use swarm_core::trial_run::headline::headline;
use wasm_bindgen::prelude::*;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement, KeyboardEvent, Window};

use crate::api;
use crate::controls::Controls;
use crate::end_screen;
use crate::key_target::reveal;
use crate::keyboard::{game_takes_activation, Target};
use crate::outbox::{self, Delivery};
use crate::page::arrows;
use crate::page::canvas_fit;
use crate::page::dom::{context_2d, reload, status_element, window};
use crate::page::keys::{self, KeyPage};
use crate::page::{drive, install_test_hook, Page, PageApp, Settled};
use crate::page_config::{self, Mode};
use crate::render::{Line, Renderer, FIELD_PX, PX_PER_UNIT};
use crate::text;
use crate::trial::{PauseReason, Phase, Save, Trial};

pub(crate) struct App {
    pub(crate) trial: Trial,
    renderer: Renderer,
    /// The page shows its on-screen arrows (a touch screen), so the instructions name them.
    on_screen_arrows: bool,
    /// Time of the latest frame, for the pause countdown.
    now_ms: f64,
    /// The end has been seen by a frame.
    ended: bool,
}

/// The play page as the shell holds it.
pub(crate) type PlayPage = Page<App>;

impl PageApp for App {
    type Finished = Submission;

    fn clock_ticks(
        &mut self,
        now_ms: f64,
        input: &mut dyn FnMut() -> ControlInput,
        more: &mut dyn FnMut(u32) -> bool,
    ) -> u32 {
        self.trial.frame_within(now_ms, input, more)
    }

    fn run_ticks(&mut self, n: u32, input: &mut dyn FnMut() -> ControlInput) -> u32 {
        self.trial.run_ticks(n, input)
    }

    fn settle(&mut self, now_ms: f64) -> Settled<Submission> {
        self.now_ms = now_ms;
        let was = self.trial.phase();
        // The idle pause times out in real time, whatever drives the ticks.
        self.trial.check_pause(now_ms);
        let submission = self.trial.start_saving();
        let finished = matches!(self.trial.phase(), Phase::Finished(_));
        let ended = finished && !std::mem::replace(&mut self.ended, finished);
        Settled {
            // The pause shows a countdown; a phase change always needs a new picture.
            changed: was != self.trial.phase() || self.trial.phase() == Phase::Paused || submission.is_some(),
            ended,
            record: submission,
        }
    }

    fn render(&mut self) -> Result<(), JsValue> {
        let sim = self.trial.sim();
        self.renderer.draw_scene(sim)?;
        self.renderer.draw_timer(sim.tick())?;
        if let text::Play::Pointer(controller) = self.play() {
            // The level of "Varying control": the player sees which one they were given.
            self.renderer.draw_corner_label(text::controller_label(controller))?;
        }
        match self.trial.phase() {
            Phase::Overview => self.renderer.draw_overview(sim, self.play())?,
            Phase::Running => {}
            Phase::Paused => self.renderer.draw_end_overlay(&self.pause_lines())?,
            Phase::Finished(_) => self.renderer.draw_end_overlay(&self.end_lines())?,
        }
        Ok(())
    }

    fn status_text(&self) -> String {
        match self.trial.phase() {
            Phase::Overview => text::overview_status(self.trial.sim().robot_count(), self.play()),
            // Not the timer: #game-status is a live region, and a screen reader would read
            // it out ten times a second. The time is on the field; this changes per phase.
            Phase::Running => text::RUNNING_STATUS.to_owned(),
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

    fn page_hidden(&mut self, hidden: bool) -> bool {
        hidden && self.trial.page_hidden()
    }

    fn state(&self) -> serde_json::Value {
        let mut state = self.trial.state_json();
        state["px_per_unit"] = PX_PER_UNIT.into();
        state
    }
}

impl KeyPage for App {
    /// A keyboard game before or during play (a key starts it, steers it, ends a pause).
    /// Mouse games never, and no game once it is over, so the keys scroll the page then.
    fn wants_direction_keys(&self) -> bool {
        matches!(self.input_model(), swarm_core::game::InputModel::Keyboard { .. })
            && matches!(self.trial.phase(), Phase::Overview | Phase::Running | Phase::Paused)
    }

    fn direction_pressed(&mut self, window: &Window, canvas: &HtmlCanvasElement) {
        let starts = self.trial.phase() == Phase::Overview;
        self.trial.begin();
        if starts {
            reveal(window, canvas);
        }
    }

    fn other_key(&mut self, e: &KeyboardEvent, window: &Window, target: Target, field_on_screen: bool) -> bool {
        if e.key() == "Enter" && game_takes_activation(self.can_restart(), target, field_on_screen) {
            reload(window);
            return true;
        }
        false
    }

    /// Play again once the record is saved, refused, or queued on this device (the next
    /// page sends it); not while the first attempt is in flight (its answer is what the
    /// player came for), nor when the browser keeps it in this page's memory only, where a
    /// reload would lose it. A sandbox game restarts once it is over.
    fn can_restart(&self) -> bool {
        match self.trial.save() {
            Save::Saved(_) | Save::Failed(_) => true,
            Save::Queued { on_device, .. } => *on_device,
            Save::NotRecorded => matches!(self.trial.phase(), Phase::Finished(_)),
            Save::NotYet | Save::Saving => false,
        }
    }
}

impl App {
    /// What became of the finished trial, as its end screen says it too.
    fn headline(&self) -> String {
        self.trial.ending().map(|e| headline(&e)).unwrap_or_default()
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

    fn input_model(&self) -> swarm_core::game::InputModel {
        self.trial.sim().scene().input
    }

    /// How this page is played, for the instructions.
    fn play(&self) -> text::Play {
        text::Play::of(self.input_model(), self.on_screen_arrows)
    }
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
pub async fn start(
    canvas: HtmlCanvasElement,
    requested: Option<js_sys::Promise>,
    early_keys: JsValue,
) -> Result<(), String> {
    let window = window()?;
    let (trial, ctx) = match prepare(&window, &canvas, requested).await {
        Ok(ready) => ready,
        Err(message) => {
            show_start_failure(&window, &canvas, &message);
            return Err(format!("Could not start a trial: {message}"));
        }
    };
    // Focus before the app exists: focus() can dispatch events synchronously. It also
    // scrolls the field into view.
    let _ = canvas.focus();
    let on_screen_arrows = arrows::show(&window);
    // The backing store at the screen's resolution before the first picture.
    canvas_fit::apply(&canvas, canvas_fit::measure(&window, &canvas));

    let app = App {
        trial,
        renderer: Renderer::new(ctx, FIELD_PX, FIELD_PX),
        on_screen_arrows,
        now_ms: 0.0,
        ended: false,
    };
    let page = Rc::new(RefCell::new(Page::new(&window, app, Rc::new(Controls::default()))));
    // Draw the overview now rather than on the first frame.
    page.borrow_mut().frame(0.0);

    keys::listen(&window, &canvas, &page).map_err(|e| api::js_error_text(&e))?;
    keys::replay_early(&window, &canvas, &page, &early_keys);
    listeners::listen(&window, &canvas, &page).map_err(|e| api::js_error_text(&e))?;
    drive(&window, &canvas, page, save)
}

/// Everything that can fail before the overview: the page's mode, the server's trial (the
/// page asked for it while the module loaded: `requested`) or the sandbox's, the
/// simulation, the canvas context.
async fn prepare(
    window: &Window,
    canvas: &HtmlCanvasElement,
    requested: Option<js_sys::Promise>,
) -> Result<(Trial, CanvasRenderingContext2d), String> {
    let mode = page_config::mode(|name| canvas.get_attribute(name))?;
    let ctx = context_2d(canvas)?;
    let trial = match mode {
        Mode::Experiment { .. } => {
            if let Some(el) = status_element(window) {
                el.set_text_content(Some("Starting a trial…"));
            }
            let requested = requested.ok_or("the page did not ask the server for a trial")?;
            Trial::new(api::started_trial(requested).await?)?
        }
        Mode::Sandbox { start, view } => Trial::sandbox(start, view)?,
    };
    Ok((trial, ctx))
}

/// Hands the submission to the outbox, which stores it and sends it until the server
/// acknowledges it; the end overlay follows every answer, and the end screen comes with the
/// acknowledgement (at once, or after a retry on this page).
async fn save(page: Rc<RefCell<PlayPage>>, submission: Submission) {
    let (id, record) = (submission.trial_id.clone(), &submission.record);
    let (game, parameter) = (record.game.clone(), record.parameter.clone());
    outbox::submit(&submission, move |delivery| {
        {
            let mut page = page.borrow_mut();
            page.app.trial.delivered(delivery);
            page.dirty = true;
        }
        if matches!(delivery, Delivery::Stored(_)) {
            let (id, game, parameter) = (id.clone(), game.clone(), parameter.clone());
            wasm_bindgen_futures::spawn_local(async move { end_screen::show(&id, &game, &parameter).await });
        }
    });
}
