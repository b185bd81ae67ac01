//! Hostile input at the trial endpoints: arbitrary bytes, a valid submission mangled every
//! way a client can mangle it (fields dropped, types swapped, numbers out of range, unknown
//! fields, bad input runs, deep nesting, huge strings, wrong content types), and an
//! oversized body (413), sent to `POST /api/trials` and `POST /api/trials/start`. Every
//! answer must be a 4xx with a JSON `{"error": "..."}` body, nothing may be stored, and the
//! server must still be healthy.

mod common;

use common::{Browser, Server};
use reqwest::header::CONTENT_TYPE;
use serde_json::{json, Value};

/// A small deterministic generator (xorshift64*), so a failure reproduces.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    fn bytes(&mut self, n: usize) -> Vec<u8> {
        (0..n).map(|_| self.next() as u8).collect()
    }
}

/// Values of the wrong type or out of range for any field.
fn wrong_values() -> Vec<Value> {
    vec![
        Value::Null,
        json!(-1),
        json!(1e30),
        json!(18446744073709551616u128 as f64),
        json!("x".repeat(10_000)),
        json!([]),
        json!({}),
        json!(true),
        json!([[[[[[1]]]]]]),
        json!({"n": 1, "k": 99}),
        json!("🦀\u{0000}"),
    ]
}

/// The ways a valid body is mangled; every one of them makes it invalid.
fn mangled(valid: &Value, rng: &mut Rng) -> Vec<Value> {
    let mut out = Vec::new();
    let top: Vec<String> = valid.as_object().unwrap().keys().cloned().collect();
    let record: Vec<String> = valid["record"].as_object().unwrap().keys().cloned().collect();
    for key in &top {
        let mut v = valid.clone();
        v.as_object_mut().unwrap().remove(key);
        out.push(v);
    }
    for key in record.iter().filter(|k| *k != "variant") {
        let mut v = valid.clone();
        v["record"].as_object_mut().unwrap().remove(key);
        out.push(v);
    }
    let wrong = wrong_values();
    for key in record.iter().chain(top.iter()) {
        for _ in 0..3 {
            let mut v = valid.clone();
            let w = wrong[rng.below(wrong.len())].clone();
            if top.contains(key) {
                v[key.as_str()] = w;
            } else {
                v["record"][key.as_str()] = w;
            }
            out.push(v);
        }
    }
    let mut unknown = valid.clone();
    unknown["record"]["time"] = json!(3.2);
    out.push(unknown);
    let mut unknown_top = valid.clone();
    unknown_top["completion_time"] = json!(1);
    out.push(unknown_top);
    let mut bad_run = valid.clone();
    bad_run["record"]["input"] = json!([{"n": 0, "k": 1}, {"n": 1, "k": 255}, {"n": 1, "k": 0, "u": [99999999, 0]}]);
    out.push(bad_run);
    let mut too_long = valid.clone();
    too_long["record"]["input"] = json!([{"n": 4_000_000_000u32, "k": 0}]);
    out.push(too_long);
    out
}

/// Sends a body; asserts a 4xx JSON error. Returns the status.
async fn send(browser: &Browser, server: &Server, path: &str, body: Vec<u8>, content_type: &str) -> u16 {
    let response = browser
        .http
        .post(server.url(path))
        .header(CONTENT_TYPE, content_type)
        .body(body)
        .send()
        .await
        .unwrap();
    let status = response.status();
    let is_json = response
        .headers()
        .get(CONTENT_TYPE)
        .is_some_and(|v| v.to_str().unwrap().starts_with("application/json"));
    let text = response.text().await.unwrap();
    assert!(status.is_client_error(), "{path}: {status} for a hostile body: {text}");
    assert!(is_json, "{path}: {status} is not JSON: {text}");
    let body: Value = serde_json::from_str(&text).unwrap();
    assert!(
        body["error"].as_str().is_some_and(|m| !m.is_empty()),
        "{path}: no message: {text}"
    );
    status.as_u16()
}

