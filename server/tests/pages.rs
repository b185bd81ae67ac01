//! Pages, cookies, consent, static files and the health check, against the real binary: the
//! first visit gets a participant cookie that is kept; playing needs consent, which is
//! remembered, and a game link's query survives the consent page, which redirects to local
//! paths only; unknown pages are HTML 404s; static files are served with their types.

mod common;

use common::{set_cookie, Browser, Server};
use reqwest::header::{CONTENT_TYPE, COOKIE, LOCATION};
use reqwest::StatusCode;
use uuid::Uuid;

const CANVAS: &str = r#"<canvas id="game-canvas" width="600" height="600" data-game="varying-number" role="img" aria-label="The game field of Varying number: the robots, the walls and the goal" tabindex="0"></canvas>"#;

#[tokio::test]
async fn health_check_answers_ok() {
    let server = Server::start();
    let response = reqwest::get(server.url("/healthz")).await.unwrap();
    assert_eq!(response.status(), StatusCode::OK);
    assert!(
        set_cookie(&response, "participant").is_none(),
        "health probes must not create participants"
    );
    let body: serde_json::Value = response.json().await.unwrap();
    assert_eq!(body["status"], "ok", "{body}");
    assert_eq!(body["store"], common::store_name(), "{body}");
    assert_eq!(body["verifications"], 0, "nothing submitted, nothing verified: {body}");
    assert_eq!(
        body["verification"],
        serde_json::json!({ "alive": true, "pending": 0 }),
        "{body}"
    );
    assert!(
        body.get("server").is_none(),
        "no host name or process id in public: {body}"
    );
    assert!(!body.to_string().contains(&server.pid().to_string()), "{body}");
}

#[tokio::test]
async fn health_check_names_the_server_to_the_researcher_key_only() {
    const KEY: &str = "health-researcher-key-0123";
    let server = Server::start_with_args(&["--researcher-key", KEY]);
    let client = reqwest::Client::new();
    let health = |key: Option<&'static str>| {
        let request = client.get(server.url("/healthz"));
        async move {
            let request = match key {
                Some(k) => request.bearer_auth(k),
                None => request,
            };
            let response = request.send().await.unwrap();
            (response.status(), response.text().await.unwrap())
        }
    };
    let (status, body) = health(Some(KEY)).await;
    assert_eq!(status, StatusCode::OK);
    let body: serde_json::Value = serde_json::from_str(&body).unwrap();
    assert!(
        body["server"]
            .as_str()
            .is_some_and(|id| id.contains(&format!(":{}:", server.pid()))),
        "the server's claim id names its process: {body}"
    );
    let (status, body) = health(None).await;
    assert_eq!(status, StatusCode::OK);
    assert!(!body.contains("\"server\""), "{body}");
    let (status, body) = health(Some("not-the-key-at-all-0000")).await;
    assert_eq!(status, StatusCode::FORBIDDEN, "{body}");
    assert!(!body.contains(&server.pid().to_string()), "{body}");
}

#[tokio::test]
async fn first_visit_gets_a_participant_cookie_that_is_kept() {
    let server = Server::start();
    let client = reqwest::Client::new();

    let first = client.get(server.url("/")).send().await.unwrap();
    assert_eq!(first.status(), StatusCode::OK);
    let header = set_cookie(&first, "participant").expect("a first visit sets the participant cookie");
    let attributes: Vec<&str> = header.split(';').map(str::trim).collect();
    for wanted in ["HttpOnly", "SameSite=Lax", "Path=/"] {
        assert!(attributes.contains(&wanted), "{wanted} missing in {header:?}");
    }
    let max_age: u64 = attributes
        .iter()
        .find_map(|a| a.strip_prefix("Max-Age="))
        .expect("a persistent cookie")
        .parse()
        .unwrap();
    assert_eq!(
        max_age,
        365 * 24 * 3600,
        "the cookie lasts --participant-cookie-days (a year by default)"
    );
    let value = attributes[0].strip_prefix("participant=").unwrap();
    let id = Uuid::parse_str(value).expect("the participant id is a UUID");
    assert_eq!(id.get_version_num(), 4);

    let second = client
        .get(server.url("/"))
        .header(COOKIE, format!("participant={value}"))
        .send()
        .await
        .unwrap();
    assert_eq!(second.status(), StatusCode::OK);
    assert!(
        set_cookie(&second, "participant").is_none(),
        "a valid cookie is kept, not replaced"
    );

    let garbage = client
        .get(server.url("/"))
        .header(COOKIE, "participant=not-a-uuid")
        .send()
        .await
        .unwrap();
    let replaced = set_cookie(&garbage, "participant").expect("a malformed id is replaced");
    assert_ne!(replaced, header);

    let api = client
        .get(server.url(&format!("/api/trials/{}", Uuid::new_v4())))
        .send()
        .await
        .unwrap();
    assert!(
        set_cookie(&api, "participant").is_some(),
        "an API request without a cookie gets one too"
    );

    let pool = server.db().await;
    let (n,): (i64,) = sqlx::query_as("SELECT COUNT(*) FROM participants WHERE id = $1 AND consented_at IS NULL")
        .bind(value)
        .fetch_one(&pool)
        .await
        .unwrap();
    assert_eq!(n, 1, "the participant has a row, not yet consented");
}

