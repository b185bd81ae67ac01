//! The browser side of the replay page, on the page shell ([`crate::page`]): reads the
//! trial from the page's `replay-trial` block, registers the definition it was played
//! under, and wires the buttons (`data-replay`), the speed and view menus, the scrub bar
//! and the overlay checkboxes (`data-replay-overlay`) to the [`ReplaySession`]. Keys: Space
//! plays or pauses, ← and → step a tick, Home goes to the start. Nothing is stored.

use std::cell::RefCell;
use std::rc::Rc;

use serde_json::json;
use swarm_core::controller::world::PUSH_FORCE;
use swarm_core::game::InputModel;
use swarm_core::games;
use swarm_core::input::ControlInput;
use swarm_core::replay_protocol::{speed_from_name, speed_name, ReplayAction, ReplayOverlay, ReplayView};
use swarm_core::visualization::Visualization;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Document, Element, HtmlCanvasElement, KeyboardEvent, Window};

use super::session::{ReplaySession, RACE_PRESET};
use super::text;
use crate::api;
use crate::clock;
use crate::controls::Controls;
use crate::keyboard::{game_takes_activation, game_takes_direction, game_takes_shortcut, Target};
use crate::page::dom::{self, context_2d, on, window};
use crate::page::keys::{self, KeyPage};
use crate::page::{arrows, canvas_fit};
use crate::page::{drive, Page, PageApp, Settled};
use crate::render::controller::{Arrow, Marks};
use crate::render::{Line, Renderer, FIELD_PX};
use crate::watch::overlay::CONTROL_UNITS_PER_FORCE;

struct ReplayApp {
    session: ReplaySession,
    renderer: Renderer,
    document: Option<Document>,
    keys_game: bool,
}

type ReplayPage = Page<ReplayApp>;

impl PageApp for ReplayApp {
    /// A replay stores nothing.
    type Finished = ();

    fn clock_ticks(
        &mut self,
        now_ms: f64,
        _input: &mut dyn FnMut() -> ControlInput,
        more: &mut dyn FnMut(u32) -> bool,
    ) -> u32 {
        let ran = self.session.frame(now_ms, more);
        if ran > 0 && !self.session.is_playing() {
            // It just reached the end: the buttons say so.
            self.sync_controls();
        }
        ran
    }

    fn run_ticks(&mut self, n: u32, _input: &mut dyn FnMut() -> ControlInput) -> u32 {
        self.session.run_ticks(n)
    }

    /// A seek under way goes on, a frame's budget at a time (on the manual clock too: a
    /// seek is the viewer's, not the clock's).
    fn settle(&mut self, _now_ms: f64) -> Settled<()> {
        if self.session.seeking().is_none() {
            return Settled::default();
        }
        let started = dom::now_ms();
        let ran = self
            .session
            .go_on_seeking(|ran| clock::within_budget(ran, dom::now_ms() - started));
        Settled {
            changed: ran > 0 || self.session.seeking().is_none(),
            ..Settled::default()
        }
    }

    fn render(&mut self) -> Result<(), JsValue> {
        self.sync_scrub();
        self.draw()
    }

    fn status_text(&self) -> String {
        self.status_line()
    }

    fn state(&self) -> serde_json::Value {
        let s = &self.session;
        let sim = s.track().sim();
        let agreement = s.agreement();
        json!({
            "tick": s.tick(),
            "seeking": s.seeking(),
            "last_tick": s.last_tick(),
            "playing": s.is_playing(),
            "speed": s.speed(),
            "view": s.shown_view().name(),
            "played_view": s.played_view().name(),
            "state_hash": swarm_core::hash::format_hash(sim.state_hash()),
            "end": s.track().ending().map(|e| e.end.map(|end| end.as_str()).unwrap_or("breach")),
            "final_hash": agreement.as_ref().map(|a| a.final_hash.clone()),
            "stored_final_hash": s.stored().final_hash,
            "agrees": agreement.as_ref().map(|a| a.outcome_agrees && a.ticks_agree && a.hash_agrees != Some(false)),
            "race_tick": s.race().map(|r| r.tick()),
            "race_result": s.race_result().map(|(o, ticks)| json!({"outcome": o.as_str(), "ticks": ticks})),
            "race_error": s.race_error(),
            "overlays": ReplayOverlay::ALL.into_iter().filter(|o| s.overlay(*o)).map(|o| o.name()).collect::<Vec<_>>(),
        })
    }

