//! `/watch`: "Watch the AI play". The automatic controller steers the swarm live in the
//! browser (the wasm client's `start_watch`); this page holds its settings as a GET form, so
//! a link reproduces a run (`/watch?world=journal-maze&preset=vi-pf-or&noise=5&shape=hexagon&seed=3`),
//! the canvas with the checked settings as data attributes, the run's buttons and the
//! overlay checkboxes. Bad values are a 400 page saying what is wrong, as in the sandbox.
//! Nothing here needs consent: the viewer plays no experiment.

use axum::extract::Query;
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::Router;
use serde::Deserialize;
use swarm_core::controller::config::{ObjectShape, Preset};
use swarm_core::game::GameDefinition;
use swarm_core::games::{self, journal_maze};
use swarm_core::rng::MAX_SEED;
use swarm_core::visualization::Visualization;

use super::api::drivable;
use crate::app::AppState;
use crate::error::PageError;
use crate::html::{escape, page};

/// Most robots offered (the "Varying number" domain's top).
const MAX_ROBOTS: u32 = 500;
/// Largest noise W offered (the journal maze's domain, the sweeps' top).
const MAX_NOISE: u32 = 200;

pub fn router() -> Router<AppState> {
    Router::new().route("/watch", get(watch))
}

/// The query: every field optional (empty = the world's own). Other keys (`clock=manual`
/// for browser tests) are left to the client.
#[derive(Deserialize)]
struct WatchQuery {
    world: Option<String>,
    preset: Option<String>,
    robots: Option<String>,
    noise: Option<String>,
    shape: Option<String>,
    view: Option<String>,
    seed: Option<String>,
}

/// The worlds the controller can drive: the journal maze and every S-maze experiment.
fn worlds() -> Vec<&'static GameDefinition> {
    std::iter::once(&journal_maze::GAME)
        .chain(games::all().iter().copied())
        .filter(|g| drivable(g))
        .collect()
}

/// The checked settings, as the canvas attributes carry them ("" = the world's own).
struct Settings {
    world: &'static str,
    preset: &'static str,
    robots: String,
    noise: String,
    shape: &'static str,
    view: &'static str,
    seed: u64,
}

fn non_empty(v: &Option<String>) -> Option<&str> {
    v.as_deref().map(str::trim).filter(|v| !v.is_empty())
}

fn number(v: &Option<String>, what: &str, max: u64) -> Result<Option<u64>, PageError> {
    non_empty(v)
        .map(|text| {
            text.parse::<u64>().ok().filter(|n| *n <= max).ok_or_else(|| {
                PageError::BadRequest(format!("the {what} must be a whole number up to {max}, not {text:?}"))
            })
        })
        .transpose()
}

/// One of `names` (the one given, or `default` when empty), or a 400 listing them.
fn named(
    value: &Option<String>,
    default: &'static str,
    what: &str,
    names: &[&'static str],
) -> Result<&'static str, PageError> {
    let Some(given) = non_empty(value) else {
        return Ok(default);
    };
    names.iter().copied().find(|n| *n == given).ok_or_else(|| {
        PageError::BadRequest(format!(
            "there is no {what} {given:?}; the {what}s are {}",
            names.join(", ")
        ))
    })
}

fn check(query: &WatchQuery) -> Result<Settings, PageError> {
    let worlds: Vec<&'static str> = worlds().iter().map(|g| g.name).collect();
    let world = named(&query.world, journal_maze::GAME.name, "world", &worlds)?;
    let preset = named(&query.preset, Preset::ViPfOr.name(), "preset", Preset::NAMES)?;
    let shape = named(&query.shape, ObjectShape::Hexagon.name(), "shape", ObjectShape::NAMES)?;
    let view = named(&query.view, "", "view", &Visualization::NAMES)?;
    let robots = number(&query.robots, "number of robots", u64::from(MAX_ROBOTS))?;
    if robots == Some(0) {
        return Err(PageError::BadRequest("the number of robots must be at least 1".into()));
    }
    let noise = number(&query.noise, "noise", u64::from(MAX_NOISE))?;
    let seed = number(&query.seed, "seed", MAX_SEED)?.unwrap_or(1);
    let text = |n: Option<u64>| n.map(|n| n.to_string()).unwrap_or_default();
    Ok(Settings {
        world,
        preset,
        robots: text(robots),
        noise: text(noise),
        shape,
        view,
        seed,
    })
}

