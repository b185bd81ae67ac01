//! A deadline for every request: a client that sends its body slowly, or a handler stuck on
//! the database, gets an answer instead of holding a connection and a task forever (and a
//! graceful shutdown waits at most this long for requests in flight). The deadline covers
//! the handler up to the response's head; a download's body streams on past it.

use std::time::Duration;

use axum::extract::{Request, State};
use axum::http::StatusCode;
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

use crate::error::ApiError;

pub async fn deadline(State(limit): State<Duration>, req: Request, next: Next) -> Response {
    match tokio::time::timeout(limit, next.run(req)).await {
        Ok(response) => response,
        Err(_) => ApiError::new(
            StatusCode::REQUEST_TIMEOUT,
            format!("the request took longer than {} s", limit.as_secs_f64()),
        )
        .into_response(),
    }
}