    /// Hidden, a playing replay pauses (it would only run on unseen).
    fn page_hidden(&mut self, hidden: bool) -> bool {
        if hidden && self.session.is_playing() {
            self.session.pause();
            self.sync_controls();
            return true;
        }
        false
    }
}

impl ReplayApp {
    fn draw(&mut self) -> Result<(), JsValue> {
        let s = &self.session;
        let sim = s.track().sim();
        self.renderer.set_view(Some(s.shown_view()));
        self.renderer.draw_scene(sim)?;
        let (mean, object) = s.track().paths();
        let has_object = !sim.scene().workpieces.is_empty();
        self.renderer.draw_paths(
            s.overlay(ReplayOverlay::MeanPath).then_some(mean),
            (s.overlay(ReplayOverlay::ObjectPath) && has_object).then_some(object),
        )?;
        if s.overlay(ReplayOverlay::Ellipse) && s.shown_view() != Visualization::MeanVariance {
            self.renderer.draw_covariance(sim)?;
        }
        if let Some(race) = s.race() {
            self.renderer.draw_ghost(race.sim())?;
        }
        if s.overlay(ReplayOverlay::Input) {
            let input = s.track().input().unwrap_or_default();
            if let (Some(force), Some(m)) = (input.force, sim.swarm_moments()) {
                // The controller's force, drawn as /watch draws its control vector.
                let control = Arrow {
                    from: m.mean,
                    to: m.mean + force.vector() / PUSH_FORCE * CONTROL_UNITS_PER_FORCE,
                };
                self.renderer.draw_marks(&Marks {
                    control: Some(control),
                    ..Marks::default()
                })?;
            } else if self.keys_game {
                self.renderer.draw_keys(input.keys)?;
            }
        }
        self.renderer.draw_timer(s.tick())?;
        if s.overlay(ReplayOverlay::Phases) {
            self.draw_phase()?;
        }
        Ok(())
    }

    /// The overview before the first tick, an idle pause where one opened, the end.
    fn draw_phase(&self) -> Result<(), JsValue> {
        let s = &self.session;
        let track = s.track();
        if track.tick() == 0 {
            return self.renderer.draw_corner_label(text::OVERVIEW);
        }
        if track.pause_opened_here() {
            return self.renderer.draw_corner_label(text::IDLE_PAUSE);
        }
        if let (true, Some(ending)) = (track.at_end(), track.ending()) {
            let mut lines = vec![Line {
                text: ending
                    .end
                    .map_or_else(|b| b.to_string(), |e| text::ending(e, track.tick())),
                size_px: 26,
            }];
            if let Some(a) = s.agreement() {
                let record = s.record();
                lines.push(Line {
                    text: text::agreement(&a, record.outcome, record.completion_ticks),
                    size_px: 16,
                });
            }
            return self.renderer.draw_end_overlay(&lines);
        }
        Ok(())
    }

    fn status_line(&self) -> String {
        let s = &self.session;
        let speed = speed_name(s.speed());
        if let Some(target) = s.seeking() {
            return text::seeking(target, s.tick());
        }
        let mut line = if s.is_playing() {
            // A live region: while playing it changes with the speed only (the time is on
            // the field and the scrub bar).
            format!("Playing at {speed}×.")
        } else {
            text::position(s.tick(), s.last_tick(), false, &speed)
        };
        let track = s.track();
        if let (false, true, Some(ending)) = (s.is_playing(), track.at_end(), track.ending()) {
            line.push(' ');
            line.push_str(&ending.end.map_or_else(
                |b| format!("The log breaks its rules: {b}."),
                |e| text::ending(e, track.tick()),
            ));
            if let Some(a) = s.agreement() {
                line.push(' ');
                line.push_str(&text::agreement(&a, s.record().outcome, s.record().completion_ticks));
            }
        }
        if let Some((outcome, ticks)) = s.race_result() {
            line.push(' ');
            line.push_str(&text::race(RACE_PRESET.name(), outcome, ticks));
        }
        if let Some(why) = s.race_error() {
            line.push_str(&format!(" No race: {why}."));
        }
        line
    }

