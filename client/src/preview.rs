//! The landing page's previews: each `<canvas data-preview="GAME">` gets the game's opening
//! scene (its first parameter level, seed 1, as the overview shows it), drawn by the game's
//! renderer scaled down to the canvas.

use swarm_core::games;
use swarm_core::sim::Simulation;
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

use crate::api::js_error_text;
use crate::render::{Renderer, PX_PER_UNIT};

/// The parameter level a preview shows: mid-domain for counts (a swarm, not one robot),
/// the first name for choices.
fn preview_parameter(game: &swarm_core::game::GameDefinition) -> swarm_core::game::ParameterValue {
    let levels = game.domain.levels();
    match game.domain {
        swarm_core::game::ParameterDomain::Integer { .. } => levels[levels.len() / 2].clone(),
        swarm_core::game::ParameterDomain::Choice(_) => levels[0].clone(),
    }
}

pub fn draw_all() -> Result<(), String> {
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("there is no document")?;
    let canvases = document
        .query_selector_all("canvas[data-preview]")
        .map_err(|e| js_error_text(&e))?;
    for i in 0..canvases.length() {
        let Some(canvas) = canvases.item(i).and_then(|n| n.dyn_into::<HtmlCanvasElement>().ok()) else {
            continue;
        };
        let name = canvas.get_attribute("data-preview").unwrap_or_default();
        let game = games::find(&name).ok_or_else(|| format!("no game {name:?} to preview"))?;
        let sim = Simulation::for_trial(game, &preview_parameter(game), None, 1).map_err(|e| e.to_string())?;
        let ctx: CanvasRenderingContext2d = canvas
            .get_context("2d")
            .ok()
            .flatten()
            .and_then(|c| c.dyn_into().ok())
            .ok_or("this browser cannot draw on a canvas")?;
        // Draw at the game's 600 px scale, shrunk to the canvas.
        let full = 20.0 * PX_PER_UNIT;
        let scale = f64::from(canvas.width()) / full;
        ctx.scale(scale, scale).map_err(|e| js_error_text(&e))?;
        let mut renderer = Renderer::new(ctx, full as u32, full as u32);
        renderer.draw_scene(&sim).map_err(|e| js_error_text(&e))?;
        canvas
            .set_attribute("data-drawn", "true")
            .map_err(|e| js_error_text(&e))?;
    }
    Ok(())
}
