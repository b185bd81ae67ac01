//! The game pages: `/play/{name}` (a recorded trial), `/sandbox/{name}` (free play in any
//! view, nothing recorded), and `/trials/{id}/end` (the end-screen fragment the client
//! shows after a saved trial).

use axum::extract::{Path, Query, RawQuery, State};
use axum::response::{IntoResponse, Redirect, Response};
use axum::routing::get;
use axum::Router;
use maud::Markup;
use serde::Deserialize;
use swarm_core::game::GameDefinition;
use swarm_core::games;
use swarm_core::trial_protocol::paths;
use swarm_core::visualization::Visualization;
use uuid::Uuid;

use super::level_query;
use crate::error::PageError;
use crate::participant::Participant;
use crate::recruitment::referral::Arrival;
use crate::state::AppState;
use crate::views;
use crate::views::play::Sandbox;

pub fn router() -> Router<AppState> {
    Router::new()
        .route("/play/{name}", get(play))
        .route("/sandbox/{name}", get(sandbox))
        .route(paths::END_SCREEN_ROUTE, get(end_screen))
}

fn game_or_404(name: &str) -> Result<&'static GameDefinition, PageError> {
    games::find(name).ok_or(PageError::NotFound)
}

/// The input model of a game (the same for every level; read from its first level's scene).
async fn play(
    State(state): State<AppState>,
    participant: Participant,
    Path(name): Path<String>,
    arrival: Arrival,
    RawQuery(query): RawQuery,
) -> Result<Response, PageError> {
    let game = game_or_404(&name)?;
    // Before the consent check: until consent the link's ids are only held in a cookie.
    let hold = arrival
        .record(&state.store.pool, &participant, state.secure_cookies)
        .await?;
    if !participant.consented {
        // The query comes back after consent: recruiting services pass their participant
        // ids in it, and tests their switches.
        let next = match query {
            Some(q) if !q.is_empty() => format!("/play/{}?{q}", game.name),
            _ => format!("/play/{}", game.name),
        };
        let to_consent = Redirect::to(&format!("/consent?next={}", super::pages::encode_query_value(&next)));
        return Ok(super::pages::with_cookie(to_consent, hold));
    }
    Ok(views::play::play_page(game, game.input()).into_response())
}

#[derive(Deserialize)]
struct SandboxQuery {
    parameter: Option<String>,
    view: Option<String>,
    seed: Option<String>,
}

async fn sandbox(Path(name): Path<String>, Query(query): Query<SandboxQuery>) -> Result<Response, PageError> {
    let game = game_or_404(&name)?;
    let parameter = match query.parameter.as_deref().filter(|p| !p.is_empty()) {
        Some(text) => level_query::parameter(game, text).map_err(PageError::BadRequest)?,
        None => game.domain.levels()[0].clone(),
    };
    let view = match query.view.as_deref().filter(|v| !v.is_empty()) {
        None => None,
        Some(v) => Some(Visualization::from_name(v).ok_or_else(|| {
            PageError::BadRequest(format!(
                "there is no view {v:?}; the views are {}",
                Visualization::NAMES.join(", ")
            ))
        })?),
    };
    let seed = match query.seed.as_deref().filter(|s| !s.is_empty()) {
        None => 1,
        Some(s) => level_query::seed(s).map_err(PageError::BadRequest)?,
    };
    let parameter_json = serde_json::to_string(&parameter).map_err(PageError::internal)?;
    let settings = Sandbox {
        parameter: &parameter,
        parameter_json: &parameter_json,
        view,
        seed,
    };
    Ok(views::play::sandbox_page(game, game.input(), &settings).into_response())
}

async fn end_screen(
    State(state): State<AppState>,
    participant: Participant,
    Path(id): Path<String>,
) -> Result<Markup, PageError> {
    let id = Uuid::try_parse(&id)
        .map_err(|_| PageError::NotFound)?
        .hyphenated()
        .to_string();
    let screen = crate::end_screen::of_trial(&state, &id, &participant.id.hyphenated().to_string())
        .await?
        .ok_or(PageError::NotFound)?;
    Ok(views::end_screen::end_screen(&screen))
}