    fn act(&mut self, action: ReplayAction) {
        match action {
            ReplayAction::Play => self.session.toggle_play(),
            ReplayAction::Step => self.session.step(),
            ReplayAction::StepBack => self.session.step_back(),
            ReplayAction::Start => {
                self.session.pause();
                self.session.seek(0);
            }
        }
        self.sync_controls();
    }

    /// The Play button says Play or Pause.
    fn sync_controls(&self) {
        let Some(doc) = &self.document else { return };
        if let Ok(Some(el)) = doc.query_selector("[data-replay=\"play\"]") {
            let playing = self.session.is_playing();
            el.set_text_content(Some(if playing { "Pause" } else { "Play" }));
            let _ = el.set_attribute("aria-pressed", if playing { "true" } else { "false" });
        }
    }

    /// The scrub bar shows the tick, and says it in seconds to a screen reader.
    fn sync_scrub(&self) {
        let Some(el) = self.document.as_ref().and_then(|d| d.get_element_by_id("replay-scrub")) else {
            return;
        };
        let tick = self.session.shown_tick();
        let _ = js_sys::Reflect::set(&el, &"value".into(), &tick.to_string().into());
        let _ = el.set_attribute("aria-valuetext", &format!("{} s", crate::text::seconds(tick)));
    }
}

impl KeyPage for ReplayApp {
    /// No key steers a replay: the arrows step it.
    fn wants_direction_keys(&self) -> bool {
        false
    }

    fn direction_pressed(&mut self, _window: &Window, _canvas: &HtmlCanvasElement) {}

    fn other_key(&mut self, e: &KeyboardEvent, _window: &Window, target: Target, field_on_screen: bool) -> bool {
        let key = e.key();
        let space = e.code() == "Space" || key == " ";
        let arrow = matches!(key.as_str(), "ArrowLeft" | "ArrowRight" | "Home");
        // Space and the arrows only where a focused control (the scrub bar, a menu) does
        // not need them itself; letters anywhere but in a text field.
        let ours = if space {
            game_takes_activation(true, target, field_on_screen)
        } else if arrow {
            game_takes_direction(true, target, field_on_screen)
        } else {
            game_takes_shortcut(target, field_on_screen)
        };
        let action = match key.as_str() {
            _ if !ours => return false,
            _ if space => ReplayAction::Play,
            "ArrowRight" | "." | "n" | "N" => ReplayAction::Step,
            "ArrowLeft" | "," => ReplayAction::StepBack,
            "Home" => ReplayAction::Start,
            _ => return false,
        };
        self.act(action);
        true
    }

    fn can_restart(&self) -> bool {
        false
    }
}

/// The trial in the page's data block.
fn trial_on_page(document: &Document) -> Result<ReplayView, String> {
    let text = document
        .get_element_by_id("replay-trial")
        .and_then(|e| e.text_content())
        .ok_or("this page carries no trial to replay")?;
    serde_json::from_str(&text).map_err(|e| format!("the page's trial does not read: {e}"))
}

/// Runs the replay page on `canvas`. The error is also shown on the page.
pub async fn start(canvas: HtmlCanvasElement) -> Result<(), String> {
    let window = window()?;
    let document = window.document().ok_or("no document")?;
    let built = trial_on_page(&document).and_then(|view| {
        let game = games::find(&view.record.game)
            .ok_or_else(|| format!("this page does not know the game {:?}", view.record.game))?;
        ReplaySession::new(game, view)
    });
    let session = built.inspect_err(|message| {
        if let Some(el) = crate::page::dom::status_element(&window) {
            el.set_text_content(Some(&format!("Cannot replay this: {message}.")));
        }
    })?;
    let keys_game = matches!(session.game().input(), InputModel::Keyboard { .. });
    let ctx = context_2d(&canvas)?;
    canvas_fit::apply(&canvas, canvas_fit::measure(&window, &canvas));
    let app = ReplayApp {
        session,
        renderer: Renderer::new(ctx, FIELD_PX, FIELD_PX),
        document: Some(document.clone()),
        keys_game,
    };
    let controls = Rc::new(Controls::default());
    let page = Rc::new(RefCell::new(Page::new(&window, app, controls)));
    keys::listen(&window, &canvas, &page).map_err(|e| api::js_error_text(&e))?;
    listen(&document, &page).map_err(|e| api::js_error_text(&e))?;
    // On a touch screen the field and the controls under it come into view together.
    arrows::reveal_on_touch(&window, ".replay-controls");
    drive(&window, &canvas, page, |_, ()| async {})
}

