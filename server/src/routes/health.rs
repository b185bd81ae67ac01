//! The health check for load balancers and deploy scripts.

use axum::extract::State;
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use axum::Json;
use serde_json::json;

use crate::state::AppState;

/// 200 when the database answers, 503 otherwise: a server without its database cannot
/// store trials, so it should not get players. Also says which store it uses, which server
/// this is in verification claims and how many verifications it has run (several servers
/// share the queue; their counts add up to the trials verified).
pub async fn healthz(State(state): State<AppState>) -> Response {
    match sqlx::query("SELECT 1").execute(&state.store.pool).await {
        Ok(_) => Json(json!({
            "status": "ok",
            "store": state.store.backend.name(),
            "server": state.verifier.id,
            "verifications": state.verifier.verified.load(std::sync::atomic::Ordering::Relaxed),
        }))
        .into_response(),
        Err(e) => {
            tracing::error!("health check failed: {e}");
            (
                StatusCode::SERVICE_UNAVAILABLE,
                Json(json!({ "status": "unavailable", "error": "database unavailable" })),
            )
                .into_response()
        }
    }
}
