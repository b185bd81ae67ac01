//! Rate limits and the request deadline against the real binary: a participant or an
//! address (new participants included) over its limit gets 429 with `Retry-After` and a
//! JSON message, and nothing is stored; others are not affected; health checks and static
//! files are never limited. A burst passes its size and at most the tokens refilled in the
//! time the requests took, so a slow machine cannot fail the test. Pages and downloads count
//! as API requests do; a made-up participant id costs its address what a new participant
//! does. A client that never finishes its body is answered 408 at the deadline, one that
//! never finishes its headers loses its connection. Downloads whose clients read nothing
//! leave the database to everyone else: a few streams at once (beyond them 429), and
//! submissions answered meanwhile. Runs on SQLite and, with SWARM_TEST_POSTGRES_URL, on
//! PostgreSQL.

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
    // Another participant has its own allowance; pages count against it as the API does.
    let other = Browser::new(&server);
    assert_eq!(start(&other, &server).await.status(), StatusCode::CREATED);
    let page = browser.http.get(server.url("/results")).send().await.unwrap();
    expect_429(page, "from this participant (at most 40 a minute)").await;
    // The bucket refills at 40 a minute: one more after 1.5 s.
    tokio::time::sleep(Duration::from_millis(1600)).await;
    assert_eq!(start(&browser, &server).await.status(), StatusCode::CREATED);
}

/// 12 requests from clients that would each make a participant: without a cookie, or with
/// `made_up_ids` (a participant id the store does not know).
async fn requests_of_new_participants(server: &Server, made_up_ids: bool) -> Vec<reqwest::Response> {
    let mut answers = Vec::new();
    for _ in 0..12 {
        let fresh = Browser::new(server);
        let mut request = fresh.http.get(server.url("/api/results/varying-number"));
        if made_up_ids {
            request = request.header("cookie", format!("participant={}", uuid::Uuid::new_v4()));
        }
        answers.push(request.send().await.unwrap());
    }
    answers
}

#[tokio::test]
async fn an_address_over_its_limit_is_refused_new_participants_included() {
    for made_up_ids in [false, true] {
        address_limit_counts_new_participants(made_up_ids).await;
    }
}

