//! The router: which paths exist and which layers wrap them.

use std::path::Path;

use axum::extract::DefaultBodyLimit;
use axum::middleware;
use axum::Router;
use tower_http::services::ServeDir;
use tower_http::trace::TraceLayer;

use crate::error::{self, BODY_LIMIT};
use crate::participant;
use crate::routes;
use crate::state::AppState;

pub fn router(state: AppState, static_dir: &Path) -> Router {
    // The static files' hashed names, from the files as they are now (server/src/static_names.rs).
    let names = std::sync::Arc::new(crate::static_names::StaticNames::compute(static_dir));
    let api = routes::api::router()
        .merge(routes::results::api_router())
        .fallback(error::api_not_found)
        .method_not_allowed_fallback(error::api_method_not_allowed);

    // Pages, downloads and API get a participant and count against the rate limits; health
    // checks, static files and the landing page's still pictures do neither, so probes and
    // asset fetches never create participants or spend anyone's allowance. A state-changing
    // request from another site is refused before it gets a participant.
    let with_participant = routes::pages::router()
        .merge(routes::play::router())
        .merge(routes::results::router())
        .merge(routes::watch::router())
        .merge(routes::replay::router())
        .merge(routes::my_data::router())
        .nest("/api", api)
        .fallback(error::page_not_found)
        .layer(middleware::from_fn_with_state(
            state.rate_limits.clone(),
            participant::limit_requests,
        ))
        .layer(middleware::from_fn_with_state(
            state.participants(),
            participant::ensure_participant,
        ))
        .layer(middleware::from_fn(crate::security::refuse_cross_site));

    // The wasm bundle's .br and .gz siblings (written by build_wasm_bundle) to browsers that
    // accept them, with Vary: Accept-Encoding; every other file as it is. The module also
    // says its decompressed size, for the load bar. A hashed name (`/static/h/<hash>/…`) is
    // served as the unhashed one, cached for a year; the unhashed names are `no-cache`.
    let statics = Router::new()
        .nest_service(
            "/static",
            ServeDir::new(static_dir).precompressed_br().precompressed_gzip(),
        )
        .layer(middleware::from_fn_with_state(
            std::sync::Arc::new(static_dir.to_path_buf()),
            crate::decoded_length::add,
        ))
        .layer(middleware::from_fn_with_state(
            names.clone(),
            crate::static_names::serve,
        ));

    Router::new()
        .merge(with_participant)
        .route(
            "/results/completions.csv",
            axum::routing::get(routes::completions::download),
        )
        .route("/healthz", axum::routing::get(routes::health::healthz))
        .route("/preview/{game}", axum::routing::get(routes::preview::still))
        .merge(statics)
        .layer(DefaultBodyLimit::max(BODY_LIMIT))
        .layer(middleware::from_fn_with_state(names, crate::static_names::scope))
        .layer(middleware::from_fn_with_state(
            state.request_timeout,
            crate::request_timeout::deadline,
        ))
        .layer(middleware::from_fn_with_state(
            state.secure_cookies,
            crate::security::headers,
        ))
        .layer(TraceLayer::new_for_http())
        .with_state(state)
}
