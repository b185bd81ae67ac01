//! The two server calls of a trial: `POST /api/trials/start` and `POST /api/trials` (the
//! latter only through [`crate::outbox`], which keeps a record until it is acknowledged).
//!
//! The fetch plumbing is thin; parsing answers (and turning failures into a sentence the
//! player can read) is pure and tested natively.

use serde::{Deserialize, Serialize};
use swarm_core::game::ParameterValue;
use swarm_core::record::TrialRecord;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_futures::JsFuture;
use web_sys::{AbortSignal, Request, RequestCredentials, RequestInit, Response};

use crate::frame_meter::FrameReport;

pub const START_URL: &str = "/api/trials/start";
pub const SUBMIT_URL: &str = "/api/trials";

/// What the server assigned to a new trial. Unknown fields are ignored so the server may
/// add some without breaking deployed clients.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct TrialStart {
    pub trial_id: String,
    pub game: String,
    /// Absent or null means the game's default variant.
    #[serde(default)]
    pub variant: Option<String>,
    pub parameter: ParameterValue,
    pub seed: u64,
}

/// An automatic controller's trial: the controller's preset and the world the viewer chose
/// (the server stores it as `source = 'ai'`, apart from the human trials).
#[derive(Serialize)]
struct AiStartBody<'a> {
    game: &'a str,
    controller: &'a str,
    variant: &'a str,
    parameter: &'a ParameterValue,
    seed: u64,
}

#[derive(Serialize)]
struct SubmitBody<'a> {
    trial_id: &'a str,
    record: &'a TrialRecord,
    /// The page's frame report, outside the replayed record (absent when none was measured).
    #[serde(skip_serializing_if = "Option::is_none")]
    diagnostics: Option<&'a FrameReport>,
}

/// The server's receipt for a submitted record.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct Submitted {
    pub id: String,
    pub status: String,
}

#[derive(Deserialize)]
struct ErrorBody {
    error: String,
}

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

fn parse_success<T: for<'de> Deserialize<'de>>(status: u16, body: &str) -> Result<T, String> {
    if !(200..300).contains(&status) {
        return Err(error_text(status, body));
    }
    serde_json::from_str(body).map_err(|e| format!("the server's answer was not understood ({e})"))
}

pub fn parse_start(status: u16, body: &str) -> Result<TrialStart, String> {
    parse_success(status, body)
}

pub fn parse_submitted(status: u16, body: &str) -> Result<Submitted, String> {
    parse_success(status, body)
}

pub fn ai_start_body(game: &str, controller: &str, variant: &str, parameter: &ParameterValue, seed: u64) -> String {
    let body = AiStartBody {
        game,
        controller,
        variant,
        parameter,
        seed,
    };
    serde_json::to_string(&body).expect("a struct of strings and numbers serialises")
}

pub fn submit_body(trial_id: &str, record: &TrialRecord, diagnostics: Option<&FrameReport>) -> String {
    let body = SubmitBody {
        trial_id,
        record,
        diagnostics,
    };
    serde_json::to_string(&body).expect("a trial record serialises")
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
        SUBMIT_URL,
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
    let Ok(request) = Request::new_with_str_and_init(SUBMIT_URL, &init) else {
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
/// while the module downloads: `{status, body}`, or `{error}` where there was no answer.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub enum PageStart {
    Answer { status: u16, body: String },
    Unreachable { error: String },
}

/// The trial of the page's request (see [`PageStart`]), or the sentence why not.
pub fn parse_page_start(answer: PageStart) -> Result<TrialStart, String> {
    match answer {
        PageStart::Answer { status, body } => parse_start(status, &body),
        PageStart::Unreachable { error } => Err(format!("could not reach the server ({error})")),
    }
}

/// Awaits the play page's trial request (the promise of `requestTrial`).
pub async fn started_trial(request: js_sys::Promise) -> Result<TrialStart, String> {
    let answer = JsFuture::from(request).await.map_err(|e| js_error_text(&e))?;
    let text = js_sys::JSON::stringify(&answer).map_err(|e| js_error_text(&e))?;
    let answer = serde_json::from_str(&String::from(text))
        .map_err(|e| format!("the page's trial request gave no answer the game understands ({e})"))?;
    parse_page_start(answer)
}

/// Registers an automatic controller's trial with the world it ran (see [`ai_start_body`]).
pub async fn start_ai_trial(body: &str) -> Result<TrialStart, String> {
    let (status, body) = post_json(START_URL, body).await?;
    parse_start(status, &body)
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarm_core::input::{InputLog, InputRun, Keys};
    use swarm_core::record::Outcome;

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

    #[test]
    fn the_pages_trial_request_is_read_as_the_start_answer_or_the_reason_there_was_none() {
        let answer = |json: &str| parse_page_start(serde_json::from_str(json).unwrap());
        let ok =
            r#"{"status":201,"body":"{\"trial_id\":\"x\",\"game\":\"foraging\",\"parameter\":\"global\",\"seed\":4}"}"#;
        assert_eq!(answer(ok).unwrap().game, "foraging");
        assert_eq!(
            answer(r#"{"status":403,"body":"{\"error\":\"accept the consent first\"}"}"#).unwrap_err(),
            "accept the consent first"
        );
        assert_eq!(
            answer(r#"{"error":"Failed to fetch"}"#).unwrap_err(),
            "could not reach the server (Failed to fetch)"
        );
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
        assert_eq!(
            submit_body("t-1", &record, None),
            format!(r#"{{"trial_id":"t-1","record":{record_json}}}"#)
        );
        let report = FrameReport {
            ticks_per_second: 59.5,
            frames_per_second: 30.0,
        };
        assert_eq!(
            submit_body("t-1", &record, Some(&report)),
            format!(
                r#"{{"trial_id":"t-1","record":{record_json},"diagnostics":{{"ticks_per_second":59.5,"frames_per_second":30.0}}}}"#
            )
        );
        let receipt = parse_submitted(201, r#"{"id":"abc","status":"unverified"}"#).unwrap();
        assert_eq!(
            receipt,
            Submitted {
                id: "abc".into(),
                status: "unverified".into()
            }
        );
    }
}
