//! Security headers on every response: a Content-Security-Policy that lets the page run our
//! own scripts and WebAssembly and nothing else (no inline script or style exists to allow,
//! so none is), no MIME sniffing, no referrer beyond our origin, no framing by other sites.

use axum::extract::Request;
use axum::http::header::{
    HeaderName, HeaderValue, CONTENT_SECURITY_POLICY, REFERRER_POLICY, X_CONTENT_TYPE_OPTIONS, X_FRAME_OPTIONS,
};
use axum::middleware::Next;
use axum::response::Response;

/// `'wasm-unsafe-eval'` is what compiling WebAssembly needs (it allows no JavaScript eval);
/// `data:` images are the canvas's exports; every fetch goes to this origin.
pub const CONTENT_SECURITY_POLICY_VALUE: &str = "default-src 'none'; script-src 'self' 'wasm-unsafe-eval'; \
     style-src 'self'; img-src 'self' data:; connect-src 'self'; base-uri 'none'; form-action 'self'; \
     frame-ancestors 'none'";

const CROSS_ORIGIN_OPENER_POLICY: HeaderName = HeaderName::from_static("cross-origin-opener-policy");

pub async fn headers(req: Request, next: Next) -> Response {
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
    response
}
