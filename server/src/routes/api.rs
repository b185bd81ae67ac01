//! The trial API (`swarm_core::trial_protocol`): each route reads its request, calls the
//! trial operation that answers it (`crate::trials`: start, submit, read) and writes the
//! answer, or the error as `{"error": ...}` with its status.

use axum::extract::{Path, State};
use axum::http::header::USER_AGENT;
use axum::http::{Extensions, HeaderMap, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use swarm_core::trial_protocol::paths::{self, within_api};
use swarm_core::trial_protocol::{Receipt, StartRequest, Started, StatusView, Submission, TrialView};
use uuid::Uuid;

use crate::error::{ApiError, ApiJson};
use crate::participant::Participant;
use crate::state::AppState;
use crate::trials::error::TrialError;
use crate::trials::read;
use crate::trials::start::{self, Draw};
use crate::trials::submit::{self, Submitted};

pub fn router() -> Router<AppState> {
    Router::new()
        .route(within_api(paths::START), post(start_trial))
        .route(within_api(paths::SUBMIT), post(submit_trial))
        .route(within_api(paths::TRIAL_ROUTE), get(get_trial))
        .route(within_api(paths::STATUS_ROUTE), get(get_status))
}

impl From<TrialError> for ApiError {
    fn from(e: TrialError) -> Self {
        match e {
            TrialError::Refused(why) => ApiError::unprocessable(why),
            TrialError::Malformed(why) => ApiError::bad_request(why),
            TrialError::NotFound(why) => ApiError::not_found(why),
            TrialError::Conflict(why) => ApiError::conflict(why),
            TrialError::Internal(cause) => ApiError::internal(cause),
            TrialError::Store(e) => e.into(),
        }
    }
}

fn id_of(participant: &Participant) -> String {
    participant.id.hyphenated().to_string()
}

async fn start_trial(
    State(state): State<AppState>,
    participant: Participant,
    ApiJson(request): ApiJson<StartRequest>,
) -> Result<(StatusCode, Json<Started>), ApiError> {
    let draw = Draw {
        balanced: &state.balanced,
        played: &*state.results_cache,
    };
    let started = start::start(&state.store, draw, &id_of(&participant), request).await?;
    Ok((StatusCode::CREATED, Json(started)))
}

async fn submit_trial(
    State(state): State<AppState>,
    participant: Participant,
    headers: HeaderMap,
    extensions: Extensions,
    ApiJson(submission): ApiJson<Submission<Uuid>>,
) -> Result<(StatusCode, Json<Receipt>), Response> {
    // Room in the verification queue first: beyond it nothing is stored.
    let limits = &state.rate_limits;
    let address = limits.client_address(&headers, crate::rate_limit::peer_in(&extensions));
    let ticks = submission.record.input.ticks();
    let trial_id = submission.trial_id.hyphenated().to_string();
    crate::trials::pending::admit(
        &state.store.pool,
        limits,
        (&trial_id, &id_of(&participant)),
        address,
        ticks,
    )
    .await
    .map_err(IntoResponse::into_response)?;
    let user_agent = headers
        .get(USER_AGENT)
        .map(|v| String::from_utf8_lossy(v.as_bytes()).into_owned());
    let submitted = submit::submit(
        &state.store,
        &state.trial_writer,
        &id_of(&participant),
        submission,
        user_agent.as_deref(),
        state.plausibility_slack,
    )
    .await
    .map_err(|e| ApiError::from(e).into_response())?;
    match submitted {
        // Committed before the answer: an acknowledged trial is on disk. Its verification
        // runs off the request path; `GET /api/trials/{id}` shows the verdict.
        Submitted::New(receipt) => {
            state.verifier.wake();
            Ok((StatusCode::CREATED, Json(receipt)))
        }
        Submitted::Again(receipt) => Ok((StatusCode::OK, Json(receipt))),
    }
}

async fn get_trial(
    State(state): State<AppState>,
    participant: Participant,
    Path(id): Path<String>,
) -> Result<Json<TrialView>, ApiError> {
    Ok(Json(read::trial(&state.store, &id_of(&participant), &id).await?))
}

async fn get_status(
    State(state): State<AppState>,
    participant: Participant,
    Path(id): Path<String>,
) -> Result<Json<StatusView>, ApiError> {
    Ok(Json(read::status(&state.store, &id_of(&participant), &id).await?))
}