async fn watch(Query(query): Query<WatchQuery>) -> Result<Response, PageError> {
    let s = check(&query)?;
    let attributes = format!(
        "data-world=\"{}\" data-preset=\"{}\" data-robots=\"{}\" data-noise=\"{}\" data-shape=\"{}\" data-view=\"{}\" data-seed=\"{}\"",
        escape(s.world),
        escape(s.preset),
        escape(&s.robots),
        escape(&s.noise),
        escape(s.shape),
        escape(s.view),
        s.seed,
    );
    let body = format!(
        r#"<h1>Watch the AI play</h1>
<p class="intro">The automatic controller of the journal paper steers every robot with one shared input, using only the swarm's mean and variance and a plan of the maze. Press an arrow key (or WASD) to take over, H to hand back.</p>
{form}<div class="game watch">
<div class="watch-controls" role="toolbar" aria-label="Run controls">
<button type="button" data-watch="pause" aria-pressed="false">Pause</button>
<button type="button" data-watch="step" title="One tick (N)">Step</button>
<span class="watch-speeds">Speed <button type="button" data-watch="speed-1" aria-pressed="true">1x</button><button type="button" data-watch="speed-4" aria-pressed="false">4x</button><button type="button" data-watch="speed-16" aria-pressed="false">16x</button></span>
<button type="button" data-watch="hand-back" disabled>Hand back to the AI (H)</button>
<button type="button" data-watch="restart">Restart</button>
</div>
<canvas id="game-canvas" width="600" height="600" {attributes} tabindex="0"></canvas>
<fieldset class="watch-overlays"><legend>Overlays</legend>
{overlays}</fieldset>
<div id="game-status" role="status"></div>
<section id="end-screen" class="end-screen" hidden aria-live="polite"></section>
</div>
<section class="science">
<h2>What the overlays show</h2>
<ul>
<li><strong>Policy</strong>: grey arrows, the direction the planner wants the object to move from each 1 × 1 cell (value iteration on the maze grid, or the BFS gradient).</li>
<li><strong>Region</strong>: the yellow box, the corridor or transfer column whose robots the controller counts (outlier rejection; absent in presets without it).</li>
<li><strong>Statistics</strong>: the blue ellipse has the swarm's standard deviations as semi-axes around its mean; the dashed red circle is √σ²max (grown past it on either axis, the swarm is gathered first) and the dashed green one √σ²min (inside it on both axes, pushing resumes).</li>
<li><strong>Field</strong>: the purple cross is the attractive point behind the object, the dashed purple circle the repulsion radius ρ0 while repulsion is on, the orange dot the corner the swarm is packed against.</li>
<li><strong>Control</strong>: the black arrow from the mean is the control vector u (2 units per full force), and the label the mode: Push, Gather (variance), Re-gather, Stuck.</li>
</ul>
<p>Time is simulated: 16x runs 16 ticks of 1/60 s per screen tick. A finished run is stored as an AI trial, apart from the people's results, unless its world is not one of a game's records (then it says “not stored: custom world”) or a human took over. See <a href="/results/journal-maze?source=ai">the controller's stored runs</a>.</p>
</section>
<script type="module" src="/static/js/watch.js"></script>"#,
        form = form(&s),
        overlays = overlay_boxes(),
    );
    Ok(page("Watch the AI play", &body).into_response())
}

fn overlay_boxes() -> String {
    [
        ("policy", "Policy arrows"),
        ("region", "Region"),
        ("statistics", "Mean, variance, thresholds"),
        ("field", "Attractive point, repulsion, corner"),
        ("control", "Control vector and mode"),
    ]
    .iter()
    .map(|(name, label)| format!("<label><input type=\"checkbox\" data-overlay=\"{name}\" checked> {label}</label>\n"))
    .collect()
}

fn options(names: &[&str], selected: &str, own: Option<&str>) -> String {
    let mut html = String::new();
    if let Some(own) = own {
        let sel = if selected.is_empty() { " selected" } else { "" };
        html.push_str(&format!("<option value=\"\"{sel}>{}</option>", escape(own)));
    }
    for name in names {
        let sel = if *name == selected { " selected" } else { "" };
        html.push_str(&format!("<option value=\"{n}\"{sel}>{n}</option>", n = escape(name)));
    }
    html
}

/// The settings form: a GET form, so the URL is the run.
fn form(s: &Settings) -> String {
    let worlds: Vec<&str> = worlds().iter().map(|g| g.name).collect();
    format!(
        r#"<form class="sandbox-form watch-form" method="get" action="/watch">
<label for="watch-world">World</label> <select id="watch-world" name="world">{worlds}</select>
<label for="watch-preset">Controller</label> <select id="watch-preset" name="preset">{presets}</select>
<label for="watch-robots">Robots</label> <input id="watch-robots" name="robots" type="number" min="1" max="{MAX_ROBOTS}" value="{robots}" placeholder="100">
<label for="watch-noise">Noise W</label> <input id="watch-noise" name="noise" type="number" min="0" max="{MAX_NOISE}" value="{noise}" placeholder="own">
<label for="watch-shape">Object</label> <select id="watch-shape" name="shape">{shapes}</select>
<label for="watch-view">View</label> <select id="watch-view" name="view">{views}</select>
<label for="watch-seed">Seed</label> <input id="watch-seed" name="seed" type="number" min="0" max="{MAX_SEED}" value="{seed}">
<button type="submit">Watch</button>
</form>
"#,
        worlds = options(&worlds, s.world, None),
        presets = options(Preset::NAMES, s.preset, None),
        robots = escape(&s.robots),
        noise = escape(&s.noise),
        shapes = options(ObjectShape::NAMES, s.shape, None),
        views = options(&Visualization::NAMES, s.view, Some("the world's own")),
        seed = s.seed,
    )
}