async fn address_limit_counts_new_participants(made_up_ids: bool) {
    let server = Server::start_with_args(&["--rate-limit-address", "40"]);
    // Clients that never keep their cookie, or make one up: each request would make a
    // participant.
    let t0 = Instant::now();
    let mut answers = requests_of_new_participants(&server, made_up_ids).await;
    let elapsed = t0.elapsed();
    let ok = answers.iter().filter(|r| r.status() == StatusCode::OK).count();
    // A new participant's API request counts twice (its creation and the request): the
    // burst of 10 lets 5 through, and each refilled token half a request more.
    let refills = refilled(40, elapsed);
    assert!(
        (5..=5 + refills.div_ceil(2)).contains(&ok),
        "made-up ids {made_up_ids}: {ok} in {elapsed:?}: {:?}",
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
    // Until the body's JSON has arrived (the connection may stay open).
    let text = read_until(&mut stream, |t| t.contains("\"}")).await;
    let waited = sent.elapsed();
    assert!(text.starts_with("HTTP/1.1 408"), "{text}");
    assert!(text.contains("longer than 1 s"), "{text}");
    assert!(
        waited >= Duration::from_secs(1) && waited < Duration::from_secs(10),
        "{waited:?}"
    );
    assert_eq!(server.count("trial_assignments").await, 0);
}

#[tokio::test]
async fn headers_that_never_finish_lose_their_connection() {
    let server = Server::start_with_args(&["--header-read-timeout-seconds", "1"]);
    let host = server.base.trim_start_matches("http://").to_owned();
    // Before the connection: the server's timer may start when it accepts it.
    let sent = Instant::now();
    let mut stream = tokio::net::TcpStream::connect(&host).await.unwrap();
    stream
        .write_all(format!("GET / HTTP/1.1\r\nHost: {host}\r\nX-Slow: ").as_bytes())
        .await
        .unwrap();
    let mut buf = [0u8; 4096];
    // Closed (perhaps after a 408 head, never a page) within a few seconds.
    let mut answer = Vec::new();
    loop {
        let read = tokio::time::timeout(Duration::from_secs(10), stream.read(&mut buf))
            .await
            .expect("the connection is closed within 10 s");
        match read {
            Ok(0) | Err(_) => break,
            Ok(n) => answer.extend_from_slice(&buf[..n]),
        }
    }
    let waited = sent.elapsed();
    assert!(waited >= Duration::from_secs(1), "{waited:?}");
    let text = String::from_utf8_lossy(&answer);
    assert!(!text.contains("200 OK"), "{text}");
}

/// Sends a download request on a connection of its own and reads nothing of the answer.
async fn stalled_download(host: &str) -> tokio::net::TcpStream {
    let mut stream = tokio::net::TcpStream::connect(host).await.unwrap();
    let request = format!("GET /results/trials.csv?status=all&input_logs=true HTTP/1.1\r\nHost: {host}\r\n\r\n");
    stream.write_all(request.as_bytes()).await.unwrap();
    stream
}

/// What arrives on `stream`, as text, until `enough` says so or the server closes it.
async fn read_until(stream: &mut tokio::net::TcpStream, enough: impl Fn(&str) -> bool) -> String {
    let mut answer = Vec::new();
    let mut buf = [0u8; 8192];
    while !enough(&String::from_utf8_lossy(&answer)) {
        let n = tokio::time::timeout(Duration::from_secs(10), stream.read(&mut buf))
            .await
            .expect("an answer within 10 s")
            .unwrap();
        if n == 0 {
            break;
        }
        answer.extend_from_slice(&buf[..n]);
    }
    String::from_utf8_lossy(&answer).into_owned()
}

/// Stores `n` rejected trials of `participant` at once, straight into the database.
async fn store_rejected_trials(server: &Server, participant: &str, n: i64) {
    let log = format!("[{}]", vec![r#"{"n":1,"k":0}"#; 140].join(","));
    let pool = server.db_writer().await;
    sqlx::query(
        "WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n WHERE i < $2) \
         INSERT INTO trial_assignments (trial_id, participant_id, game, variant, parameter, seed, created_at) \
         SELECT 'bulk-' || i, $1, 'varying-number', 'constant-total-force', '30', 1000000 + i, '2026-12-18T00:00:00.000Z' FROM n",
    )
    .bind(participant)
    .bind(n)
    .execute(&pool)
    .await
    .unwrap();
    sqlx::query(
        "INSERT INTO trials (id, participant_id, game, variant, parameter, seed, outcome, completion_ticks, input_log, \
         source, status, created_at, rejection_reason) \
         SELECT trial_id, participant_id, game, variant, parameter, seed, 'abandoned', 60, $1, 'live', 'rejected', \
         created_at, 'stored by the test' FROM trial_assignments WHERE trial_id LIKE 'bulk-%'",
    )
    .bind(log)
    .execute(&pool)
    .await
    .unwrap();
    pool.close().await;
}

#[tokio::test]
async fn downloads_that_stop_reading_leave_the_database_to_submissions() {
    let server = Server::start_with_args(&["--download-streams", "2"]);
    let browser = Browser::consented(&server).await;
    // Something to download that cannot sit in the sockets' buffers: 3,000 rejected
    // trials (the verifier leaves them alone) of 2 KB of log each, 6 MB a download.
    store_rejected_trials(&server, &browser.cookie("participant").unwrap(), 3000).await;
    let host = server.base.trim_start_matches("http://").to_owned();
    let mut stalled = Vec::new();
    for _ in 0..8 {
        stalled.push(stalled_download(&host).await);
    }
    tokio::time::sleep(Duration::from_millis(500)).await;
    // Every database request is answered meanwhile, submissions included.
    let t0 = Instant::now();
    for seed in 201..204 {
        let id = server.genuine_win(&browser, "varying-number-n30", Some(seed)).await;
        assert_eq!(browser.await_verdict(&server, &id).await["status"], "verified");
    }
    assert!(t0.elapsed() < Duration::from_secs(30), "{:?}", t0.elapsed());
    // Two were streamed; the others were told to come back, with a JSON message.
    let mut refused = 0;
    for stream in &mut stalled {
        // A refusal's JSON, or a download's head.
        let answer = read_until(stream, |t| t.contains("\"}") || t.starts_with("HTTP/1.1 200")).await;
        if answer.starts_with("HTTP/1.1 429") {
            refused += 1;
            let head = answer.to_ascii_lowercase();
            assert!(head.contains("\r\nretry-after: 10\r\n"), "{answer}");
            assert!(head.contains("content-type: application/json"), "{answer}");
            assert!(
                answer.contains("{\"error\":\"too many downloads at once (at most 2 streamed at a time)"),
                "{answer}"
            );
        } else {
            assert!(answer.starts_with("HTTP/1.1 200"), "{answer}");
        }
    }
    assert_eq!(refused, 6);
}
