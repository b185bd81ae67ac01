//! Errors of the JSON API and of the HTML pages, and the JSON body extractor.
//!
//! axum's own rejections answer in plain text; an API client should get the same
//! `{"error": "..."}` shape for every failure, so they are all mapped to [`ApiError`].
//! A [`PageError`] says what went wrong in words; `crate::views::error` renders it as a
//! page, so this module has no markup.

use axum::extract::rejection::JsonRejection;
use axum::extract::{FromRequest, Request};
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use axum::Json;
use serde::de::DeserializeOwned;
use swarm_core::trial_protocol::ErrorBody;

/// Largest accepted request body. A 15-minute trial's input log is at most a few hundred
/// KiB even with a key change on every tick.
pub const BODY_LIMIT: usize = 2 * 1024 * 1024;

/// A failed API request: a status and a message saying what is wrong.
#[derive(Debug)]
pub struct ApiError {
    pub status: StatusCode,
    pub message: String,
}

impl ApiError {
    pub fn new(status: StatusCode, message: impl Into<String>) -> Self {
        Self {
            status,
            message: message.into(),
        }
    }

    pub fn bad_request(message: impl Into<String>) -> Self {
        Self::new(StatusCode::BAD_REQUEST, message)
    }

    pub fn not_found(message: impl Into<String>) -> Self {
        Self::new(StatusCode::NOT_FOUND, message)
    }

    pub fn conflict(message: impl Into<String>) -> Self {
        Self::new(StatusCode::CONFLICT, message)
    }

    pub fn unprocessable(message: impl Into<String>) -> Self {
        Self::new(StatusCode::UNPROCESSABLE_ENTITY, message)
    }

    /// A server-side failure. The cause is logged, not shown: it may name files or SQL.
    pub fn internal(cause: impl std::fmt::Display) -> Self {
        tracing::error!("internal error: {cause}");
        Self::new(StatusCode::INTERNAL_SERVER_ERROR, "internal server error")
    }
}

impl From<sqlx::Error> for ApiError {
    fn from(e: sqlx::Error) -> Self {
        match e {
            // Overload, not a fault: every connection stayed busy for the pool's timeout. The
            // client's queue retries a 503 later; nothing was stored.
            sqlx::Error::PoolTimedOut => {
                tracing::warn!("database pool exhausted: answering 503");
                Self::new(
                    StatusCode::SERVICE_UNAVAILABLE,
                    "the server is busy; please try again shortly",
                )
            }
            e => Self::internal(e),
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        (self.status, Json(ErrorBody { error: self.message })).into_response()
    }
}

impl From<JsonRejection> for ApiError {
    fn from(rejection: JsonRejection) -> Self {
        let status = rejection.status();
        let message = match &rejection {
            JsonRejection::MissingJsonContentType(_) => {
                "expected a request with Content-Type: application/json".to_owned()
            }
            _ if status == StatusCode::PAYLOAD_TOO_LARGE => {
                format!("request body is larger than the limit of {} bytes", BODY_LIMIT)
            }
            _ => rejection.body_text(),
        };
        Self::new(status, message)
    }
}

/// `Json<T>` whose rejections are [`ApiError`]s.
pub struct ApiJson<T>(pub T);

impl<T, S> FromRequest<S> for ApiJson<T>
where
    T: DeserializeOwned,
    S: Send + Sync,
{
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &S) -> Result<Self, Self::Rejection> {
        let Json(value) = Json::<T>::from_request(req, state).await?;
        Ok(Self(value))
    }
}

/// Answer for API paths and methods that do not exist.
pub async fn api_not_found() -> ApiError {
    ApiError::not_found("no such API endpoint")
}

pub async fn api_method_not_allowed() -> ApiError {
    ApiError::new(
        StatusCode::METHOD_NOT_ALLOWED,
        "method not allowed on this API endpoint",
    )
}

/// A failed page request, answered with an HTML page (`crate::views::error`).
#[derive(Debug)]
pub enum PageError {
    NotFound,
    /// Nothing at this address, for the reason the sentence gives (a replay that is not
    /// there, or not the asker's to see).
    Absent(String),
    /// A page asked for with values it cannot show (the sentence says which).
    BadRequest(String),
    /// A request for something its credentials do not open (the sentence says why).
    Forbidden(String),
    Internal,
}

impl PageError {
    pub fn internal(cause: impl std::fmt::Display) -> Self {
        tracing::error!("internal error: {cause}");
        Self::Internal
    }

    /// The status, the page's title and the sentence saying what went wrong.
    pub fn described(&self) -> (StatusCode, &'static str, &str) {
        match self {
            Self::NotFound => (StatusCode::NOT_FOUND, "Not found", "There is no page at this address."),
            Self::Absent(why) => (StatusCode::NOT_FOUND, "Not found", why.as_str()),
            Self::BadRequest(why) => (StatusCode::BAD_REQUEST, "Bad request", why.as_str()),
            Self::Forbidden(why) => (StatusCode::FORBIDDEN, "Forbidden", why.as_str()),
            Self::Internal => (
                StatusCode::INTERNAL_SERVER_ERROR,
                "Server error",
                "Something went wrong on our side. Please try again later.",
            ),
        }
    }
}

impl From<sqlx::Error> for PageError {
    fn from(e: sqlx::Error) -> Self {
        Self::internal(e)
    }
}

/// Answer for page paths that do not exist.
pub async fn page_not_found() -> PageError {
    PageError::NotFound
}
