//! Every response carries the security headers: pages, the API (errors included), static
//! files and the health check, with a Content-Security-Policy admitting our own scripts and
//! wasm only, `nosniff`, the referrer policy and the framing refusal. Cookies are HttpOnly
//! and SameSite=Lax, and Secure only with `--secure-cookies`.

mod common;

use common::Server;

#[tokio::test]
async fn every_kind_of_response_has_the_security_headers() {
    let server = Server::start();
    let client = reqwest::Client::new();
    for path in [
        "/",
        "/watch",
        "/results",
        "/api/trials/nope",
        "/no-such-page",
        "/static/js/play.js",
        "/healthz",
    ] {
        let response = client.get(server.url(path)).send().await.unwrap();
        let h = response.headers();
        let csp = h
            .get("content-security-policy")
            .unwrap_or_else(|| panic!("{path}: no Content-Security-Policy"))
            .to_str()
            .unwrap();
        assert!(csp.contains("script-src 'self' 'wasm-unsafe-eval'"), "{path}: {csp}");
        assert!(
            csp.contains("default-src 'none'") && !csp.contains("unsafe-inline"),
            "{path}: {csp}"
        );
        assert_eq!(h["x-content-type-options"], "nosniff", "{path}");
        assert_eq!(h["referrer-policy"], "same-origin", "{path}");
        assert_eq!(h["x-frame-options"], "DENY", "{path}");
    }
}

#[tokio::test]
async fn cookies_are_http_only_lax_and_secure_only_when_asked() {
    for (args, secure) in [(&[][..], false), (&["--secure-cookies"][..], true)] {
        let server = Server::start_with_args(args);
        let response = reqwest::Client::new().get(server.url("/")).send().await.unwrap();
        let cookie = common::set_cookie(&response, "participant").expect("a new visitor gets a participant cookie");
        assert!(
            cookie.contains("; HttpOnly") && cookie.contains("; SameSite=Lax"),
            "{cookie}"
        );
        assert_eq!(cookie.contains("; Secure"), secure, "{args:?}: {cookie}");
    }
}
