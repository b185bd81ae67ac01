//! Every response carries the security headers: pages, the API (errors included), static
//! files and the health check, with a Content-Security-Policy admitting our own scripts and
//! wasm only, `nosniff`, the referrer policy and the framing refusal. Cookies are HttpOnly
//! and SameSite=Lax, and Secure only with `--secure-cookies`, as HSTS is. A state-changing
//! request from another site (the consent form posted by a foreign page, an API POST) is
//! refused 403 and changes nothing; the site's own and non-browser clients' are served.
//! Start-up errors never show the database's password. Runs on SQLite and, with
//! SWARM_TEST_POSTGRES_URL, on PostgreSQL.

mod common;

use common::{Browser, Server};
use reqwest::header::{CONTENT_TYPE, ORIGIN};
use reqwest::StatusCode;
use serde_json::Value;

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
        for path in ["/", "/healthz", "/static/css/site.css", "/api/trials/nope"] {
            let response = reqwest::Client::new().get(server.url(path)).send().await.unwrap();
            let hsts = response.headers().get("strict-transport-security");
            assert_eq!(hsts.is_some(), secure, "{args:?} {path}: {hsts:?}");
            if let Some(hsts) = hsts {
                assert_eq!(hsts, "max-age=31536000", "{path}");
            }
        }
    }
}

/// POSTs the consent form from a client with no cookies, with `headers`.
async fn post_consent(server: &Server, headers: &[(&'static str, String)]) -> reqwest::Response {
    let mut request = reqwest::Client::builder()
        .redirect(reqwest::redirect::Policy::none())
        .build()
        .unwrap()
        .post(server.url("/consent"))
        .header(CONTENT_TYPE, "application/x-www-form-urlencoded")
        .body("next=%2Fplay%2Fvarying-number");
    for (name, value) in headers {
        request = request.header(*name, value);
    }
    request.send().await.unwrap()
}

#[tokio::test]
async fn a_foreign_pages_consent_form_is_refused_and_changes_nothing() {
    let server = Server::start();
    let evil = "https://evil.example".to_owned();
    for headers in [
        vec![("origin", evil.clone())],
        vec![("sec-fetch-site", "cross-site".to_owned())],
        vec![("sec-fetch-site", "same-site".to_owned())],
        vec![("origin", evil.clone()), ("sec-fetch-site", "cross-site".to_owned())],
        vec![("origin", "null".to_owned())],
    ] {
        let response = post_consent(&server, &headers).await;
        assert_eq!(response.status(), StatusCode::FORBIDDEN, "{headers:?}");
        assert!(
            response.headers().get_all("set-cookie").iter().next().is_none(),
            "{headers:?}: no cookie is set or overwritten"
        );
        assert!(response.headers()["content-type"]
            .to_str()
            .unwrap()
            .starts_with("text/html"));
        let page = response.text().await.unwrap();
        assert!(page.contains("came from another site"), "{page}");
    }
    assert_eq!(server.count("participants").await, 0, "no participant was made");

    // A visitor's own cookies are not touched either: their participant stays unconsented.
    let visitor = Browser::new(&server);
    assert_eq!(visitor.get(&server, "/").await.0, StatusCode::OK);
    let id = visitor.cookie("participant").unwrap();
    let refused = visitor
        .http
        .post(server.url("/consent"))
        .header(ORIGIN, &evil)
        .header(CONTENT_TYPE, "application/x-www-form-urlencoded")
        .body("next=%2F")
        .send()
        .await
        .unwrap();
    assert_eq!(refused.status(), StatusCode::FORBIDDEN);
    assert_eq!(visitor.cookie("consent"), None);
    let pool = server.db().await;
    let (consented,): (Option<String>,) = sqlx::query_as("SELECT consented_at FROM participants WHERE id = $1")
        .bind(&id)
        .fetch_one(&pool)
        .await
        .unwrap();
    pool.close().await;
    assert_eq!(consented, None);
    assert_eq!(server.count("participants").await, 1);

    // The API's POSTs too, with the API's JSON error.
    let refused = visitor
        .http
        .post(server.url("/api/trials/start"))
        .header("sec-fetch-site", "cross-site")
        .json(&serde_json::json!({ "game": "varying-number" }))
        .send()
        .await
        .unwrap();
    assert_eq!(refused.status(), StatusCode::FORBIDDEN);
    let body: Value = refused.json().await.unwrap();
    assert!(body["error"].as_str().unwrap().contains("another site"), "{body}");
    assert_eq!(server.count("trial_assignments").await, 0);
}

#[tokio::test]
async fn the_sites_own_consent_form_and_clients_without_a_page_are_served() {
    let server = Server::start();
    let own_origin = server.base.clone();
    for headers in [
        vec![("sec-fetch-site", "same-origin".to_owned())],
        vec![
            ("origin", own_origin.clone()),
            ("sec-fetch-site", "same-origin".to_owned()),
        ],
        // A browser from before Sec-Fetch-Site: its Origin names this host.
        vec![("origin", own_origin.clone())],
        // curl, scripts: no page sent them.
        vec![],
    ] {
        let response = post_consent(&server, &headers).await;
        assert_eq!(response.status(), StatusCode::SEE_OTHER, "{headers:?}");
        assert_eq!(response.headers()["location"], "/play/varying-number");
        assert!(common::set_cookie(&response, "consent").is_some(), "{headers:?}");
        assert!(common::set_cookie(&response, "participant").is_some(), "{headers:?}");
    }
    assert_eq!(server.count("participants").await, 4);
}

#[tokio::test]
async fn a_database_that_cannot_be_opened_is_named_without_its_password() {
    // Port 1: nothing listens, so the connection is refused at once.
    for url in [
        "postgres://swarm:hunter2-secret@127.0.0.1:1/swarm",
        "postgres://swarm@127.0.0.1:1/swarm?password=hunter2-secret",
    ] {
        let output = std::process::Command::new(env!("CARGO_BIN_EXE_swarmcontrol"))
            .args(["serve", "--addr", "127.0.0.1:0", "--database-url", url])
            .env("RUST_LOG", "info")
            .output()
            .unwrap();
        assert!(!output.status.success(), "{url} started");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains("cannot open database"), "{stderr}");
        assert!(stderr.contains("***") && stderr.contains("127.0.0.1:1"), "{stderr}");
        assert!(!stderr.contains("hunter2"), "{stderr}");
    }
}
