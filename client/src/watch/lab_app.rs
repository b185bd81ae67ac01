//! The browser side of a lab run on `/watch` (`world=lab-…`), on the same page shell and
//! buttons as the controller's runs: the swarm drawn as in the games, with the overlays of
//! the law (goal, mean, variance ellipse, thresholds or reference, control vector) and the
//! mode top right. Nothing is stored: a lab run is not a trial.

use std::cell::RefCell;
use std::convert::Infallible;
use std::rc::Rc;

use serde_json::json;
use swarm_core::input::ControlInput;
use swarm_core::lab::scenes::LabScene;
use swarm_core::watch_protocol::WatchAction;
use web_sys::{HtmlCanvasElement, KeyboardEvent, Window};

use super::buttons::{
    asked_speed, built_or_shown, listen, page_toggles, remember_speed, run_key, sync_buttons, Buttons,
};
use super::lab::{self, LabWatch};
use super::overlay::Toggles;
use crate::api;
use crate::controls::Controls;
use crate::keyboard::Target;
use crate::page::canvas_fit;
use crate::page::dom::{context_2d, reload, window};
use crate::page::keys::{self, KeyPage};
use crate::page::{drive, Page, PageApp, Settled};
use crate::render::{Line, Renderer, FIELD_PX};

struct LabApp {
    watch: LabWatch,
    renderer: Renderer,
    toggles: Toggles,
    document: Option<web_sys::Document>,
    /// The end has been shown (the buttons disabled once).
    ended: bool,
}

impl PageApp for LabApp {
    /// Nothing, ever: a lab run is not a trial.
    type Finished = Infallible;

    fn clock_ticks(
        &mut self,
        now_ms: f64,
        _input: &mut dyn FnMut() -> ControlInput,
        more: &mut dyn FnMut(u32) -> bool,
    ) -> u32 {
        self.watch.frame(now_ms, more)
    }

    fn run_ticks(&mut self, n: u32, _input: &mut dyn FnMut() -> ControlInput) -> u32 {
        self.watch.run_ticks(n)
    }

    fn settle(&mut self, _now_ms: f64) -> Settled<Infallible> {
        let ended = self.watch.is_finished() && !self.ended;
        if ended {
            self.ended = true;
            self.sync();
        }
        Settled {
            changed: ended,
            ended,
            record: None,
        }
    }

    fn render(&mut self) -> Result<(), wasm_bindgen::JsValue> {
        self.renderer.draw_scene(self.watch.run().simulation())?;
        if let Some(s) = self.watch.sample() {
            self.renderer.draw_marks(&lab::marks(s, self.toggles))?;
        }
        self.renderer.draw_timer(self.watch.run().simulation().tick())?;
        if self.toggles.control {
            self.renderer.draw_corner_label(&self.mode_label())?;
        }
        if self.watch.is_finished() {
            let lines = [
                Line {
                    text: "The lab run is over.".to_owned(),
                    size_px: 32,
                },
                Line {
                    text: super::text::WATCH_AGAIN.to_owned(),
                    size_px: 20,
                },
            ];
            self.renderer.draw_end_overlay(&lines)?;
        }
        Ok(())
    }

    fn status_text(&self) -> String {
        if self.watch.is_finished() {
            return "The lab run is over. Press R to watch again.".to_owned();
        }
        let pace = if self.watch.is_paused() {
            "Paused.".to_owned()
        } else {
            format!("{}x.", self.watch.speed())
        };
        format!("{}: {}. {pace}", self.watch.scene().title(), self.watch.mode_name())
    }

    fn state(&self) -> serde_json::Value {
        let sim = self.watch.run().simulation();
        let s = self.watch.sample();
        let phase = match (self.watch.is_finished(), self.watch.is_paused()) {
            (true, _) => "finished",
            (false, true) => "paused",
            (false, false) => "running",
        };
        json!({
            "phase": phase,
            "lab": self.watch.scene().name(),
            "tick": sim.tick(),
            "robots": sim.robot_count(),
            "seed": self.watch.seed(),
            "speed": self.watch.speed(),
            "paused": self.watch.is_paused(),
            "mode": self.watch.mode_name(),
            "mean": s.map(|s| [s.mean.x, s.mean.y]),
            "var": s.map(|s| [s.var_x, s.var_y]),
            "goal": s.map(|s| [s.goal.x, s.goal.y]),
            "control": s.map(|s| [s.control.x, s.control.y]),
            "flags": s.map(|s| [s.flags.x, s.flags.y]),
            "reference": s.and_then(|s| s.reference),
            "band": s.and_then(|s| s.band).map(|b| [b.max, b.min]),
        })
    }

