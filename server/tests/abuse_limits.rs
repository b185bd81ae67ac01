//! Rate limits and the request deadline against the real binary: a participant or an
//! address (new participants included) over its limit gets 429 with `Retry-After` and a
//! JSON message, and nothing is stored; others are not affected; health checks and static
//! files are never limited. A burst passes its size and at most the tokens refilled in the
//! time the requests took, so a slow machine cannot fail the test. A client that never
//! finishes its body is answered 408 at the deadline.

mod common;

use std::time::{Duration, Instant};

use common::{Browser, Server};
use reqwest::StatusCode;
use serde_json::{json, Value};
use tokio::io::{AsyncReadExt, AsyncWriteExt};

async fn start(browser: &Browser, server: &Server) -> reqwest::Response {
    browser
        .http
        .post(server.url("/api/trials/start"))
        .json(&json!({ "game": "varying-number" }))
        .send()
        .await
        .unwrap()
}

async fn expect_429(response: reqwest::Response, needle: &str) {
    assert_eq!(response.status(), StatusCode::TOO_MANY_REQUESTS);
    let retry: u64 = response.headers()["retry-after"].to_str().unwrap().parse().unwrap();
    assert!((1..=60).contains(&retry), "Retry-After {retry}");
    let body: Value = response.json().await.unwrap();
    let message = body["error"].as_str().expect("a JSON error");
    assert!(message.contains(needle), "{message:?} should mention {needle:?}");
}

/// Tokens a bucket of `per_minute` refills in `elapsed`: what a burst may exceed its size by
/// on a machine slow enough to take that long (the bound is the limiter's promise, so the
/// checks below hold however slow the machine).
fn refilled(per_minute: u32, elapsed: Duration) -> usize {
    (elapsed.as_secs_f64() * f64::from(per_minute) / 60.0).floor() as usize
}

#[tokio::test]
async fn a_participant_over_its_limit_is_refused_and_nothing_is_stored() {
    // 40 a minute: bursts of 10, one more every 1.5 s.
    let server = Server::start_with_args(&["--rate-limit-participant", "40"]);
    let browser = Browser::new(&server);
    let t0 = Instant::now();
    let mut created = 0;
    let refused = loop {
        let response = start(&browser, &server).await;
        if response.status() != StatusCode::CREATED {
            break response;
        }
        created += 1;
        assert!(created <= 40, "never refused");
    };
    let elapsed = t0.elapsed();
    assert!(
        (10..=10 + refilled(40, elapsed)).contains(&created),
        "{created} starts in {elapsed:?}"
    );
    expect_429(refused, "from this participant (at most 40 a minute)").await;
    assert_eq!(
        server.count("trial_assignments").await,
        created as i64,
        "the refused start stored nothing"
    );
    // Another participant has its own allowance; pages are not limited.
    let other = Browser::new(&server);
    assert_eq!(start(&other, &server).await.status(), StatusCode::CREATED);
    assert_eq!(browser.get(&server, "/").await.0, StatusCode::OK);
    // The bucket refills at 40 a minute: one more after 1.5 s.
    tokio::time::sleep(Duration::from_millis(1600)).await;
    assert_eq!(start(&browser, &server).await.status(), StatusCode::CREATED);
}

#[tokio::test]
async fn an_address_over_its_limit_is_refused_new_participants_included() {
    let server = Server::start_with_args(&["--rate-limit-address", "40"]);
    // Clients that never keep their cookie: each request would make a participant.
    let t0 = Instant::now();
    let mut answers = Vec::new();
    for _ in 0..12 {
        let fresh = Browser::new(&server);
        answers.push(
            fresh
                .http
                .get(server.url("/api/results/varying-number"))
                .send()
                .await
                .unwrap(),
        );
    }
    let elapsed = t0.elapsed();
    let ok = answers.iter().filter(|r| r.status() == StatusCode::OK).count();
    // A new participant's API request counts twice (its creation and the request): the
    // burst of 10 lets 5 through, and each refilled token half a request more.
    let refills = refilled(40, elapsed);
    assert!(
        (5..=5 + refills.div_ceil(2)).contains(&ok),
        "{ok} in {elapsed:?}: {:?}",
        answers.iter().map(|r| r.status()).collect::<Vec<_>>()
    );
    let participants = server.count("participants").await as usize;
    expect_429(answers.pop().unwrap(), "from this address (at most 40 a minute)").await;
    // No participant is made for a request refused at its creation; one refilled token
    // between the creation and the request can leave a participant whose request is refused.
    assert!(
        (ok..=ok + refills).contains(&participants),
        "{participants} participants for {ok} answered requests in {elapsed:?}"
    );
    // Health checks and static files are never limited.
    let probe = Browser::new(&server);
    assert_eq!(probe.get(&server, "/healthz").await.0, StatusCode::OK);
    assert_eq!(probe.get(&server, "/static/css/site.css").await.0, StatusCode::OK);
}

#[tokio::test]
async fn a_body_that_never_arrives_is_answered_408() {
    let server = Server::start_with_args(&["--request-timeout-seconds", "1"]);
    let host = server.base.trim_start_matches("http://").to_owned();
    let mut stream = tokio::net::TcpStream::connect(&host).await.unwrap();
    let head = format!(
        "POST /api/trials/start HTTP/1.1\r\nHost: {host}\r\nContent-Type: application/json\r\nContent-Length: 100\r\n\r\n{{\"game\":"
    );
    // Before the write: the server's deadline starts when the request does.
    let sent = Instant::now();
    stream.write_all(head.as_bytes()).await.unwrap();
    let mut answer = Vec::new();
    let mut buf = [0u8; 4096];
    // Read until the body's JSON has arrived (the connection may stay open).
    while !String::from_utf8_lossy(&answer).contains("\"}") {
        let n = tokio::time::timeout(Duration::from_secs(10), stream.read(&mut buf))
            .await
            .expect("an answer within 10 s")
            .unwrap();
        if n == 0 {
            break;
        }
        answer.extend_from_slice(&buf[..n]);
    }
    let waited = sent.elapsed();
    let text = String::from_utf8_lossy(&answer);
    assert!(text.starts_with("HTTP/1.1 408"), "{text}");
    assert!(text.contains("longer than 1 s"), "{text}");
    assert!(
        waited >= Duration::from_secs(1) && waited < Duration::from_secs(10),
        "{waited:?}"
    );
    assert_eq!(server.count("trial_assignments").await, 0);
}
