//! The anonymous participant: a random UUID in the `participant` cookie, with a row in
//! `participants`. The middleware gives every page and API request one (issuing a new cookie
//! when it is missing or malformed), so handlers only ever see a participant that exists in
//! the database. The id comes from the cookie alone, never from a request body.

use std::sync::Arc;
use std::time::Duration;

use axum::extract::{FromRequestParts, Query, Request, State};
use axum::http::header::{COOKIE, SET_COOKIE};
use axum::http::request::Parts;
use axum::http::{HeaderMap, HeaderValue};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use sqlx::AnyPool;
use uuid::Uuid;

use crate::consented::ConsentedParticipants;
use crate::error::{ApiError, PageError};
use crate::rate_limit::RateLimits;
use crate::recruitment::referral::Referral;
use crate::recruitment::store as recruitments;
use crate::timestamp;

pub const PARTICIPANT_COOKIE: &str = "participant";
pub const CONSENT_COOKIE: &str = "consent";
/// Version of the consent text a `consent` cookie refers to; a new text means a new version,
/// and old cookies then no longer count.
pub const CONSENT_VERSION: &str = "v1";

/// The participant of the current request.
#[derive(Clone, Debug)]
pub struct Participant {
    pub id: Uuid,
    /// Accepted the consent form (recorded in the database or in the `consent` cookie).
    pub consented: bool,
}

/// What the participant middleware reads and keeps, handed to it by the router
/// (`crate::state::AppState::participants`): this module needs no more of the server.
#[derive(Clone)]
pub struct ParticipantState {
    pub pool: AnyPool,
    /// Participants known to have consented (their requests skip the database read).
    pub consented: Arc<ConsentedParticipants>,
    /// A new participant counts against its address's allowance.
    pub rate_limits: Arc<RateLimits>,
    /// New cookies carry `Secure`.
    pub secure_cookies: bool,
    /// How long the participant cookie lasts (`--participant-cookie-days`).
    pub cookie_lifetime: Duration,
}

/// The lifetime of the participant and consent cookies for `--participant-cookie-days`.
pub fn cookie_lifetime(days: u32) -> Duration {
    Duration::from_secs(u64::from(days.max(1)) * 24 * 60 * 60)
}

/// A `Set-Cookie` value with the attributes all our cookies share. HttpOnly: scripts never
/// need them; SameSite=Lax: other sites cannot post trials or consent in a player's name;
/// Secure (`--secure-cookies`, for a site served over TLS): never sent over plain HTTP.
pub fn cookie_header(name: &str, value: &str, lifetime: Duration, secure: bool) -> HeaderValue {
    let secure = if secure { "; Secure" } else { "" };
    let max_age = lifetime.as_secs();
    HeaderValue::try_from(format!(
        "{name}={value}; Path=/; Max-Age={max_age}; HttpOnly; SameSite=Lax{secure}"
    ))
    .expect("cookie names and values are ASCII tokens")
}

/// A `Set-Cookie` value that deletes cookie `name` (same attributes, so it is the same
/// cookie to the browser).
pub fn expired_cookie_header(name: &str, secure: bool) -> HeaderValue {
    let secure = if secure { "; Secure" } else { "" };
    HeaderValue::try_from(format!("{name}=; Path=/; Max-Age=0; HttpOnly; SameSite=Lax{secure}"))
        .expect("cookie names are ASCII tokens")
}

/// The value of cookie `name` in the request's `Cookie` headers, if any.
pub fn cookie<'h>(headers: &'h HeaderMap, name: &str) -> Option<&'h str> {
    headers
        .get_all(COOKIE)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(';'))
        .filter_map(|pair| pair.trim().split_once('='))
        .find(|(n, _)| *n == name)
        .map(|(_, v)| v.trim())
}

/// Only the canonical lower-case hyphenated form counts, the one we issue, so one person
/// cannot appear under several spellings of one id.
fn parse_id(value: &str) -> Option<Uuid> {
    Uuid::try_parse(value)
        .ok()
        .filter(|id| id.hyphenated().to_string() == value)
}

