//! Text a participant can send never reaches a page as markup: a payload that would open a
//! script, an element or an attribute is put into every value a request can carry (the user
//! agent stored with a trial, every query parameter each page reads, path segments, the
//! recruiting services' ids, the consent form's `next`) and every page that may show it (or
//! an error about it) must carry it escaped, or not at all: 134 pages, of which at least 20
//! must quote it back as text, so the check is not vacuous. API errors that quote the input
//! are JSON with `nosniff`.

mod common;

use common::{Browser, Server};
use reqwest::header::{CONTENT_TYPE, USER_AGENT};
use reqwest::StatusCode;
use serde_json::{json, Value};

/// Breaks out of an attribute and of text, in both quote styles.
const PAYLOAD: &str = "\"'><script>alert(1)</script><img src=x onerror=alert(2)>";

/// The parts of [`PAYLOAD`] that must never appear unescaped.
const MARKUP: [&str; 3] = ["<script>alert", "<img src=x", "'><"];

fn encoded() -> String {
    PAYLOAD
        .bytes()
        .map(|b| {
            if b.is_ascii_alphanumeric() {
                (b as char).to_string()
            } else {
                format!("%{b:02X}")
            }
        })
        .collect()
}

fn assert_escaped(path: &str, status: StatusCode, body: &str) {
    assert!(!status.is_server_error(), "{path}: {status}");
    for markup in MARKUP {
        assert!(
            !body.contains(markup),
            "{path} ({status}) shows {markup:?} unescaped:\n{body}"
        );
    }
}

#[tokio::test]
async fn participant_text_is_escaped_in_every_page() {
    let server = Server::start();
    let browser = Browser::consented(&server).await;

    // A trial stored with the payload as its user agent (the one free text we store).
    let a: Value = browser
        .post_json(&server, "/api/trials/start", &json!({ "game": "robot-positioning" }))
        .await;
    let record = json!({
        "game": a["game"], "parameter": a["parameter"], "seed": a["seed"],
        "input": [{"n": 30, "k": 1}], "outcome": "abandoned", "completion_ticks": 30
    });
    let submitted = browser
        .http
        .post(server.url("/api/trials"))
        .header(USER_AGENT, PAYLOAD)
        .json(&json!({ "trial_id": a["trial_id"], "record": record }))
        .send()
        .await
        .unwrap();
    assert_eq!(submitted.status(), StatusCode::CREATED);
    let id = a["trial_id"].as_str().unwrap();
    let view = browser.await_verdict(&server, id).await;
    assert_eq!(view["user_agent"], PAYLOAD, "stored verbatim; JSON carries it as data");

    let p = encoded();
    let mut paths = vec![
        "/".to_owned(),
        format!("/?{p}={p}"),
        format!("/consent?next={p}"),
        format!("/consent?next=/{p}"),
        format!("/{p}"),
        format!("/play/{p}"),
        format!("/play/robot-positioning?clock={p}&{p}=1"),
        format!("/sandbox/{p}"),
        format!("/trials/{id}/end"),
        format!("/trials/{p}/end"),
        "/results".to_owned(),
        "/results/columns".to_owned(),
        format!("/results/{p}"),
        format!("/results/robot-positioning/{p}"),
        format!("/watch?clock={p}"),
    ];
    for game in [
        "varying-number",
        "varying-visualization",
        "robot-positioning",
        "varying-noise",
    ] {
        for key in ["parameter", "view", "seed"] {
            paths.push(format!("/sandbox/{game}?{key}={p}"));
        }
        for key in [
            "cutoff",
            "from",
            "to",
            "source",
            "mine",
            "bins",
            "input_logs",
            "status",
            p.as_str(),
        ] {
            paths.push(format!("/results/{game}?{key}={p}"));
            paths.push(format!("/results/{game}/trials.csv?{key}={p}"));
        }
        paths.push(format!("/results/{game}?source=live&mine=true"));
        paths.push(format!("/results/{game}/trials.csv?status=all"));
    }
    // The recruiting services' ids (issue 9), on every page that reads them.
    for page in ["/", "/consent", "/play/robot-positioning"] {
        for key in ["PROLIFIC_PID", "workerId"] {
            paths.push(format!("{page}?{key}={p}"));
        }
        paths.push(format!("{page}?PROLIFIC_PID=ok&STUDY_ID={p}&SESSION_ID={p}"));
        paths.push(format!("{page}?workerId=ok&hitId={p}&assignmentId={p}"));
    }
    for key in ["world", "preset", "robots", "noise", "shape", "view", "seed"] {
        paths.push(format!("/watch?{key}={p}"));
        paths.push(format!("/watch?world=journal-maze&{key}={p}"));
    }
    let mut echoed = Vec::new();
    for path in &paths {
        let (status, body) = browser.get(&server, path).await;
        assert_escaped(path, status, &body);
        if body.contains("&lt;script&gt;alert(1)") {
            echoed.push(path.clone());
        }
    }
    // The check is not vacuous: pages that quote a bad value back do show the payload, as
    // text (error messages, the sandbox's and the results' "… is not …" sentences).
    assert!(
        echoed.len() >= 20,
        "only {} pages quoted the payload: {echoed:?}",
        echoed.len()
    );

    // The consent form posted with the payload as `next`: the redirect goes home.
    let posted = browser
        .http
        .post(server.url("/consent"))
        .header(CONTENT_TYPE, "application/x-www-form-urlencoded")
        .body(format!("next={p}"))
        .send()
        .await
        .unwrap();
    assert_eq!(posted.status(), StatusCode::SEE_OTHER);
    assert_eq!(posted.headers()["location"], "/");

    // API errors that quote the input are JSON, never sniffed as HTML.
    let refused = browser
        .http
        .post(server.url("/api/trials/start"))
        .json(&json!({ "game": PAYLOAD }))
        .send()
        .await
        .unwrap();
    assert_eq!(refused.status(), StatusCode::UNPROCESSABLE_ENTITY);
    assert!(refused.headers()[CONTENT_TYPE]
        .to_str()
        .unwrap()
        .starts_with("application/json"));
    assert_eq!(refused.headers()["x-content-type-options"], "nosniff");
    eprintln!(
        "{} pages checked with the payload in every value they read; {} quoted it back, escaped",
        paths.len() + 1,
        echoed.len()
    );
}
