//! The server calls of a trial: `POST /api/trials/start`, `POST /api/trials` (only through
//! [`crate::outbox`], which keeps a record until it is acknowledged) and
//! `GET /api/trials/{id}/status`, in the core's messages (`swarm_core::trial_protocol`) at
//! its paths.
//!
//! The fetch plumbing is thin; parsing answers (and turning failures into a sentence the
//! player can read) is pure and tested natively.

use serde::de::DeserializeOwned;
use serde::{Deserialize, Deserializer};
use swarm_core::game::ParameterValue;
use swarm_core::trial_protocol::{paths, ErrorBody, Receipt, StartRequest, Started, StatusView, Submission};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_futures::JsFuture;
use web_sys::{AbortSignal, Request, RequestCredentials, RequestInit, Response};

/// The message of the API's own error answer (`{"error": …}`), if the body is one.
pub fn server_error(body: &str) -> Option<String> {
    serde_json::from_str::<ErrorBody>(body).ok().map(|b| b.error)
}

/// The sentence to show for a failed request: the server's `{"error": …}` text when there is
/// one, else the status with the start of the body (an HTML error page is not shown).
pub fn error_text(status: u16, body: &str) -> String {
    if let Some(error) = server_error(body) {
        return error;
    }
    let body = body.trim();
    if body.is_empty() || body.starts_with('<') {
        format!("the server answered HTTP {status}")
    } else {
        let short: String = body.chars().take(200).collect();
        format!("the server answered HTTP {status}: {short}")
    }
}

/// Why an answer's body is not the message it should be.
fn not_understood(e: impl std::fmt::Display) -> String {
    format!("the server's answer was not understood ({e})")
}

fn parse_success<T: DeserializeOwned>(status: u16, body: &str) -> Result<T, String> {
    if !(200..300).contains(&status) {
        return Err(error_text(status, body));
    }
    serde_json::from_str(body).map_err(not_understood)
}

pub fn parse_start(status: u16, body: &str) -> Result<Started, String> {
    parse_success(status, body)
}

pub fn parse_receipt(status: u16, body: &str) -> Result<Receipt, String> {
    parse_success(status, body)
}

/// The answer to `GET /api/trials/{id}/status`.
pub fn parse_status(status: u16, body: &str) -> Result<StatusView, String> {
    parse_success(status, body)
}

/// An automatic controller's trial: the controller's preset and the world the viewer chose
/// (the server stores it as `source = 'ai'`, apart from the human trials).
pub fn ai_start_body(game: &str, controller: &str, variant: &str, parameter: &ParameterValue, seed: u64) -> String {
    let body = StartRequest {
        game: game.to_owned(),
        controller: Some(controller.to_owned()),
        variant: Some(variant.to_owned()),
        parameter: Some(parameter.clone()),
        seed: Some(seed),
    };
    serde_json::to_string(&body).expect("a struct of strings and numbers serialises")
}

/// The body of `POST /api/trials`.
pub fn submit_body(submission: &Submission) -> String {
    serde_json::to_string(submission).expect("a trial record serialises")
}

/// Readable text of a JS exception or rejection value.
pub fn js_error_text(e: &JsValue) -> String {
    if let Some(err) = e.dyn_ref::<js_sys::Error>() {
        String::from(err.message())
    } else if let Some(s) = e.as_string() {
        s
    } else {
        format!("{e:?}")
    }
}

/// An HTTP answer: the status, the body and the `Retry-After` header if any.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Reply {
    pub status: u16,
    pub body: String,
    pub retry_after: Option<String>,
}

/// How long a submission waits for its answer before it counts as unanswered (the server
/// answers 408 after its own 30 s deadline, so this is for a connection that hangs).
pub const SUBMIT_TIMEOUT_MS: f64 = 40_000.0;

/// POSTs a JSON body to a same-origin URL; returns the status and the body text. `Err` only
/// when there is no answer at all (offline, server down, blocked).
async fn post_json(url: &str, body: &str) -> Result<(u16, String), String> {
    fetch_text("POST", url, Some(body), "application/json", None)
        .await
        .map(|r| (r.status, r.body))
}

/// Resolves after `ms` milliseconds (a timer of the page's; `Err` where there is no window).
pub async fn sleep_ms(ms: i32) -> Result<(), String> {
    let window = web_sys::window().ok_or("no window")?;
    let promise = js_sys::Promise::new(&mut |resolve, _reject| {
        if let Err(e) = window.set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, ms) {
            web_sys::console::error_2(&"SwarmControl: cannot set a timer:".into(), &e);
        }
    });
    JsFuture::from(promise).await.map(|_| ()).map_err(|e| js_error_text(&e))
}

