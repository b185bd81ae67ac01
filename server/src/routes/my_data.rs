//! `/my-data`: what the site stores about the asking participant (`crate::withdrawal::stored`),
//! `/my-data.json`, their copy of it, and `POST /my-data/withdraw`, their withdrawal, which
//! deletes it all (`crate::withdrawal::withdraw`) and clears their cookies. The participant is
//! always the cookie's ([`Participant`]), never a value of the form; the POST passes the
//! same-origin check of every state-changing request (`crate::security::refuse_cross_site`).

use axum::extract::rejection::FormRejection;
use axum::extract::State;
use axum::http::header::{self, SET_COOKIE};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Form, Json, Router};
use maud::Markup;
use serde::Deserialize;

use crate::error::PageError;
use crate::participant::{expired_cookie_header, Participant, CONSENT_COOKIE, PARTICIPANT_COOKIE};
use crate::state::AppState;
use crate::views::my_data as view;
use crate::withdrawal::{self, stored};

pub fn router() -> Router<AppState> {
    Router::new()
        .route("/my-data", get(page))
        .route("/my-data.json", get(download))
        .route("/my-data/withdraw", post(withdraw))
}

async fn page(State(state): State<AppState>, participant: Participant) -> Result<Markup, PageError> {
    let data = stored::read(&state.store.pool, &participant.id.hyphenated().to_string()).await?;
    Ok(view::my_data_page(&data))
}

async fn download(State(state): State<AppState>, participant: Participant) -> Result<Response, PageError> {
    let data = stored::read(&state.store.pool, &participant.id.hyphenated().to_string()).await?;
    Ok((
        [
            (
                header::CONTENT_DISPOSITION,
                "attachment; filename=\"swarmcontrol-my-data.json\"",
            ),
            // Personal data: no cache keeps it.
            (header::CACHE_CONTROL, "no-store"),
        ],
        Json(data.json()),
    )
        .into_response())
}

#[derive(Deserialize)]
struct WithdrawForm {
    /// The checkbox "I understand this cannot be undone".
    confirm: Option<String>,
}

async fn withdraw(
    State(state): State<AppState>,
    participant: Participant,
    form: Result<Form<WithdrawForm>, FormRejection>,
) -> Result<Response, PageError> {
    let confirmed = matches!(form, Ok(Form(WithdrawForm { confirm: Some(_) })));
    if !confirmed {
        return Err(PageError::BadRequest(
            "Nothing was deleted: tick \"I understand this cannot be undone\" to withdraw.".to_owned(),
        ));
    }
    let deleted = withdrawal::withdraw(&state.store, &participant.id.hyphenated().to_string()).await?;
    state.consented.remove(&participant.id);
    let mut response = view::withdrawn_page(&deleted).into_response();
    for name in [PARTICIPANT_COOKIE, CONSENT_COOKIE] {
        response
            .headers_mut()
            .append(SET_COOKIE, expired_cookie_header(name, state.secure_cookies));
    }
    Ok(response)
}