    fn page_hidden(&mut self, hidden: bool) -> bool {
        self.watch.set_hidden(hidden);
        true
    }
}

impl LabApp {
    fn mode_label(&self) -> String {
        let pace = if self.watch.is_paused() {
            "paused".to_owned()
        } else {
            format!("{}x", self.watch.speed())
        };
        format!("{} · {pace}", self.watch.mode_name())
    }

    fn sync(&self) {
        let over = self.watch.is_finished();
        sync_buttons(
            self.document.as_ref(),
            self.watch.speed(),
            self.watch.is_paused(),
            |_| over,
        );
    }
}

impl Buttons for LabApp {
    fn act(&mut self, action: WatchAction) -> bool {
        match action {
            WatchAction::Pause => self.watch.toggle_pause(),
            WatchAction::Step => {
                self.watch.step();
            }
            WatchAction::Speed(speed) => {
                if let Some(window) = web_sys::window() {
                    remember_speed(&window, speed);
                }
                self.watch.set_speed(speed);
            }
            WatchAction::TakeOver | WatchAction::HandBack | WatchAction::Restart => return false,
        }
        self.sync();
        true
    }

    fn toggles(&mut self) -> &mut Toggles {
        &mut self.toggles
    }
}

impl KeyPage for LabApp {
    /// The laws steer alone: the arrow keys scroll the page as usual.
    fn wants_direction_keys(&self) -> bool {
        false
    }

    fn direction_pressed(&mut self, _window: &Window, _canvas: &HtmlCanvasElement) {}

    fn other_key(&mut self, e: &KeyboardEvent, window: &Window, target: Target, field_on_screen: bool) -> bool {
        match run_key(e, target, field_on_screen) {
            None | Some(WatchAction::HandBack | WatchAction::TakeOver) => false,
            Some(WatchAction::Restart) => {
                reload(window);
                true
            }
            Some(action) => self.act(action),
        }
    }

    fn can_restart(&self) -> bool {
        self.watch.is_finished()
    }
}

/// Runs the lab scene the canvas names (`data-lab`, `data-noise`, `data-seed`).
pub fn start(canvas: HtmlCanvasElement) -> Result<(), String> {
    let window = window()?;
    let attr = |name: &str| canvas.get_attribute(name).filter(|v| !v.is_empty());
    let built = (|| {
        let name = attr("data-lab").unwrap_or_default();
        let scene = LabScene::from_name(&name).ok_or_else(|| format!("there is no lab run {name:?}"))?;
        let noise = attr("data-noise")
            .map(|v| v.parse::<f32>().map_err(|_| format!("the noise {v:?} is not a number")))
            .transpose()?;
        let seed = attr("data-seed")
            .map(|v| {
                v.parse::<u64>()
                    .map_err(|_| format!("the seed {v:?} is not a whole number"))
            })
            .transpose()?
            .unwrap_or(1);
        Ok::<_, String>(LabWatch::new(scene, noise, seed))
    })();
    let mut watch = built_or_shown(&window, built)?;
    if let Some(speed) = asked_speed(&window) {
        watch.set_speed(speed);
    }
    let ctx = context_2d(&canvas)?;
    canvas_fit::apply(&canvas, canvas_fit::measure(&window, &canvas));
    let document = window.document();
    let toggles = page_toggles(document.as_ref());
    let app = LabApp {
        watch,
        renderer: Renderer::new(ctx, FIELD_PX, FIELD_PX),
        toggles,
        document,
        ended: false,
    };
    app.sync();
    let controls = Rc::new(Controls::default());
    let page = Rc::new(RefCell::new(Page::new(&window, app, controls)));
    keys::listen(&window, &canvas, &page).map_err(|e| api::js_error_text(&e))?;
    listen(&window, &page).map_err(|e| api::js_error_text(&e))?;
    drive(&window, &canvas, page, never_saved)
}

/// A lab run has no record; the shell's saving step is never reached.
async fn never_saved(_page: Rc<RefCell<Page<LabApp>>>, never: Infallible) {
    match never {}
}
