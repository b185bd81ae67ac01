//! `/preview/GAME`: the still picture of a game's landing-page scene (its preview level,
//! seed 1, the default variant; `swarm_core::game::GameDefinition::preview_level`) as SVG,
//! which the landing page shows at once and the wasm's live preview then covers. An asset,
//! so no participant is made for it; cached for an hour, as it changes only with the
//! definition.

use axum::extract::Path;
use axum::http::header;
use axum::response::{IntoResponse, Response};
use swarm_core::games;

use crate::error::ApiError;
use crate::scene_svg;

pub async fn still(Path(game): Path<String>) -> Result<Response, ApiError> {
    let definition =
        games::find(&game).ok_or_else(|| ApiError::not_found(format!("there is no experiment named {game:?}")))?;
    let scene = definition
        .scene(&definition.preview_level(), None, 1)
        .map_err(ApiError::internal)?;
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
