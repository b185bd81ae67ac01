//! The SwarmControl browser client: runs one trial of a swarm-core game on a canvas and
//! submits its record.
//!
//! * [`start_play`]: the export `static/js/play.js` calls; [`start_watch`]: `/watch`'s
//!   (`static/js/watch.js`), the automatic controller steering live ([`watch`]).
//! * Each entry point first sends the trials the [`outbox`] kept from earlier visits.
//! * [`page`]: the shell of every page with a game canvas (frame loop, test hook, keys);
//!   [`play`]: the play page on it, [`watch`]: `/watch` on it.
//! * [`api`]: the server calls; [`outbox`]: finished trials kept until the server
//!   acknowledges them; [`trial`]: the trial state machine of the page (its ticks and rules
//!   are the core's `TrialRun`); [`clock`]: frames → ticks; [`keyboard`]: key events → key
//!   bits, and when keys are the game's; [`render`]: the canvas drawing; [`backing`] (and
//!   `page::canvas_fit`): the canvas's backing store at the screen's resolution, or at the
//!   lower density the frames afford ([`density`]); [`text`]: every string the player reads.
//! * [`bench_frames`] and [`bench_physics`]: the benchmarks' scenes; their entry points for
//!   JavaScript exist with the `bench` feature only, built into a bundle of their own
//!   (`build_bench_bundle`), not the site's.
//!
//! Everything but `page`, `play`, `render` and the fetch, storage and timer calls is pure
//! and tested natively.

pub mod api;
pub mod backing;
pub mod bench_frames;
pub mod bench_physics;
#[cfg(all(feature = "bench", target_arch = "wasm32"))]
pub mod bench_physics_js;
pub mod clock;
#[cfg(test)]
mod colour;
pub mod controls;
#[cfg(test)]
mod css_contrast;
pub mod density;
pub mod end_screen;
pub mod frame_meter;
pub mod key_target;
pub mod keyboard;
pub mod outbox;
pub(crate) mod page;
pub mod page_config;
pub(crate) mod play;
pub mod pointer;
pub mod preview;
pub mod render;
#[cfg(feature = "watch")]
pub mod replay;
pub mod text;
pub mod tilt;
pub mod trial;
pub mod watch;

use wasm_bindgen::prelude::*;

/// Starts a trial on `canvas` (the `<canvas data-game="…">` of the play page): takes the
/// server's answer to the trial request the page sent while the module loaded (`trial`,
/// from `static/js/trial-start.js`; none on the sandbox page), shows the overview, then
/// runs it from browser callbacks until it is finished and saved. Resolves once the
/// overview is shown; rejects with a readable `Error` if no trial could be started (the
/// message is already on the canvas and in #game-status). `early_keys` are the keys
/// pressed while the module loaded (`static/js/early-keys.js`; undefined for none): the
/// first starts the trial as soon as it is shown.
#[wasm_bindgen]
pub async fn start_play(
    canvas: web_sys::HtmlCanvasElement,
    trial: Option<js_sys::Promise>,
    early_keys: JsValue,
) -> Result<(), JsValue> {
    install_panic_hook();
    outbox::page_loaded();
    page::experiments::register_from_page().map_err(|m| js_sys::Error::new(&m))?;
    play::start(canvas, trial, early_keys)
        .await
        .map_err(|message| js_sys::Error::new(&message).into())
}

/// Runs "Watch the AI play" on `canvas` (the `<canvas data-world="…">` of `/watch`): the
/// automatic controller steers the chosen world live. Rejects with a readable `Error` if the
/// settings make no world (the reason is also in #game-status).
#[cfg(feature = "watch")]
#[wasm_bindgen]
pub async fn start_watch(canvas: web_sys::HtmlCanvasElement) -> Result<(), JsValue> {
    install_panic_hook();
    outbox::page_loaded();
    page::experiments::register_from_page().map_err(|m| js_sys::Error::new(&m))?;
    watch::app::start(canvas)
        .await
        .map_err(|message| js_sys::Error::new(&message).into())
}

/// Plays a stored trial back on `canvas` (the `<canvas data-replay="ID">` of
/// `/trials/{id}/replay`), from the trial the page carries. In /watch's bundle: the race
/// beside it is the automatic controller's. Rejects with a readable `Error` if the trial
/// cannot be replayed here (the reason is also in #game-status).
#[cfg(feature = "watch")]
#[wasm_bindgen]
pub async fn start_replay(canvas: web_sys::HtmlCanvasElement) -> Result<(), JsValue> {
    install_panic_hook();
    outbox::page_loaded();
    page::experiments::register_from_page().map_err(|m| js_sys::Error::new(&m))?;
    replay::app::start(canvas)
        .await
        .map_err(|message| js_sys::Error::new(&message).into())
}

/// Draws every `<canvas data-preview="GAME">` of the page: the game's opening scene, drawn
/// by the same renderer as the game (so a preview can never go stale).
#[wasm_bindgen]
pub fn draw_previews() -> Result<(), JsValue> {
    install_panic_hook();
    outbox::page_loaded();
    page::experiments::register_from_page().map_err(|m| js_sys::Error::new(&m))?;
    preview::draw_all().map_err(|message| js_sys::Error::new(&message).into())
}

/// Makes a panic readable: to the console and to #game-status, instead of a bare
/// "unreachable executed" from the wasm runtime.
fn install_panic_hook() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        std::panic::set_hook(Box::new(|info| {
            let message = format!("SwarmControl stopped because of a bug: {info}");
            web_sys::console::error_1(&message.as_str().into());
            if let Some(el) = web_sys::window()
                .and_then(|w| w.document())
                .and_then(|d| d.get_element_by_id("game-status"))
            {
                el.set_text_content(Some(&message));
            }
        }));
    });
}
