//! `/preview/GAME`: the still picture of a game's start scene as SVG. Without a query it is
//! the landing page's scene (its preview level, seed 1, the default variant;
//! `swarm_core::game::GameDefinition::preview_level`), which the landing page shows at once
//! and the wasm's live preview then covers. With `?parameter=…&seed=…` (and `variant=…`) it
//! is that trial's start scene, which the play page shows while the module downloads
//! (`static/js/trial-start.js`). An asset, so no participant is made for it; cached for an
//! hour, as it changes only with the definition.

use axum::extract::{Path, Query};
use axum::http::header;
use axum::response::{IntoResponse, Response};
use serde::Deserialize;
use swarm_core::games;

use super::level_query;
use crate::error::ApiError;
use crate::scene_svg;

#[derive(Deserialize)]
pub struct StillQuery {
    parameter: Option<String>,
    variant: Option<String>,
    seed: Option<String>,
}

pub async fn still(Path(game): Path<String>, Query(query): Query<StillQuery>) -> Result<Response, ApiError> {
    let definition =
        games::find(&game).ok_or_else(|| ApiError::not_found(format!("there is no experiment named {game:?}")))?;
    let parameter = match query.parameter.as_deref() {
        Some(text) => level_query::parameter(definition, text).map_err(ApiError::bad_request)?,
        None => definition.preview_level(),
    };
    let seed = match query.seed.as_deref() {
        Some(text) => level_query::seed(text).map_err(ApiError::bad_request)?,
        None => 1,
    };
    let scene = definition
        .scene(&parameter, query.variant.as_deref(), seed)
        .map_err(|e| ApiError::bad_request(e.to_string()))?;
    let svg = scene_svg::still(&scene, &format!("{}: the start scene", definition.title));
    Ok((
        [
            (header::CONTENT_TYPE, "image/svg+xml"),
            (header::CACHE_CONTROL, "public, max-age=3600"),
        ],
        svg.into_string(),
    )
        .into_response())
}
