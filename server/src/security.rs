//! Security headers on every response: a Content-Security-Policy that lets the page run our
//! own scripts and WebAssembly and nothing else (no inline script or style exists to allow,
//! so none is), no MIME sniffing, no referrer beyond our origin, no framing by other sites;
//! HSTS on a site served over TLS. And the same-origin rule of state-changing requests.

use axum::extract::{Request, State};
use axum::http::header::{
    HeaderName, HeaderValue, CONTENT_SECURITY_POLICY, HOST, ORIGIN, REFERRER_POLICY, STRICT_TRANSPORT_SECURITY,
    X_CONTENT_TYPE_OPTIONS, X_FRAME_OPTIONS,
};
use axum::http::{HeaderMap, Method, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

use crate::error::{ApiError, PageError};

/// `'wasm-unsafe-eval'` is what compiling WebAssembly needs (it allows no JavaScript eval);
/// `data:` images are the canvas's exports; every fetch goes to this origin.
pub const CONTENT_SECURITY_POLICY_VALUE: &str = "default-src 'none'; script-src 'self' 'wasm-unsafe-eval'; \
     style-src 'self'; img-src 'self' data:; connect-src 'self'; base-uri 'none'; form-action 'self'; \
     frame-ancestors 'none'";

const CROSS_ORIGIN_OPENER_POLICY: HeaderName = HeaderName::from_static("cross-origin-opener-policy");

/// A year; no `includeSubDomains`, since other hosts of the researchers' domain may still
/// be served over plain HTTP. Sent only with `--secure-cookies` (the site is on TLS): on a
/// plain-HTTP site browsers ignore it, and over TLS it keeps them from ever trying HTTP.
const STRICT_TRANSPORT_SECURITY_VALUE: &str = "max-age=31536000";

/// Middleware: the headers every response carries; `secure` is `--secure-cookies`.
pub async fn headers(State(secure): State<bool>, req: Request, next: Next) -> Response {
    let mut response = next.run(req).await;
    let h = response.headers_mut();
    let set = |h: &mut axum::http::HeaderMap, name: HeaderName, value: &'static str| {
        h.entry(name).or_insert(HeaderValue::from_static(value));
    };
    set(h, CONTENT_SECURITY_POLICY, CONTENT_SECURITY_POLICY_VALUE);
    set(h, X_CONTENT_TYPE_OPTIONS, "nosniff");
    set(h, REFERRER_POLICY, "same-origin");
    set(h, X_FRAME_OPTIONS, "DENY");
    set(h, CROSS_ORIGIN_OPENER_POLICY, "same-origin");
    if secure {
        set(h, STRICT_TRANSPORT_SECURITY, STRICT_TRANSPORT_SECURITY_VALUE);
    }
    response
}

const SEC_FETCH_SITE: HeaderName = HeaderName::from_static("sec-fetch-site");

/// Whether a request may change state: not from another site. Browsers send
/// `Sec-Fetch-Site` with every request (it is then the answer: `same-origin`, or `none`
/// for one the user made, such as a bookmark; `same-site` is a sibling host and refused) and
/// `Origin` with every cross-origin POST (older browsers without the first: it must name
/// the host the request went to). A request with neither comes from no browser page (curl,
/// a script, the tests' client): it could send any header it liked, so refusing it would
/// protect nothing, and it is let through. `host`: where the request went (`Host`, or
/// HTTP/2's authority).
fn same_origin(headers: &HeaderMap, host: Option<&str>) -> bool {
    if let Some(site) = headers.get(SEC_FETCH_SITE) {
        return matches!(site.as_bytes(), b"same-origin" | b"none");
    }
    let Some(origin) = headers.get(ORIGIN) else {
        return true;
    };
    let origin_host = origin
        .to_str()
        .ok()
        .and_then(|o| o.strip_prefix("https://").or_else(|| o.strip_prefix("http://")));
    matches!((origin_host, host), (Some(o), Some(h)) if o.eq_ignore_ascii_case(h))
}

/// Middleware: a state-changing request (anything but GET, HEAD and OPTIONS) from another
/// site is answered 403 before any participant is made or cookie set; an API path gets
/// the API's JSON error, a page its HTML page.
pub async fn refuse_cross_site(req: Request, next: Next) -> Response {
    let safe = matches!(*req.method(), Method::GET | Method::HEAD | Method::OPTIONS);
    let host = req
        .headers()
        .get(HOST)
        .and_then(|h| h.to_str().ok())
        .or_else(|| req.uri().authority().map(|a| a.as_str()));
    if safe || same_origin(req.headers(), host) {
        return next.run(req).await;
    }
    let message = "This request came from another site; only this site's own pages may send it. Nothing was stored.";
    if req.uri().path().starts_with("/api/") {
        ApiError::new(StatusCode::FORBIDDEN, message).into_response()
    } else {
        PageError::Forbidden(message.to_owned()).into_response()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn headers(pairs: &[(&'static str, &'static str)]) -> HeaderMap {
        let mut h = HeaderMap::new();
        for (name, value) in pairs {
            h.insert(HeaderName::from_static(name), HeaderValue::from_static(value));
        }
        h
    }

    /// Whether a request with these headers, to the `Host` among them, may change state.
    fn allowed(pairs: &[(&'static str, &'static str)]) -> bool {
        let h = headers(pairs);
        let host = h.get(HOST).and_then(|v| v.to_str().ok());
        same_origin(&h, host)
    }

    #[test]
    fn only_requests_from_this_site_or_no_page_may_change_state() {
        let host = ("host", "study.example:8443");
        assert!(allowed(&[]), "no browser page: curl, scripts");
        assert!(allowed(&[("sec-fetch-site", "same-origin")]));
        assert!(allowed(&[("sec-fetch-site", "none")]));
        assert!(!allowed(&[("sec-fetch-site", "cross-site")]));
        assert!(!allowed(&[("sec-fetch-site", "same-site")]));
        assert!(
            !allowed(&[
                ("sec-fetch-site", "cross-site"),
                ("origin", "https://study.example:8443"),
                host
            ]),
            "Sec-Fetch-Site decides when present"
        );
        assert!(allowed(&[("origin", "https://study.example:8443"), host]));
        assert!(allowed(&[("origin", "http://Study.example:8443"), host]));
        assert!(!allowed(&[("origin", "https://evil.example"), host]));
        assert!(!allowed(&[("origin", "https://study.example"), host]), "another port");
        assert!(!allowed(&[("origin", "null"), host]), "a sandboxed or file: page");
        assert!(
            !allowed(&[("origin", "https://study.example:8443")]),
            "no host to match"
        );
    }
}