/// Middleware: attaches a [`Participant`] to the request, creating one if needed.
pub async fn ensure_participant(State(state): State<ParticipantState>, mut req: Request, next: Next) -> Response {
    let is_api = req.uri().path().starts_with("/api/");
    let failed = |e: sqlx::Error| {
        if is_api {
            ApiError::from(e).into_response()
        } else {
            PageError::from(e).into_response()
        }
    };
    let mut from_cookie = cookie(req.headers(), PARTICIPANT_COOKIE).and_then(parse_id);
    let mut consent_cookie = cookie(req.headers(), CONSENT_COOKIE) == Some(CONSENT_VERSION);
    // A study link naming another recruiter's participant than this browser's is another
    // person at the same browser (a lab's computer): they get a participant of their own,
    // and consent of their own, rather than the first one's later trials.
    let mut another_person = false;
    if let (Some(id), Some(referral)) = (from_cookie, (!is_api).then(|| referral_in(&req)).flatten()) {
        match recruitments::names_someone_else(&state.pool, id, &referral).await {
            Ok(true) => {
                (from_cookie, consent_cookie, another_person) = (None, false, true);
            }
            Ok(false) => {}
            Err(e) => return failed(e),
        }
    }
    let known = match from_cookie {
        Some(id) if state.consented.contains(&id) => Some(Participant { id, consented: true }),
        Some(id) => match load(&state.pool, id).await {
            Ok(found) => found,
            Err(e) => return failed(e),
        },
        None => None,
    };
    let (mut participant, is_new) = match known {
        Some(participant) => (participant, false),
        None => {
            // A new participant is a row in the database: a client that never keeps its
            // cookie, or makes up a new id for every request, spends its address's
            // allowance with every request (on top of the request's own share, see
            // [`limit_requests`]).
            let limits = &state.rate_limits;
            let address = limits.client_address(req.headers(), crate::rate_limit::peer(&req));
            if let Err(too_many) = limits.check_address(address).await {
                return too_many.into_response();
            }
            // A well-formed id unknown to the database (say, after a database reset) is
            // adopted rather than replaced, so the browser keeps one id.
            let id = from_cookie.unwrap_or_else(Uuid::new_v4);
            if let Err(e) = insert(&state.pool, id).await {
                return failed(e);
            }
            (Participant { id, consented: false }, from_cookie.is_none())
        }
    };
    participant.consented |= consent_cookie;
    if participant.consented {
        state.consented.insert(participant.id);
    }
    let id = participant.id;
    req.extensions_mut().insert(participant);
    let mut response = next.run(req).await;
    if is_new {
        response.headers_mut().append(
            SET_COOKIE,
            cookie_header(
                PARTICIPANT_COOKIE,
                &id.hyphenated().to_string(),
                state.cookie_lifetime,
                state.secure_cookies,
            ),
        );
    }
    if another_person {
        response
            .headers_mut()
            .append(SET_COOKIE, expired_cookie_header(CONSENT_COOKIE, state.secure_cookies));
    }
    response
}

/// The study link in a page request's query, if it carries one that passes; one that does
/// not is the page's to refuse (`crate::recruitment::referral::Arrival`).
fn referral_in(req: &Request) -> Option<Referral> {
    let pairs = Query::<Vec<(String, String)>>::try_from_uri(req.uri()).ok()?.0;
    Referral::from_pairs(&pairs).ok().flatten()
}

/// Middleware of the pages, downloads and API (inside the participant middleware): every
/// request counts against its address and its participant.
pub async fn limit_requests(State(limits): State<Arc<RateLimits>>, req: Request, next: Next) -> Response {
    let address = limits.client_address(req.headers(), crate::rate_limit::peer(&req));
    if let Err(too_many) = limits.check_address(address).await {
        return too_many.into_response();
    }
    if let Some(participant) = req.extensions().get::<Participant>().map(|p| p.id) {
        if let Err(too_many) = limits.check_participant(participant).await {
            return too_many.into_response();
        }
    }
    next.run(req).await
}

/// The participant of a cookie id, if the database knows it.
async fn load(pool: &AnyPool, id: Uuid) -> Result<Option<Participant>, sqlx::Error> {
    let row: Option<(Option<String>,)> = sqlx::query_as("SELECT consented_at FROM participants WHERE id = $1")
        .bind(id.hyphenated().to_string())
        .fetch_optional(pool)
        .await?;
    Ok(row.map(|(consented_at,)| Participant {
        id,
        consented: consented_at.is_some(),
    }))
}

async fn insert(pool: &AnyPool, id: Uuid) -> Result<(), sqlx::Error> {
    // ON CONFLICT: two first requests of one browser can race with the same adopted id.
    sqlx::query("INSERT INTO participants (id, created_at) VALUES ($1, $2) ON CONFLICT (id) DO NOTHING")
        .bind(id.hyphenated().to_string())
        .bind(timestamp::now())
        .execute(pool)
        .await?;
    Ok(())
}

/// Records consent in the database (the caller sets the cookie).
pub async fn record_consent(pool: &AnyPool, id: Uuid) -> Result<(), sqlx::Error> {
    // COALESCE keeps the first acceptance time when the form is accepted again.
    sqlx::query("UPDATE participants SET consented_at = COALESCE(consented_at, $1) WHERE id = $2")
        .bind(timestamp::now())
        .bind(id.hyphenated().to_string())
        .execute(pool)
        .await?;
    Ok(())
}

impl<S: Send + Sync> FromRequestParts<S> for Participant {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, _state: &S) -> Result<Self, Self::Rejection> {
        parts
            .extensions
            .get::<Participant>()
            .cloned()
            .ok_or_else(|| ApiError::internal("route is missing the participant middleware"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_cookie_among_several_headers_and_pairs() {
        let mut h = HeaderMap::new();
        h.append(COOKIE, HeaderValue::from_static("a=1; participant=xyz"));
        h.append(COOKIE, HeaderValue::from_static("consent=v1"));
        assert_eq!(cookie(&h, "participant"), Some("xyz"));
        assert_eq!(cookie(&h, "consent"), Some("v1"));
        assert_eq!(cookie(&h, "b"), None);
    }

    #[test]
    fn only_canonical_uuids_are_ids() {
        // Letters in it, so that upper case differs.
        let id = Uuid::parse_str("6f1c2a3b-4d5e-4f60-8a7b-9c0d1e2f3a4b").unwrap();
        assert_eq!(parse_id(&id.to_string()), Some(id));
        assert_eq!(parse_id(&id.to_string().to_uppercase()), None);
        assert_eq!(parse_id(&id.simple().to_string()), None);
        assert_eq!(parse_id("not-a-uuid"), None);
    }
}