/// GETs a same-origin URL (an HTML fragment of the server's); the status and the body.
pub async fn get_text(url: &str, accept: &str) -> Result<(u16, String), String> {
    fetch_text("GET", url, None, accept, None)
        .await
        .map(|r| (r.status, r.body))
}

/// POSTs a submission body (see [`submit_body`]) to `POST /api/trials`, giving up after
/// [`SUBMIT_TIMEOUT_MS`]. `Err` when there was no answer.
pub async fn post_submission(body: &str) -> Result<Reply, String> {
    fetch_text(
        "POST",
        paths::SUBMIT,
        Some(body),
        "application/json",
        Some(SUBMIT_TIMEOUT_MS),
    )
    .await
}

/// The most a `keepalive` request may carry: browsers allow 64 KiB in flight per page for
/// requests that outlive it (fetch's keepalive quota, the same as `sendBeacon`'s).
pub const KEEPALIVE_MAX_BYTES: usize = 64 * 1024;

/// Sends a submission that must outlive the page (it is being closed or left): a `fetch`
/// with `keepalive`, fired and not awaited, so the browser delivers it after the page is
/// gone. Returns whether it was sent; a body over [`KEEPALIVE_MAX_BYTES`] is not (the
/// outbox keeps it for the next visit). `sendBeacon` would do too, but sends no JSON
/// content type without a Blob, and this is the same request as every other submission.
pub fn post_submission_keepalive(body: &str) -> bool {
    if body.len() > KEEPALIVE_MAX_BYTES {
        return false;
    }
    let Some(window) = web_sys::window() else {
        return false;
    };
    let init = RequestInit::new();
    init.set_method("POST");
    init.set_credentials(RequestCredentials::SameOrigin);
    init.set_body(&JsValue::from_str(body));
    // web-sys has no setter for `keepalive` in this version: set it as the field it is.
    if js_sys::Reflect::set(&init, &"keepalive".into(), &JsValue::TRUE).is_err() {
        return false;
    }
    let Ok(request) = Request::new_with_str_and_init(paths::SUBMIT, &init) else {
        return false;
    };
    if request.headers().set("Content-Type", "application/json").is_err() {
        return false;
    }
    // A failure is no error of the page's: the outbox still holds the trial.
    let ignore = wasm_bindgen::closure::Closure::<dyn FnMut(JsValue)>::new(|_| {});
    let _ = window.fetch_with_request(&request).catch(&ignore);
    ignore.forget(); // once per page, as it goes
    true
}

/// `AbortSignal.timeout(ms)` where the browser has it (older ones wait as long as fetch does).
fn timeout_signal(ms: f64) -> Option<AbortSignal> {
    let class = js_sys::Reflect::get(&js_sys::global(), &"AbortSignal".into()).ok()?;
    let timeout: js_sys::Function = js_sys::Reflect::get(&class, &"timeout".into()).ok()?.dyn_into().ok()?;
    timeout.call1(&class, &ms.into()).ok()?.dyn_into().ok()
}

async fn fetch_text(
    method: &str,
    url: &str,
    json_body: Option<&str>,
    accept: &str,
    timeout_ms: Option<f64>,
) -> Result<Reply, String> {
    let window = web_sys::window().ok_or("there is no browser window")?;
    let init = RequestInit::new();
    init.set_method(method);
    // The trial is bound to the session cookie; same-origin is fetch's default, made explicit.
    init.set_credentials(RequestCredentials::SameOrigin);
    if let Some(body) = json_body {
        init.set_body(&JsValue::from_str(body));
    }
    if let Some(signal) = timeout_ms.and_then(timeout_signal) {
        init.set_signal(Some(&signal));
    }
    let request = Request::new_with_str_and_init(url, &init).map_err(|e| js_error_text(&e))?;
    let headers = request.headers();
    if json_body.is_some() {
        headers
            .set("Content-Type", "application/json")
            .map_err(|e| js_error_text(&e))?;
    }
    headers.set("Accept", accept).map_err(|e| js_error_text(&e))?;

    let unreachable = |e: JsValue| format!("could not reach the server ({})", js_error_text(&e));
    let response: Response = JsFuture::from(window.fetch_with_request(&request))
        .await
        .map_err(unreachable)?
        .dyn_into()
        .map_err(|_| "fetch did not return a Response".to_owned())?;
    let text_promise = response.text().map_err(|e| js_error_text(&e))?;
    let text = JsFuture::from(text_promise)
        .await
        .map_err(unreachable)?
        .as_string()
        .unwrap_or_default();
    Ok(Reply {
        status: response.status(),
        body: text,
        retry_after: response.headers().get("Retry-After").ok().flatten(),
    })
}

/// The play page's answer to its trial request, which `static/js/trial-start.js` sends
/// while the module downloads and reads once: `{status, body}` (the body as the JSON it
/// parsed, or its text where it is none), or `{error}` where there was no answer.
pub enum PageStart<J> {
    Answer { status: u16, body: Body<J> },
    Unreachable(String),
}

