//! The researcher key (`--researcher-key`): downloads are public, but the recruiting
//! services' ids (Prolific participant, study and session; MTurk worker, HIT and
//! assignment) are personal data the services' terms forbid publishing, so a download fills
//! those columns only for a request with `Authorization: Bearer <key>`.

use axum::http::header::AUTHORIZATION;
use axum::http::HeaderMap;

use crate::error::PageError;

/// Shortest key accepted: a key is the only thing between the ids and the public.
pub const MIN_KEY_CHARS: usize = 16;

/// The configured key, checked at start.
pub fn check_key(key: Option<&str>) -> Result<Option<String>, String> {
    check_secret("--researcher-key", key)
}

/// A secret setting (`flag`: the researcher key, the completion secret) checked at start:
/// unset or empty is none; otherwise at least [`MIN_KEY_CHARS`] printable ASCII characters.
pub fn check_secret(flag: &str, secret: Option<&str>) -> Result<Option<String>, String> {
    match secret.filter(|k| !k.is_empty()) {
        None => Ok(None),
        Some(k) if k.len() >= MIN_KEY_CHARS && k.bytes().all(|b| b.is_ascii_graphic()) => Ok(Some(k.to_owned())),
        Some(_) => Err(format!(
            "{flag} must be at least {MIN_KEY_CHARS} printable ASCII characters without spaces \
             (e.g. the output of `openssl rand -hex 24`)"
        )),
    }
}

/// Whether the request carries the researcher key (a download only researchers have, the
/// completions list): refused without it, or on a server without one.
pub fn require_key(key: Option<&str>, headers: &HeaderMap) -> Result<(), PageError> {
    if may_see_recruiting_ids(key, headers)? {
        Ok(())
    } else {
        Err(PageError::Forbidden(
            "This download is the researchers': send Authorization: Bearer <researcher key>.".to_owned(),
        ))
    }
}

/// Whether the request may see the recruiting ids: no `Authorization` header is the public
/// download (no ids); a header that is not the key is refused, so a researcher never
/// mistakes a download without the ids for one with them.
pub fn may_see_recruiting_ids(key: Option<&str>, headers: &HeaderMap) -> Result<bool, PageError> {
    let Some(given) = headers.get(AUTHORIZATION) else {
        return Ok(false);
    };
    let Some(key) = key else {
        return Err(PageError::Forbidden(
            "This server has no researcher key: start it with --researcher-key (or SWARMCONTROL_RESEARCHER_KEY) \
             to download the recruiting services' ids."
                .to_owned(),
        ));
    };
    let given = given.as_bytes().strip_prefix(b"Bearer ").ok_or_else(|| {
        PageError::Forbidden("Expected the header Authorization: Bearer <researcher key>.".to_owned())
    })?;
    if !same(given, key.as_bytes()) {
        return Err(PageError::Forbidden("The researcher key is wrong.".to_owned()));
    }
    Ok(true)
}

/// Compares in time independent of where the first difference is (the length may show).
fn same(a: &[u8], b: &[u8]) -> bool {
    a.len() == b.len() && a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

#[cfg(test)]
mod tests {
    use super::*;
    use axum::http::HeaderValue;

    const KEY: &str = "0123456789abcdef0123";

    fn with(value: &str) -> HeaderMap {
        let mut h = HeaderMap::new();
        h.insert(AUTHORIZATION, HeaderValue::from_str(value).unwrap());
        h
    }

    #[test]
    fn only_the_key_opens_the_ids() {
        assert!(!may_see_recruiting_ids(Some(KEY), &HeaderMap::new()).unwrap());
        assert!(!may_see_recruiting_ids(None, &HeaderMap::new()).unwrap());
        assert!(may_see_recruiting_ids(Some(KEY), &with(&format!("Bearer {KEY}"))).unwrap());
        for wrong in [KEY, "Bearer 0123456789abcdef0124", "Bearer ", "Basic abc"] {
            assert!(may_see_recruiting_ids(Some(KEY), &with(wrong)).is_err(), "{wrong}");
        }
        assert!(may_see_recruiting_ids(None, &with(&format!("Bearer {KEY}"))).is_err());
    }

    #[test]
    fn short_keys_stop_the_server() {
        assert_eq!(check_key(None), Ok(None));
        assert_eq!(check_key(Some("")), Ok(None));
        assert!(check_key(Some("short")).is_err());
        assert!(check_key(Some("sixteen chars with spaces")).is_err());
        assert_eq!(check_key(Some(KEY)), Ok(Some(KEY.to_owned())));
    }
}
