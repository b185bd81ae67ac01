//! A study link's ids before consent: nothing is stored about a visitor who has not agreed,
//! so the ids wait in a short-lived cookie (`referral`, an hour) and go into the store when
//! the consent form is accepted (`crate::routes::pages`). A visitor who never consents
//! leaves no recruiter id in the store. The cookie holds what the link held, in the same
//! checked character set (`service.participant.study.session`, '' for a missing one), and
//! is read back through the link's own checks.

use std::time::Duration;

use axum::http::{HeaderMap, HeaderValue};

use super::referral::{Referral, Service};
use crate::participant::{cookie, cookie_header};

pub const HELD_COOKIE: &str = "referral";
/// Long enough to read the consent page; a link opened again later brings the ids again.
pub const HELD_FOR: Duration = Duration::from_secs(60 * 60);

/// The `Set-Cookie` that holds `referral` until consent.
pub fn hold(referral: &Referral, secure: bool) -> HeaderValue {
    let value = format!(
        "{}.{}.{}.{}",
        referral.service.name(),
        referral.participant,
        referral.study.as_deref().unwrap_or(""),
        referral.session.as_deref().unwrap_or("")
    );
    cookie_header(HELD_COOKIE, &value, HELD_FOR, secure)
}

/// The referral held in the request's cookie, if a valid one is there.
pub fn held(headers: &HeaderMap) -> Option<Referral> {
    let mut parts = cookie(headers, HELD_COOKIE)?.split('.');
    let service = Service::from_name(parts.next()?)?;
    let [id_name, study_name, session_name] = service.parameters();
    let pairs: Vec<(String, String)> = [id_name, study_name, session_name]
        .into_iter()
        .zip(parts.by_ref())
        .filter(|(_, value)| !value.is_empty())
        .map(|(name, value)| (name.to_owned(), value.to_owned()))
        .collect();
    if parts.next().is_some() {
        return None;
    }
    Referral::from_pairs(&pairs)
        .ok()
        .flatten()
        .filter(|r| r.service == service)
}

#[cfg(test)]
mod tests {
    use super::*;
    use axum::http::header::COOKIE;

    fn round_trip(referral: &Referral) -> Option<Referral> {
        let set = hold(referral, false);
        let pair = set.to_str().unwrap().split(';').next().unwrap().to_owned();
        let mut headers = HeaderMap::new();
        headers.insert(COOKIE, HeaderValue::try_from(pair).unwrap());
        held(&headers)
    }

    #[test]
    fn a_held_link_comes_back_as_it_was() {
        for referral in [
            Referral {
                service: Service::Prolific,
                participant: "5f1e2d3c4b5a69788796a5b4".into(),
                study: Some("s-1".into()),
                session: Some("x_2".into()),
            },
            Referral {
                service: Service::Mturk,
                participant: "A1B2".into(),
                study: None,
                session: Some("3ZY8".into()),
            },
        ] {
            assert_eq!(round_trip(&referral), Some(referral));
        }
    }

    #[test]
    fn a_made_up_cookie_passes_the_links_checks_or_nothing() {
        let mut headers = HeaderMap::new();
        for bad in [
            "referral=prolific.<b>..",
            "referral=nobody.a..",
            "referral=prolific.a.b.c.d",
            "referral=prolific",
        ] {
            headers.insert(COOKIE, HeaderValue::from_static(bad));
            assert_eq!(held(&headers), None, "{bad}");
        }
    }
}