/// An answer's body as the script read it.
pub enum Body<J> {
    /// Its JSON, deserialized from `J`: the browser's object as the script parsed it (a
    /// serde-wasm-bindgen deserializer), or in the tests serde_json's value.
    Json(J),
    /// Its text: no JSON (a proxy's HTML page), or a JSON string.
    Text(String),
}

/// The trial of the page's request (see [`PageStart`]), or the sentence why not: what
/// [`parse_start`] says of the same answer as text.
pub fn parse_page_start<'de, J: Deserializer<'de>>(answer: PageStart<J>) -> Result<Started, String> {
    let (status, body) = match answer {
        PageStart::Answer { status, body } => (status, body),
        PageStart::Unreachable(error) => return Err(format!("could not reach the server ({error})")),
    };
    let success = (200..300).contains(&status);
    match body {
        Body::Json(json) if success => Started::deserialize(json).map_err(not_understood),
        Body::Text(_) if success => Err(not_understood("it is not JSON")),
        Body::Json(json) => Err(ErrorBody::deserialize(json)
            .map(|b| b.error)
            .unwrap_or_else(|_| error_text(status, ""))),
        Body::Text(text) => Err(error_text(status, &text)),
    }
}

/// Awaits the play page's trial request (the promise `trial-start.js` made) and takes its
/// answer over as the object the script parsed: read from it, not parsed again.
pub async fn started_trial(request: js_sys::Promise) -> Result<Started, String> {
    let answer = JsFuture::from(request).await.map_err(|e| js_error_text(&e))?;
    let field = |name: &str| js_sys::Reflect::get(&answer, &name.into()).unwrap_or(JsValue::UNDEFINED);
    let answer = if let Some(error) = field("error").as_string() {
        PageStart::Unreachable(error)
    } else {
        let status = field("status")
            .as_f64()
            .filter(|s| (0.0..=999.0).contains(s))
            .ok_or("the page's trial request gave no answer the game understands (no status)")?;
        let body = field("body");
        let body = match body.as_string() {
            Some(text) => Body::Text(text),
            None => Body::Json(serde_wasm_bindgen::Deserializer::from(body)),
        };
        PageStart::Answer {
            status: status as u16,
            body,
        }
    };
    parse_page_start(answer)
}

/// Registers an automatic controller's trial with the world it ran (see [`ai_start_body`]).
pub async fn start_ai_trial(body: &str) -> Result<Started, String> {
    let (status, body) = post_json(paths::START, body).await?;
    parse_start(status, &body)
}

