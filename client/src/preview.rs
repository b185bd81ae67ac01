//! The landing page's previews: each `<canvas data-preview="GAME">` gets the game's opening
//! scene (`GameDefinition::preview_level`, seed 1, as the overview shows it), drawn by the
//! game's renderer scaled down to the canvas, at the screen's resolution. Until it is drawn
//! the server's still picture of the same scene shows through it (`/preview/GAME`).

use std::cell::RefCell;
use std::rc::Rc;

use swarm_core::games;
use swarm_core::sim::Simulation;
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

use crate::api::js_error_text;
use crate::page::canvas_fit;
use crate::render::{Renderer, FIELD_PX};

pub fn draw_all() -> Result<(), String> {
    let window = web_sys::window().ok_or("there is no window")?;
    let document = window.document().ok_or("there is no document")?;
    let canvases = document
        .query_selector_all("canvas[data-preview]")
        .map_err(|e| js_error_text(&e))?;
    for i in 0..canvases.length() {
        let Some(canvas) = canvases.item(i).and_then(|n| n.dyn_into::<HtmlCanvasElement>().ok()) else {
            continue;
        };
        let name = canvas.get_attribute("data-preview").unwrap_or_default();
        let game = games::find(&name).ok_or_else(|| format!("no game {name:?} to preview"))?;
        let sim = Simulation::for_trial(game, &game.preview_level(), None, 1).map_err(|e| e.to_string())?;
        let ctx: CanvasRenderingContext2d = canvas
            .get_context("2d")
            .ok()
            .flatten()
            .and_then(|c| c.dyn_into().ok())
            .ok_or("this browser cannot draw on a canvas")?;
        // The game's 600 px field, scaled to the small canvas at the screen's resolution
        // (and drawn again if that changes: a zoom, another screen).
        canvas_fit::apply(&canvas, canvas_fit::measure(&window, &canvas));
        let preview = Rc::new(RefCell::new((Renderer::new(ctx, FIELD_PX, FIELD_PX), sim)));
        let draw = move || {
            let (renderer, sim) = &mut *preview.borrow_mut();
            renderer.draw_scene(sim)
        };
        draw().map_err(|e| js_error_text(&e))?;
        canvas
            .set_attribute("data-drawn", "true")
            .map_err(|e| js_error_text(&e))?;
        canvas_fit::follow(&window, &canvas, move || crate::page::dom::log_draw_error(draw()))
            .map_err(|e| js_error_text(&e))?;
    }
    Ok(())
}
