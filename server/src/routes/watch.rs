//! `/watch`: "Watch the AI play". The automatic controller steers the swarm live in the
//! browser (the wasm client's `start_watch`); this page holds its settings as a GET form, so
//! a link reproduces a run (`/watch?world=journal-maze&preset=vi-pf-or&noise=5&shape=hexagon&seed=3`),
//! the canvas with the checked settings as data attributes, the run's buttons and the
//! overlay checkboxes. Bad values are a 400 page saying what is wrong, as in the sandbox.
//! Nothing here needs consent: the viewer plays no experiment. The page is
//! `crate::views::watch`'s; this module checks the query.

use axum::extract::Query;
use axum::routing::get;
use axum::Router;
use maud::Markup;
use serde::Deserialize;
use swarm_core::controller::config::{ObjectShape, Preset};
use swarm_core::games::journal_maze;
use swarm_core::lab::scenes::LabScene;
use swarm_core::rng::MAX_SEED;
use swarm_core::visualization::Visualization;
use swarm_core::watch_protocol::Speed;

use crate::ai_worlds;
use crate::error::PageError;
use crate::state::AppState;
use crate::views::watch::{watch_page, Limits, Settings};

/// Largest noise W offered (the journal maze's domain, the sweeps' top).
const MAX_NOISE: u32 = 200;
/// Largest noise W of a lab run (the lab box's domain).
const MAX_LAB_NOISE: u32 = 100;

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
    /// Kept in the address by the page when the viewer picks a speed, so watching again
    /// keeps it.
    speed: Option<String>,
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

/// Most robots the world's definition lets the controller be given.
fn max_robots(world: &str) -> u32 {
    swarm_core::games::find(world)
        .and_then(|g| g.automatic_controller)
        .map_or(1, |c| c.max_robots)
}

/// The worlds offered: the controller's, then the lab's runs.
fn worlds() -> Vec<&'static str> {
    let games = ai_worlds::all().into_iter().map(|g| g.name);
    games.chain(LabScene::ALL.map(LabScene::name)).collect()
}

/// Most noise the world takes.
fn max_noise(lab: Option<LabScene>) -> u32 {
    if lab.is_some() {
        MAX_LAB_NOISE
    } else {
        MAX_NOISE
    }
}

fn check(query: &WatchQuery) -> Result<Settings, PageError> {
    let world = named(&query.world, journal_maze::GAME.name, "world", &worlds())?;
    let lab = LabScene::from_name(world);
    let max_robots = max_robots(world);
    let preset = named(&query.preset, Preset::ViPfOr.name(), "preset", Preset::NAMES)?;
    let shape = named(&query.shape, ObjectShape::Hexagon.name(), "shape", ObjectShape::NAMES)?;
    let view = named(&query.view, "", "view", &Visualization::NAMES)?;
    // A lab run keeps its demo's robots: the field is the maze worlds' and left as it was.
    let robots = match lab {
        Some(_) => None,
        None => number(&query.robots, "number of robots", u64::from(max_robots))?,
    };
    if robots == Some(0) {
        return Err(PageError::BadRequest("the number of robots must be at least 1".into()));
    }
    let noise = number(&query.noise, "noise", u64::from(max_noise(lab)))?;
    let seed = number(&query.seed, "seed", MAX_SEED)?.unwrap_or(1);
    let speed = match number(&query.speed, "speed", u64::from(u32::MAX))? {
        None => Speed::X1,
        Some(n) => Speed::from_ticks(n as u32)
            .ok_or_else(|| PageError::BadRequest(format!("the speed must be 1, 4 or 16 (ticks per frame), not {n}")))?,
    };
    let text = |n: Option<u64>| n.map(|n| n.to_string()).unwrap_or_default();
    Ok(Settings {
        world,
        lab,
        preset,
        robots: text(robots),
        noise: text(noise),
        shape,
        view,
        seed,
        speed,
    })
}

async fn watch(Query(query): Query<WatchQuery>) -> Result<Markup, PageError> {
    let settings = check(&query)?;
    let limits = Limits {
        max_robots: max_robots(settings.world),
        max_noise: max_noise(settings.lab),
    };
    Ok(watch_page(&settings, &worlds(), &limits))
}
