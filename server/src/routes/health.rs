//! The health check for load balancers and deploy scripts.

use axum::extract::State;
use axum::http::{HeaderMap, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::Json;
use serde_json::json;

use crate::state::AppState;

/// 200 when the database answers, 503 otherwise: a server without its database cannot
/// store trials, so it should not get players. Also says which store it uses, whether this
/// server's verification is running, how many trials the store has pending verification
/// (every server's) and how many verifications this server has run (several servers share
/// the queue; their counts add up to the trials verified). Which server this is in
/// verification claims (its host name and process id) only with the researcher key.
pub async fn healthz(State(state): State<AppState>, headers: HeaderMap) -> Response {
    match crate::trials::pending::count(&state.store.pool).await {
        Ok(pending) => {
            let mut body = json!({
                "status": "ok",
                "store": state.store.backend.name(),
                "verification": {
                    "alive": state.verifier.alive(),
                    "pending": pending,
                },
                "verifications": state.verifier.verified.load(std::sync::atomic::Ordering::Relaxed),
            });
            // A wrong key is refused, as downloads refuse it; no key is the public answer.
            match crate::researcher::may_see_recruiting_ids(state.researcher_key.as_deref(), &headers) {
                Ok(true) => body["server"] = json!(state.verifier.id),
                Ok(false) => {}
                Err(refused) => return refused.into_response(),
            }
            Json(body).into_response()
        }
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
