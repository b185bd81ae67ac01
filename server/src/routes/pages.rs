//! The landing page (`/`) and consent (`/consent`, whose form's POST records it); their
//! HTML is `crate::views::landing`'s and `crate::views::consent`'s.

use axum::extract::rejection::FormRejection;
use axum::extract::{Query, State};
use axum::http::header::SET_COOKIE;
use axum::http::{HeaderMap, HeaderValue};
use axum::response::{IntoResponse, Redirect, Response};
use axum::routing::get;
use axum::{Form, Router};
use maud::Markup;
use serde::Deserialize;
use swarm_core::games;

use crate::error::PageError;
use crate::participant::{self, Participant, CONSENT_COOKIE, CONSENT_VERSION};
use crate::recruitment::held;
use crate::recruitment::referral::Arrival;
use crate::recruitment::store as recruitments;
use crate::state::AppState;
use crate::views::consent::{self, Consent};
use crate::views::landing;

pub fn router() -> Router<AppState> {
    Router::new()
        .route("/", get(index))
        .route("/consent", get(consent_page).post(accept_consent))
}

async fn index(
    State(state): State<AppState>,
    participant: Participant,
    arrival: Arrival,
) -> Result<Response, PageError> {
    let hold = arrival
        .record(&state.store.pool, &participant, state.secure_cookies)
        .await?;
    let wins = crate::trials::own::wins_per_game(&state.store.pool, &participant.id.hyphenated().to_string()).await?;
    let games: Vec<_> = games::all()
        .iter()
        .map(|game| (*game, wins.get(game.name).copied().unwrap_or_default()))
        .collect();
    Ok(with_cookie(landing::landing_page(&games), hold))
}

/// A page with the `Set-Cookie` that holds a study link's ids until consent, if any.
pub(super) fn with_cookie(page: impl IntoResponse, cookie: Option<HeaderValue>) -> Response {
    let mut response = page.into_response();
    if let Some(cookie) = cookie {
        response.headers_mut().append(SET_COOKIE, cookie);
    }
    response
}

#[derive(Deserialize)]
struct NextQuery {
    next: Option<String>,
}

/// Where to go after consenting: only a path on this site, so the form cannot be used to
/// send people elsewhere. `//host` and `/\host` are other sites to browsers; anything but
/// printable ASCII would also not fit in a Location header.
fn safe_next(next: Option<&str>) -> &str {
    match next {
        Some(n)
            if n.starts_with('/')
                && !n.starts_with("//")
                && !n.contains('\\')
                && n.bytes().all(|b| b.is_ascii_graphic()) =>
        {
            n
        }
        _ => "/",
    }
}

async fn consent_page(
    State(state): State<AppState>,
    participant: Participant,
    headers: HeaderMap,
    arrival: Arrival,
    Query(query): Query<NextQuery>,
) -> Result<Response, PageError> {
    let hold = arrival
        .record(&state.store.pool, &participant, state.secure_cookies)
        .await?;
    // The link's service, before consent only in this request or the cookie holding it.
    let service = match arrival.0.or_else(|| held::held(&headers)) {
        Some(referral) => Some(referral.service),
        None => recruitments::current_service(&state.store.pool, participant.id).await?,
    };
    let page: Markup = consent::consent_page(&Consent {
        already: participant.consented,
        recruited_through: service.map(|s| s.title()),
        contact: state.contact.as_deref(),
        next: safe_next(query.next.as_deref()),
        cookie_days: state.cookie_days,
        retention_days: state.retention_days,
    });
    Ok(with_cookie(page, hold))
}

#[derive(Deserialize)]
struct ConsentForm {
    next: Option<String>,
}

async fn accept_consent(
    State(state): State<AppState>,
    participant: Participant,
    headers: HeaderMap,
    form: Result<Form<ConsentForm>, FormRejection>,
) -> Result<Response, PageError> {
    participant::record_consent(&state.store.pool, participant.id).await?;
    // The study link's ids held until now are stored from this moment on.
    let held = held::held(&headers);
    if let Some(referral) = &held {
        let consented = Participant {
            consented: true,
            ..participant
        };
        crate::recruitment::store_referral(&state.store.pool, &consented, referral).await?;
    }
    // A malformed form still carries the decision (the button was pressed); only the place
    // to go next is lost.
    let next = form.ok().and_then(|Form(f)| f.next);
    let mut response = Redirect::to(safe_next(next.as_deref())).into_response();
    let cookie = participant::cookie_header(
        CONSENT_COOKIE,
        CONSENT_VERSION,
        participant::cookie_lifetime(state.cookie_days),
        state.secure_cookies,
    );
    response.headers_mut().append(SET_COOKIE, cookie);
    if held.is_some() {
        let cleared = participant::expired_cookie_header(held::HELD_COOKIE, state.secure_cookies);
        response.headers_mut().append(SET_COOKIE, cleared);
    }
    Ok(response)
}

/// Percent-encodes a query-string value: everything but unreserved characters and `/`.
pub(super) fn encode_query_value(value: &str) -> String {
    let mut out = String::with_capacity(value.len());
    for b in value.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::{encode_query_value, safe_next};

    #[test]
    fn query_values_are_percent_encoded() {
        assert_eq!(encode_query_value("/play/varying-number"), "/play/varying-number");
        assert_eq!(encode_query_value("/play/x?a=1&b=é"), "/play/x%3Fa%3D1%26b%3D%C3%A9");
    }

    #[test]
    fn next_must_be_a_local_path() {
        assert_eq!(safe_next(Some("/play/varying-number")), "/play/varying-number");
        assert_eq!(safe_next(Some("/a?b=c")), "/a?b=c");
        for bad in [
            "//evil.example",
            "/\\evil.example",
            "https://evil.example",
            "",
            "play",
            "/a b",
            "/a\nb",
            "/é",
        ] {
            assert_eq!(safe_next(Some(bad)), "/", "{bad:?}");
        }
        assert_eq!(safe_next(None), "/");
    }
}