/// The page's controls: buttons, menus, scrub bar, overlay boxes.
fn listen(document: &Document, page: &Rc<RefCell<ReplayPage>>) -> Result<(), JsValue> {
    let buttons_page = Rc::clone(page);
    each(document, "[data-replay]", |el| {
        let Some(action) = el
            .get_attribute("data-replay")
            .and_then(|a| ReplayAction::from_name(&a))
        else {
            return Ok(());
        };
        let page = Rc::clone(&buttons_page);
        on(el, "click", move |_| {
            if let Ok(mut page) = page.try_borrow_mut() {
                page.app.act(action);
                page.dirty = true;
            }
        })
    })?;
    let boxes_page = Rc::clone(page);
    each(document, "[data-replay-overlay]", |el| {
        let Some(overlay) = el
            .get_attribute("data-replay-overlay")
            .and_then(|n| ReplayOverlay::from_name(&n))
        else {
            return Ok(());
        };
        // A reload keeps the boxes the viewer ticked.
        if let Ok(mut page) = boxes_page.try_borrow_mut() {
            page.app.session.set_overlay(overlay, checked(el));
        }
        let (page, el2) = (Rc::clone(&boxes_page), el.clone());
        on(el, "change", move |_| {
            if let Ok(mut page) = page.try_borrow_mut() {
                page.app.session.set_overlay(overlay, checked(&el2));
                page.dirty = true;
            }
        })
    })?;
    for (id, apply) in [
        ("replay-speed", apply_speed as fn(&mut ReplayApp, &str)),
        ("replay-view", apply_view),
        ("replay-scrub", apply_scrub),
    ] {
        let Some(el) = document.get_element_by_id(id) else {
            continue;
        };
        if id != "replay-scrub" {
            if let Ok(mut page) = page.try_borrow_mut() {
                apply(&mut page.app, &value(&el));
            }
        }
        let (page, el2) = (Rc::clone(page), el.clone());
        on(&el, "input", move |_| {
            if let Ok(mut page) = page.try_borrow_mut() {
                apply(&mut page.app, &value(&el2));
                page.dirty = true;
            }
        })?;
    }
    Ok(())
}

/// `f` on every element `selector` finds.
fn each(
    document: &Document,
    selector: &str,
    mut f: impl FnMut(&Element) -> Result<(), JsValue>,
) -> Result<(), JsValue> {
    let found = document.query_selector_all(selector)?;
    for i in 0..found.length() {
        if let Some(el) = found.item(i).and_then(|n| n.dyn_into::<Element>().ok()) {
            f(&el)?;
        }
    }
    Ok(())
}

fn apply_speed(app: &mut ReplayApp, v: &str) {
    if let Some(speed) = speed_from_name(v) {
        app.session.set_speed(speed);
    }
}

fn apply_view(app: &mut ReplayApp, v: &str) {
    app.session.set_view(Visualization::from_name(v));
}

fn apply_scrub(app: &mut ReplayApp, v: &str) {
    if let Ok(tick) = v.parse::<u32>() {
        app.session.seek(tick);
    }
}

fn value(el: &Element) -> String {
    js_sys::Reflect::get(el, &"value".into())
        .ok()
        .and_then(|v| v.as_string())
        .unwrap_or_default()
}

fn checked(el: &Element) -> bool {
    js_sys::Reflect::get(el, &"checked".into())
        .ok()
        .and_then(|v| v.as_bool())
        .unwrap_or(false)
}