/// Posts a body larger than the limit over a raw connection, reading the answer while the
/// body is still being written (the server may answer and close before taking it all, which
/// an HTTP client reports as a broken pipe instead of the answer). Asserts a JSON error.
async fn oversized(server: &Server, path: &str) -> u16 {
    use tokio::io::{AsyncReadExt, AsyncWriteExt};
    let host = server
        .url("")
        .trim_start_matches("http://")
        .trim_end_matches('/')
        .to_owned();
    let stream = tokio::net::TcpStream::connect(&host).await.unwrap();
    let (mut reader, mut writer) = stream.into_split();
    let body = format!("{{\"game\":\"{}\"}}", "x".repeat(3 * 1024 * 1024));
    let head = format!(
        "POST {path} HTTP/1.1\r\nHost: {host}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    );
    let writing = tokio::spawn(async move {
        // Errors are expected once the server has answered and closed.
        let _ = writer.write_all(head.as_bytes()).await;
        let _ = writer.write_all(body.as_bytes()).await;
    });
    let mut answer = Vec::new();
    let _ = tokio::time::timeout(std::time::Duration::from_secs(10), reader.read_to_end(&mut answer)).await;
    writing.abort();
    let text = String::from_utf8_lossy(&answer);
    let status: u16 = text
        .split(' ')
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no answer: {text}"));
    let (headers, json) = text.split_once("\r\n\r\n").expect("a head and a body");
    assert!(
        headers.to_ascii_lowercase().contains("content-type: application/json"),
        "{text}"
    );
    let json = json.trim();
    // The body may be chunked: take the JSON object inside.
    let json = &json[json.find('{').unwrap()..=json.rfind('}').unwrap()];
    let v: Value = serde_json::from_str(json).unwrap();
    assert!(
        v["error"]
            .as_str()
            .is_some_and(|m| m.contains("limit") || m.contains("large")),
        "{text}"
    );
    status
}

#[tokio::test]
async fn hostile_bodies_get_json_4xx_and_store_nothing() {
    let server = Server::start();
    let browser = Browser::consented(&server).await;
    let started = browser
        .post_json(&server, "/api/trials/start", &json!({"game": "varying-number"}))
        .await;
    let valid = json!({
        "trial_id": started["trial_id"],
        "record": {
            "game": "varying-number",
            "parameter": started["parameter"],
            "seed": started["seed"],
            "input": [{"n": 30, "k": 2}],
            "outcome": "abandoned",
            "completion_ticks": 30
        }
    });
    let mut rng = Rng(0x5eed_1234_abcd_0001);
    let mut sent = 0;
    for body in mangled(&valid, &mut rng) {
        send(
            &browser,
            &server,
            "/api/trials",
            serde_json::to_vec(&body).unwrap(),
            "application/json",
        )
        .await;
        sent += 1;
    }
    for path in ["/api/trials", "/api/trials/start"] {
        for i in 0..100 {
            let len = rng.below(600);
            let bytes = rng.bytes(len);
            let kind = ["application/json", "text/plain", "application/x-www-form-urlencoded"][i % 3];
            send(&browser, &server, path, bytes, kind).await;
            sent += 1;
        }
        // Deep nesting, past serde_json's recursion limit: an error, not a stack overflow.
        let deep = format!("{}{}", "[".repeat(100_000), "]".repeat(100_000));
        send(&browser, &server, path, deep.into_bytes(), "application/json").await;
        assert_eq!(oversized(&server, path).await, 413);
        sent += 2;
    }
    for start in [
        json!({"game": "chess"}),
        json!({"game": 7}),
        json!({"game": "varying-number", "seed": 1}),
        json!({"game": "varying-number", "extra": 1}),
    ] {
        send(
            &browser,
            &server,
            "/api/trials/start",
            serde_json::to_vec(&start).unwrap(),
            "application/json",
        )
        .await;
        sent += 1;
    }
    assert!(sent > 200, "{sent}");
    eprintln!("{sent} hostile requests: every answer a JSON 4xx, nothing stored");
    assert_eq!(server.count("trials").await, 0, "a hostile body was stored");
    let health = browser.http.get(server.url("/healthz")).send().await.unwrap();
    assert!(health.status().is_success(), "the server is unwell after the barrage");
    // The untouched valid body is still accepted: the rejections were for what was wrong.
    let ok = browser
        .http
        .post(server.url("/api/trials"))
        .json(&valid)
        .send()
        .await
        .unwrap();
    assert_eq!(ok.status(), 201);
}