/// Where the verification of the asking participant's trial `trial_id` is.
pub async fn trial_status(trial_id: &str) -> Result<StatusView, String> {
    let (status, body) = get_text(&paths::status(trial_id), "application/json").await?;
    parse_status(status, &body)
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarm_core::input::{InputLog, InputRun, Keys};
    use swarm_core::record::{Outcome, TrialRecord};
    use swarm_core::trial_protocol::{FrameReport, TrialStatus};

    #[test]
    fn parses_the_start_answer() {
        let body = r#"{"trial_id":"0b9c5f3e-6d0e-4c3a-9a53-0c6c6c1d2e3f","game":"varying-number","variant":"constant-total-force","parameter":137,"seed":9007199254740991}"#;
        let start = parse_start(201, body).unwrap();
        assert_eq!(start.game, "varying-number");
        assert_eq!(start.variant.as_deref(), Some("constant-total-force"));
        assert_eq!(start.parameter, ParameterValue::Integer(137));
        assert_eq!(start.seed, (1u64 << 53) - 1);
    }

    #[test]
    fn start_answer_may_omit_the_variant_and_carry_extra_fields() {
        let body = r#"{"trial_id":"x","game":"varying-number","parameter":3,"seed":1,"issued_at":"now"}"#;
        assert_eq!(parse_start(201, body).unwrap().variant, None);
    }

    #[test]
    fn errors_show_the_servers_message() {
        assert_eq!(
            parse_start(400, r#"{"error":"unknown game \"chess\""}"#).unwrap_err(),
            r#"unknown game "chess""#
        );
        assert_eq!(
            error_text(502, "<html>Bad gateway</html>"),
            "the server answered HTTP 502"
        );
        assert_eq!(error_text(500, "oops"), "the server answered HTTP 500: oops");
        assert_eq!(error_text(503, ""), "the server answered HTTP 503");
        assert!(parse_start(201, "{}")
            .unwrap_err()
            .starts_with("the server's answer was not understood"));
    }

    /// What `requestTrial` resolves to, from the JSON of the object it hands over: a body
    /// that is a string is its text.
    fn page_answer(json: &str) -> Result<Started, String> {
        let answer: serde_json::Value = serde_json::from_str(json).unwrap();
        let answer = match (answer.get("error"), answer.get("status"), answer.get("body")) {
            (Some(error), _, _) => PageStart::Unreachable(error.as_str().unwrap().to_owned()),
            (None, Some(status), Some(body)) => PageStart::Answer {
                status: status.as_u64().unwrap() as u16,
                body: match body {
                    serde_json::Value::String(text) => Body::Text(text.clone()),
                    json => Body::Json(json.clone()),
                },
            },
            _ => panic!("no answer: {json}"),
        };
        parse_page_start(answer)
    }

    #[test]
    fn the_pages_trial_request_is_read_as_the_start_answer_or_the_reason_there_was_none() {
        let ok = r#"{"status":201,"body":{"trial_id":"x","game":"foraging","parameter":"global","seed":4}}"#;
        let start = page_answer(ok).unwrap();
        assert_eq!((start.game.as_str(), start.seed), ("foraging", 4));
        assert_eq!(start.parameter, ParameterValue::Choice("global".into()));
        assert_eq!(
            page_answer(r#"{"status":403,"body":{"error":"accept the consent first"}}"#).unwrap_err(),
            "accept the consent first"
        );
        assert_eq!(
            page_answer(r#"{"error":"Failed to fetch"}"#).unwrap_err(),
            "could not reach the server (Failed to fetch)"
        );
    }

    #[test]
    fn the_pages_trial_request_words_failures_as_the_answer_as_text_would_be() {
        // A body that was not JSON comes as its text.
        for (status, text) in [(502, "<html>Bad gateway</html>"), (500, "oops"), (503, "")] {
            let json = serde_json::json!({ "status": status, "body": text }).to_string();
            assert_eq!(page_answer(&json).unwrap_err(), error_text(status, text));
        }
        assert_eq!(
            page_answer(r#"{"status":500,"body":{"oops":1}}"#).unwrap_err(),
            "the server answered HTTP 500",
            "JSON that is not the API's error"
        );
        // A success that is no trial.
        for body in ["{}", r#""<html>Sign in</html>""#, "null", "[1]"] {
            let json = format!(r#"{{"status":201,"body":{body}}}"#);
            assert!(
                page_answer(&json)
                    .unwrap_err()
                    .starts_with("the server's answer was not understood"),
                "{body}"
            );
        }
    }

    #[test]
    fn request_bodies_have_the_documented_shape() {
        assert_eq!(
            ai_start_body("journal-maze", "vi-pf-or", "hexagon", &ParameterValue::Integer(5), 3),
            r#"{"game":"journal-maze","controller":"vi-pf-or","variant":"hexagon","parameter":5,"seed":3}"#
        );
        let record = TrialRecord {
            game: "varying-number".into(),
            variant: Some("constant-total-force".into()),
            parameter: ParameterValue::Integer(137),
            seed: 5,
            input: InputLog::from_runs(vec![InputRun::keys(3, Keys::UP)]),
            outcome: Outcome::Won,
            completion_ticks: 3,
            end_reason: None,
        };
        let record_json = r#"{"game":"varying-number","variant":"constant-total-force","parameter":137,"seed":5,"input":[{"n":3,"k":4}],"outcome":"won","completion_ticks":3}"#;
        let mut submission = Submission {
            trial_id: "t-1".into(),
            record,
            diagnostics: None,
        };
        assert_eq!(
            submit_body(&submission),
            format!(r#"{{"trial_id":"t-1","record":{record_json}}}"#)
        );
        submission.diagnostics = Some(FrameReport {
            ticks_per_second: Some(59.5),
            frames_per_second: Some(30.0),
        });
        assert_eq!(
            submit_body(&submission),
            format!(
                r#"{{"trial_id":"t-1","record":{record_json},"diagnostics":{{"ticks_per_second":59.5,"frames_per_second":30.0}}}}"#
            )
        );
        let receipt = parse_receipt(201, r#"{"id":"abc","status":"pending"}"#).unwrap();
        assert_eq!(
            receipt,
            Receipt {
                id: "abc".into(),
                status: TrialStatus::Pending
            }
        );
    }

    #[test]
    fn a_trials_status_is_read_from_its_json() {
        let view = parse_status(200, r#"{"id":"abc","status":"pending"}"#).unwrap();
        assert_eq!(view.status, TrialStatus::Pending);
        let rejected = parse_status(
            200,
            r#"{"id":"abc","status":"rejected","rejection_reason":"the replay ended at tick 90"}"#,
        )
        .unwrap();
        assert_eq!(rejected.status, TrialStatus::Rejected);
        assert_eq!(
            parse_status(404, r#"{"error":"no such trial"}"#).unwrap_err(),
            "no such trial"
        );
        assert!(parse_status(200, r#"{"id":"abc","status":"unverified"}"#).is_err());
    }
}