#[tokio::test]
async fn landing_page_lists_the_games_in_the_layout() {
    let server = Server::start();
    let response = reqwest::get(server.url("/")).await.unwrap();
    assert!(response.headers()[CONTENT_TYPE]
        .to_str()
        .unwrap()
        .starts_with("text/html"));
    let html = response.text().await.unwrap();
    assert!(common::unhashed(&html).contains(r#"<link rel="stylesheet" href="/static/css/site.css">"#));
    assert!(html.contains(r#"<a class="site-name" href="/">SwarmControl</a>"#));
    for game in swarm_core::games::all() {
        assert!(
            html.contains(&format!(r#"<a href="/play/{}">{}</a>"#, game.name, game.title)),
            "{}",
            game.name
        );
        assert!(html.contains(game.parameter_label));
    }
}

#[tokio::test]
async fn playing_needs_consent_which_is_remembered() {
    let server = Server::start();
    let browser = Browser::new(&server);

    let before = browser
        .http
        .get(server.url("/play/varying-number"))
        .send()
        .await
        .unwrap();
    assert_eq!(before.status(), StatusCode::SEE_OTHER);
    assert_eq!(before.headers()[LOCATION], "/consent?next=/play/varying-number");

    let consent = browser
        .http
        .get(server.url("/consent?next=/play/varying-number"))
        .send()
        .await
        .unwrap();
    assert_eq!(consent.status(), StatusCode::OK);
    let html = consent.text().await.unwrap();
    assert!(html.contains(r#"<form method="post" action="/consent""#));
    assert!(html.contains(r#"<input type="hidden" name="next" value="/play/varying-number">"#));
    assert!(html.contains("I accept"));
    assert!(html.contains("18"));

    let accepted = browser
        .http
        .post(server.url("/consent"))
        .header(CONTENT_TYPE, "application/x-www-form-urlencoded")
        .body("next=%2Fplay%2Fvarying-number")
        .send()
        .await
        .unwrap();
    assert_eq!(accepted.status(), StatusCode::SEE_OTHER);
    assert_eq!(accepted.headers()[LOCATION], "/play/varying-number");
    let consent_cookie = set_cookie(&accepted, "consent").expect("accepting sets the consent cookie");
    assert!(consent_cookie.starts_with("consent=v1;"));
    assert!(consent_cookie.contains("HttpOnly") && consent_cookie.contains("SameSite=Lax"));

    let page = browser
        .http
        .get(server.url("/play/varying-number"))
        .send()
        .await
        .unwrap();
    assert_eq!(page.status(), StatusCode::OK);
    let html = page.text().await.unwrap();
    assert!(html.contains(CANVAS), "{html}");
    assert!(html.contains(r#"<div id="game-status" role="status"></div>"#));
    assert!(common::unhashed(&html).contains(r#"<script type="module" src="/static/js/play.js"></script>"#));
    assert!(html.contains("How to play"));
    for line in swarm_core::games::find("varying-number").unwrap().how_to_play {
        assert!(html.contains(&format!("<li>{line}</li>")), "{line}");
    }

    // The database remembers consent too: the participant cookie alone is enough.
    let participant = browser.cookie("participant").unwrap();
    let pool = server.db().await;
    let (consented_at,): (Option<String>,) = sqlx::query_as("SELECT consented_at FROM participants WHERE id = $1")
        .bind(&participant)
        .fetch_one(&pool)
        .await
        .unwrap();
    assert!(consented_at.is_some_and(|t| t.ends_with('Z')));
    let without_consent_cookie = reqwest::Client::builder()
        .redirect(reqwest::redirect::Policy::none())
        .build()
        .unwrap()
        .get(server.url("/play/varying-number"))
        .header(COOKIE, format!("participant={participant}"))
        .send()
        .await
        .unwrap();
    assert_eq!(without_consent_cookie.status(), StatusCode::OK);

    let unknown = browser.http.get(server.url("/play/chess")).send().await.unwrap();
    assert_eq!(unknown.status(), StatusCode::NOT_FOUND);
    assert!(unknown.text().await.unwrap().contains("<h1>Not found</h1>"));
}

#[tokio::test]
async fn the_query_of_a_game_link_survives_the_consent_page() {
    let server = Server::start();
    let browser = Browser::new(&server);
    let before = browser
        .http
        .get(server.url("/play/varying-number?PROLIFIC_PID=abc&clock=manual"))
        .send()
        .await
        .unwrap();
    assert_eq!(before.status(), StatusCode::SEE_OTHER);
    assert_eq!(
        before.headers()[LOCATION],
        "/consent?next=/play/varying-number%3FPROLIFIC_PID%3Dabc%26clock%3Dmanual"
    );
    let consent = browser
        .http
        .get(server.url(before.headers()[LOCATION].to_str().unwrap()))
        .send()
        .await
        .unwrap();
    let html = consent.text().await.unwrap();
    assert!(
        html.contains(
            r#"<input type="hidden" name="next" value="/play/varying-number?PROLIFIC_PID=abc&amp;clock=manual">"#
        ),
        "{html}"
    );
    let accepted = browser
        .http
        .post(server.url("/consent"))
        .header(CONTENT_TYPE, "application/x-www-form-urlencoded")
        .body("next=%2Fplay%2Fvarying-number%3FPROLIFIC_PID%3Dabc%26clock%3Dmanual")
        .send()
        .await
        .unwrap();
    assert_eq!(
        accepted.headers()[LOCATION],
        "/play/varying-number?PROLIFIC_PID=abc&clock=manual"
    );
}

#[tokio::test]
async fn consent_only_redirects_to_local_paths() {
    let server = Server::start();
    let browser = Browser::new(&server);
    for (next, expected) in [
        ("%2F%2Fevil.example", "/"),
        ("https%3A%2F%2Fevil.example", "/"),
        ("%2F", "/"),
    ] {
        let response = browser
            .http
            .post(server.url("/consent"))
            .header(CONTENT_TYPE, "application/x-www-form-urlencoded")
            .body(format!("next={next}"))
            .send()
            .await
            .unwrap();
        assert_eq!(response.status(), StatusCode::SEE_OTHER);
        assert_eq!(response.headers()[LOCATION], expected, "next={next}");
    }
}

#[tokio::test]
async fn unknown_pages_are_html_404s() {
    let server = Server::start();
    let response = reqwest::get(server.url("/no/such/page")).await.unwrap();
    assert_eq!(response.status(), StatusCode::NOT_FOUND);
    assert!(response.headers()[CONTENT_TYPE]
        .to_str()
        .unwrap()
        .starts_with("text/html"));
}

#[tokio::test]
async fn static_files_are_served_with_their_types() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("css")).unwrap();
    std::fs::write(dir.path().join("css/site.css"), "body {}").unwrap();
    std::fs::write(dir.path().join("client_bg.wasm"), b"\0asm\x01\0\0\0").unwrap();
    let server = Server::start_with_static(dir.path());

    let wasm = reqwest::get(server.url("/static/client_bg.wasm")).await.unwrap();
    assert_eq!(wasm.status(), StatusCode::OK);
    assert_eq!(
        wasm.headers()[CONTENT_TYPE],
        "application/wasm",
        "browsers only stream-compile application/wasm"
    );
    assert_eq!(&wasm.bytes().await.unwrap()[..], b"\0asm\x01\0\0\0");

    let css = reqwest::get(server.url("/static/css/site.css")).await.unwrap();
    assert_eq!(css.headers()[CONTENT_TYPE], "text/css");
    assert_eq!(
        reqwest::get(server.url("/static/missing.js")).await.unwrap().status(),
        StatusCode::NOT_FOUND
    );
}

#[tokio::test]
async fn the_repository_stylesheet_is_served() {
    let server = Server::start();
    let css = reqwest::get(server.url("/static/css/site.css")).await.unwrap();
    assert_eq!(css.status(), StatusCode::OK);
    assert!(css.text().await.unwrap().contains("#game-canvas"));
}
