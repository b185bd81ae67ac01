//! Crowdsourcing: a participant sent by Prolific or MTurk arrives with the service's ids in
//! the study link; they are checked, held in a cookie until consent, then stored with the
//! participant, tied to every trial
//! started afterwards, downloaded only with the researcher key (never on a public page or
//! download), and the end screen gives the configured completion code and link once the
//! study's trials are played (trials left while running earn none). Each study link has its
//! own trials and progress. Bad ids are refused with a page saying why, and nothing is
//! stored; without a recruitment or a configured completion the end screen shows none; link
//! values and configured text are escaped; settings that cannot be right stop the server.
//! A study link naming another recruiter participant than the browser's is a new
//! participant (with consent of its own); downloads with the ids are never cached.
//! Runs on SQLite and, with SWARM_TEST_POSTGRES_URL, on PostgreSQL.

mod common;

use common::{csv_rows, end_screen, Browser, Server};
use reqwest::header::{AUTHORIZATION, LOCATION};
use reqwest::StatusCode;
use serde_json::{json, Value};

const KEY: &str = "researcher-key-for-tests-0123456789";
const PID: &str = "5f1e2d3c4b5a69788796a5b4";
const STUDY: &str = "60aabbccddeeff0011223344";
const SESSION: &str = "6123456789abcdef01234567";
const CODE: &str = "C1A2B3C4";
const PROLIFIC_URL: &str = "https://app.prolific.com/submissions/complete?cc={code}";

fn prolific_link(game: &str) -> String {
    format!("/play/{game}?PROLIFIC_PID={PID}&STUDY_ID={STUDY}&SESSION_ID={SESSION}")
}

fn study_server(trials: &str) -> Server {
    Server::start_with_args(&[
        "--completion-code",
        CODE,
        "--completion-url",
        PROLIFIC_URL,
        "--completion-trials",
        trials,
        "--researcher-key",
        KEY,
    ])
}

/// Starts and submits an honest abandoned "Robot positioning" trial (half a second of the
/// left key, then the idle pause: verification accepts it); its id.
async fn play_trial(browser: &Browser, server: &Server) -> String {
    let a = browser
        .post_json(server, "/api/trials/start", &json!({ "game": "robot-positioning" }))
        .await;
    let id = a["trial_id"].as_str().expect("an assignment").to_owned();
    let record = common::abandoned_record(&a, vec![swarm_core::input::InputRun::keys(30, 1)]);
    let response = browser
        .http
        .post(server.url("/api/trials"))
        .json(&json!({ "trial_id": id, "record": record }))
        .send()
        .await
        .unwrap();
    assert_eq!(
        response.status(),
        StatusCode::CREATED,
        "{}",
        response.text().await.unwrap()
    );
    // A trial counts toward the study once verified (an honest abandoned one always is).
    assert_eq!(browser.await_verdict(server, &id).await["status"], "verified");
    id
}

type RecruitmentRow = (String, String, String, String, String);

/// Every stored recruitment: participant, service, id, study, session.
async fn recruitments(server: &Server) -> Vec<RecruitmentRow> {
    let pool = server.db().await;
    let rows = sqlx::query_as(
        "SELECT participant_id, service, external_id, study_id, session_id FROM recruitments \
         ORDER BY first_seen_at, id",
    )
    .fetch_all(&pool)
    .await
    .unwrap();
    pool.close().await;
    rows
}

/// The recruitment's external id and study of a trial, from its assignment.
async fn trial_recruitment(server: &Server, trial_id: &str) -> Option<(String, String)> {
    let pool = server.db().await;
    let row: Option<(String, String)> = sqlx::query_as(
        "SELECT r.external_id, r.study_id FROM trial_assignments a JOIN recruitments r ON r.id = a.recruitment_id \
         WHERE a.trial_id = $1",
    )
    .bind(trial_id)
    .fetch_optional(&pool)
    .await
    .unwrap();
    pool.close().await;
    row
}

async fn download(browser: &Browser, server: &Server, path: &str, key: Option<&str>) -> (StatusCode, String) {
    let mut request = browser.http.get(server.url(path));
    if let Some(key) = key {
        request = request.header(AUTHORIZATION, format!("Bearer {key}"));
    }
    let response = request.send().await.unwrap();
    (response.status(), response.text().await.unwrap())
}

#[tokio::test]
async fn a_prolific_participant_is_attributed_and_gets_the_code_after_the_studys_trials() {
    let server = study_server("2");
    let browser = Browser::new(&server);

    // The study link, before consent: only held in a cookie, then through the consent page.
    let first = browser
        .http
        .get(server.url(&prolific_link("robot-positioning")))
        .send()
        .await
        .unwrap();
    assert_eq!(first.status(), StatusCode::SEE_OTHER);
    let consent_path = first.headers()[LOCATION].to_str().unwrap().to_owned();
    assert!(common::set_cookie(&first, "referral").is_some(), "held until consent");
    assert_eq!(recruitments(&server).await, [], "nothing stored before consent");
    let participant = browser.cookie("participant").unwrap();
    let (status, consent) = browser.get(&server, &consent_path).await;
    assert_eq!(status, StatusCode::OK);
    assert!(consent.contains("Recruited through Prolific"), "{consent}");
    // The link itself comes back in the form's `next`, but nothing stored is shown: the
    // page is anyone's who holds the cookie.
    let (_, consent) = browser.get(&server, "/consent").await;
    assert!(consent.contains("Recruited through Prolific"), "{consent}");
    assert!(!consent.contains(PID), "{consent}");
    accept_consent(&browser, &server).await;
    assert_eq!(
        recruitments(&server).await,
        [(
            participant.clone(),
            "prolific".to_owned(),
            PID.to_owned(),
            STUDY.to_owned(),
            SESSION.to_owned()
        )],
        "stored on consent, on {}",
        common::store_name()
    );
    let (status, play) = browser.get(&server, &prolific_link("robot-positioning")).await;
    assert_eq!(status, StatusCode::OK, "{play}");
    assert_eq!(
        recruitments(&server).await.len(),
        1,
        "the same link again is the same recruitment"
    );

    // Trial 1 of 2: progress, no code yet.
    let one = play_trial(&browser, &server).await;
    assert_eq!(
        trial_recruitment(&server, &one).await,
        Some((PID.to_owned(), STUDY.to_owned()))
    );
    let end = end_screen(&browser, &server, &one).await;
    assert!(
        end.contains("Study progress: 1 of 2 games played. Play 1 more"),
        "{end}"
    );
    assert!(!end.contains(CODE), "{end}");

    // Trial 2 of 2 (another game counts too): the code and the way back to Prolific.
    let a = browser
        .post_json(&server, "/api/trials/start", &json!({ "game": "varying-noise" }))
        .await;
    let record = common::abandoned_record(&a, vec![swarm_core::input::InputRun::keys(20, 2)]);
    let two = a["trial_id"].as_str().unwrap().to_owned();
    let submitted = browser
        .post_json(&server, "/api/trials", &json!({ "trial_id": two, "record": record }))
        .await;
    assert_eq!(submitted["status"], "pending", "{submitted}");
    assert_eq!(browser.await_verdict(&server, &two).await["status"], "verified");
    let end = end_screen(&browser, &server, &two).await;
    assert!(end.contains("You have completed the study"), "{end}");
    assert!(
        end.contains(&format!("<strong class=\"completion-code\">{CODE}</strong>")),
        "{end}"
    );
    assert!(
        end.contains(&format!(
            "href=\"https://app.prolific.com/submissions/complete?cc={CODE}\">Return to Prolific"
        )),
        "{end}"
    );
    assert!(!end.contains(PID), "{end}");
    // The first trial's end screen, seen again, now shows it too.
    assert!(end_screen(&browser, &server, &one).await.contains(CODE));

    // The public download: the service, never the ids.
    let (status, public) = download(&browser, &server, "/results/trials.csv?status=all", None).await;
    assert_eq!(status, StatusCode::OK);
    let rows = csv_rows(&public);
    assert_eq!(rows.len(), 2, "{public}");
    for row in &rows {
        assert_eq!(row["recruiter"], "prolific");
        assert_eq!(row["recruiter_participant"], "");
        assert_eq!(row["recruiter_study"], "");
        assert_eq!(row["recruiter_session"], "");
    }
    for secret in [PID, STUDY, SESSION] {
        assert!(!public.contains(secret), "{secret} in the public download:\n{public}");
    }

    // The researcher's download: every trial of the participant attributable.
    for path in [
        "/results/trials.csv?status=all",
        "/results/robot-positioning/trials.csv?status=all",
    ] {
        let (status, body) = download(&browser, &server, path, Some(KEY)).await;
        assert_eq!(status, StatusCode::OK, "{path}: {body}");
        let rows = csv_rows(&body);
        assert!(!rows.is_empty(), "{path}");
        for row in &rows {
            assert_eq!(row["participant"], common::published_participant("live", &participant));
            assert_eq!(row["recruiter"], "prolific");
            assert_eq!(row["recruiter_participant"], format!("prolific:{PID}"));
            assert_eq!(row["recruiter_study"], format!("prolific:{STUDY}"));
            assert_eq!(row["recruiter_session"], format!("prolific:{SESSION}"));
        }
    }
    let (_, jsonl) = download(&browser, &server, "/results/trials.jsonl?status=all", Some(KEY)).await;
    let lines: Vec<Value> = jsonl.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 2);
    for line in &lines {
        assert_eq!(line["recruiter_participant"], format!("prolific:{PID}"));
    }
    let (_, jsonl) = download(&browser, &server, "/results/trials.jsonl?status=all", None).await;
    for line in jsonl.lines().map(|l| serde_json::from_str::<Value>(l).unwrap()) {
        assert_eq!(line["recruiter"], "prolific");
        assert_eq!(line["recruiter_participant"], Value::Null);
    }

    // A wrong key is refused, not answered without the ids.
    let (status, body) = download(&browser, &server, "/results/trials.csv", Some("not-the-key-0123456789")).await;
    assert_eq!(status, StatusCode::FORBIDDEN);
    assert!(body.contains("The researcher key is wrong"), "{body}");

    // Nothing public shows the ids.
    browser.await_verdict(&server, &one).await;
    browser.await_verdict(&server, &two).await;
    for path in [
        "/".to_owned(),
        "/results".to_owned(),
        "/results/robot-positioning".to_owned(),
        "/results/robot-positioning?mine=true&source=live".to_owned(),
        "/api/results/robot-positioning".to_owned(),
        format!("/api/trials/{one}"),
        "/results/columns".to_owned(),
    ] {
        let (status, body) = browser.get(&server, &path).await;
        assert_eq!(status, StatusCode::OK, "{path}");
        for secret in [PID, STUDY, SESSION] {
            assert!(!body.contains(secret), "{path} shows {secret}");
        }
    }
}

/// Starts a "Robot positioning" trial and submits it as left after half a second of the left
/// key (the page went away while it ran); verified, as the browser's word; its id.
async fn leave_trial(browser: &Browser, server: &Server) -> String {
    let a = browser
        .post_json(server, "/api/trials/start", &json!({ "game": "robot-positioning" }))
        .await;
    let id = a["trial_id"].as_str().expect("an assignment").to_owned();
    let record = common::left_record(&a, vec![swarm_core::input::InputRun::keys(30, 1)]);
    let submitted = browser
        .post_json(server, "/api/trials", &json!({ "trial_id": id, "record": record }))
        .await;
    assert_eq!(submitted["status"], "pending", "{submitted}");
    let verdict = browser.await_verdict(server, &id).await;
    assert_eq!(
        (verdict["status"].clone(), verdict["end_reason"].clone()),
        (json!("verified"), json!("left")),
        "{verdict}"
    );
    id
}

#[tokio::test]
async fn trials_left_while_running_earn_no_completion_code() {
    let server = study_server("2");
    let browser = Browser::consented(&server).await;
    let (status, _) = browser.get(&server, &prolific_link("robot-positioning")).await;
    assert_eq!(status, StatusCode::OK);
    // Starting and leaving, again and again: each trial is stored and verified, none counts.
    for _ in 0..4 {
        let id = leave_trial(&browser, &server).await;
        let end = end_screen(&browser, &server, &id).await;
        assert!(
            end.contains("Study progress: 0 of 2 games played. Play 2 more"),
            "{end}"
        );
        assert!(!end.contains(CODE), "{end}");
    }
    // Two trials played until they end (the idle pause): the code.
    play_trial(&browser, &server).await;
    let last = play_trial(&browser, &server).await;
    let end = end_screen(&browser, &server, &last).await;
    assert!(end.contains("You have completed the study"), "{end}");
    assert!(end.contains(CODE), "{end}");
}

#[tokio::test]
async fn each_study_link_has_its_own_trials_and_progress() {
    let server = study_server("2");
    let browser = Browser::consented(&server).await;
    let (status, _) = browser
        .get(&server, "/?workerId=A1B2C3D4E5F6G7&hitId=HIT1&assignmentId=ASSIGN1")
        .await;
    assert_eq!(status, StatusCode::OK);
    let first = play_trial(&browser, &server).await;
    assert_eq!(
        trial_recruitment(&server, &first).await,
        Some(("A1B2C3D4E5F6G7".to_owned(), "HIT1".to_owned()))
    );
    assert!(end_screen(&browser, &server, &first)
        .await
        .contains("1 of 2 games played"));

    // The same worker in another HIT from the same browser: a recruitment of its own, and
    // the count starts again.
    let (status, _) = browser
        .get(
            &server,
            "/play/robot-positioning?workerId=A1B2C3D4E5F6G7&hitId=HIT2&assignmentId=ASSIGN2",
        )
        .await;
    assert_eq!(status, StatusCode::OK);
    let second = play_trial(&browser, &server).await;
    assert_eq!(
        trial_recruitment(&server, &second).await,
        Some(("A1B2C3D4E5F6G7".to_owned(), "HIT2".to_owned()))
    );
    let end = end_screen(&browser, &server, &second).await;
    assert!(end.contains("1 of 2 games played"), "{end}");
    assert!(!end.contains(CODE), "{end}");
    let third = play_trial(&browser, &server).await;
    let end = end_screen(&browser, &server, &third).await;
    assert!(end.contains("Your completion code for Mechanical Turk"), "{end}");
    assert_eq!(recruitments(&server).await.len(), 2);

    let (_, body) = download(&browser, &server, "/results/trials.csv?status=all", Some(KEY)).await;
    // By trial (rows of one millisecond may come in either order).
    let sessions: std::collections::HashMap<String, String> = csv_rows(&body)
        .into_iter()
        .map(|r| (r["trial_id"].clone(), r["recruiter_session"].clone()))
        .collect();
    assert_eq!(sessions.len(), 3);
    assert_eq!(sessions[&first], "mturk:ASSIGN1");
    assert_eq!(sessions[&second], "mturk:ASSIGN2");
    assert_eq!(sessions[&third], "mturk:ASSIGN2");

    // The automatic controller's trials belong to no study.
    let ai = browser
        .post_json(
            &server,
            "/api/trials/start",
            &json!({ "game": "varying-number", "controller": "vi-pf-or" }),
        )
        .await;
    let ai_id = ai["trial_id"].as_str().unwrap();
    assert_eq!(trial_recruitment(&server, ai_id).await, None);
}

/// Accepts the consent form as the browser's current participant.
async fn accept_consent(browser: &Browser, server: &Server) {
    browser.accept_consent(server).await;
}

/// The participant who started a trial.
async fn trial_participant(server: &Server, trial_id: &str) -> String {
    let pool = server.db().await;
    let (participant,): (String,) = sqlx::query_as("SELECT participant_id FROM trial_assignments WHERE trial_id = $1")
        .bind(trial_id)
        .fetch_one(&pool)
        .await
        .unwrap();
    pool.close().await;
    participant
}

#[tokio::test]
async fn another_recruiter_participant_at_the_same_browser_is_a_new_participant() {
    const OTHER: &str = "6a0b1c2d3e4f5a6b7c8d9e0f";
    let server = study_server("1");
    let browser = Browser::consented(&server).await;
    let (status, _) = browser
        .get(&server, &format!("/?PROLIFIC_PID={PID}&STUDY_ID={STUDY}"))
        .await;
    assert_eq!(status, StatusCode::OK);
    let first_participant = browser.cookie("participant").unwrap();
    let first = play_trial(&browser, &server).await;

    // The same person in another session of the study: the same participant.
    let (status, _) = browser
        .get(
            &server,
            &format!("/?PROLIFIC_PID={PID}&STUDY_ID={STUDY}&SESSION_ID={SESSION}"),
        )
        .await;
    assert_eq!(status, StatusCode::OK);
    assert_eq!(browser.cookie("participant").unwrap(), first_participant);
    assert!(browser.cookie("consent").is_some());

    // Another Prolific participant at this browser: a participant of their own, who has
    // not consented yet, and whose trials are theirs alone.
    let arrived = browser
        .http
        .get(server.url(&format!("/?PROLIFIC_PID={OTHER}&STUDY_ID={STUDY}")))
        .send()
        .await
        .unwrap();
    assert_eq!(arrived.status(), StatusCode::OK);
    let cleared = common::set_cookie(&arrived, "consent").expect("the consent cookie is cleared");
    assert!(cleared.contains("Max-Age=0"), "{cleared}");
    let second_participant = browser.cookie("participant").unwrap();
    assert_ne!(second_participant, first_participant);
    assert_eq!(browser.cookie("consent"), None);
    let (status, _) = browser.get(&server, "/play/robot-positioning").await;
    assert_eq!(status, StatusCode::SEE_OTHER, "to the consent page");
    accept_consent(&browser, &server).await;
    let second = play_trial(&browser, &server).await;
    assert_eq!(trial_participant(&server, &second).await, second_participant);
    assert_eq!(
        trial_recruitment(&server, &second).await,
        Some((OTHER.to_owned(), STUDY.to_owned()))
    );
    assert_eq!(trial_participant(&server, &first).await, first_participant);
    assert_eq!(
        trial_recruitment(&server, &first).await,
        Some((PID.to_owned(), STUDY.to_owned()))
    );
    let owners: Vec<(String, String)> = recruitments(&server)
        .await
        .into_iter()
        .map(|(participant, _, id, _, _)| (participant, id))
        .collect();
    assert_eq!(
        owners,
        [
            (first_participant.clone(), PID.to_owned()),
            (first_participant, PID.to_owned()),
            (second_participant, OTHER.to_owned())
        ]
    );
}

#[tokio::test]
async fn downloads_with_the_recruiters_ids_are_never_cached() {
    let server = study_server("1");
    let browser = Browser::consented(&server).await;
    for path in ["/results/trials.csv", "/results/robot-positioning/trials.jsonl"] {
        let mut request = browser.http.get(server.url(path));
        let plain = request.try_clone().unwrap().send().await.unwrap();
        assert_eq!(plain.status(), StatusCode::OK);
        assert_eq!(plain.headers().get("cache-control"), None, "{path}: no ids in it");
        // Read to the end: a download holds one of the few streams until it is sent.
        plain.text().await.unwrap();
        request = request.header(AUTHORIZATION, format!("Bearer {KEY}"));
        let with_ids = request.send().await.unwrap();
        assert_eq!(with_ids.status(), StatusCode::OK);
        assert_eq!(with_ids.headers()["cache-control"], "no-store", "{path}");
        with_ids.text().await.unwrap();
    }
}

#[tokio::test]
async fn bad_ids_are_refused_with_a_page_that_says_why_and_store_nothing() {
    let server = study_server("1");
    let browser = Browser::consented(&server).await;
    let long = "a".repeat(65);
    let bad = [
        format!("PROLIFIC_PID={long}"),
        "PROLIFIC_PID=abc%3Cscript%3E".to_owned(),
        "PROLIFIC_PID=%7B%7B%25PROLIFIC_PID%25%7D%7D".to_owned(),
        "PROLIFIC_PID=".to_owned(),
        "PROLIFIC_PID=a%20b".to_owned(),
        format!("PROLIFIC_PID={PID}&STUDY_ID=x%27y"),
        format!("PROLIFIC_PID={PID}&SESSION_ID={long}"),
        "PROLIFIC_PID=a&PROLIFIC_PID=b".to_owned(),
        "PROLIFIC_PID=a&workerId=b".to_owned(),
        "workerId=W1&assignmentId=a/b".to_owned(),
    ];
    for query in &bad {
        for page in ["/", "/consent", "/play/robot-positioning"] {
            let path = format!("{page}?{query}");
            let (status, body) = browser.get(&server, &path).await;
            assert_eq!(status, StatusCode::BAD_REQUEST, "{path}: {body}");
            assert!(body.contains("<h1>Bad request</h1>"), "{path}");
            assert!(body.contains("Nothing was stored"), "{path}: {body}");
            assert!(!body.contains("<script>"), "{path}");
        }
    }
    assert!(
        recruitments(&server).await.is_empty(),
        "nothing stored on {}",
        common::store_name()
    );
    // A trial after a refused link belongs to no study, and its end shows no code.
    let id = play_trial(&browser, &server).await;
    assert_eq!(trial_recruitment(&server, &id).await, None);
    assert!(!end_screen(&browser, &server, &id).await.contains("class=\"completion"));

    // A study id without a participant id names nobody: ignored, the page served.
    let (status, _) = browser
        .get(&server, "/play/robot-positioning?STUDY_ID=x%3Cy&hitId=h")
        .await;
    assert_eq!(status, StatusCode::OK);
    assert!(recruitments(&server).await.is_empty());

    // One browser cannot grow the table without bound (another participant id would be
    // another participant: the bound is on one id's studies).
    for i in 0..20 {
        let (status, _) = browser.get(&server, &format!("/?PROLIFIC_PID=p&STUDY_ID=s{i}")).await;
        assert_eq!(status, StatusCode::OK);
    }
    let (status, body) = browser.get(&server, "/?PROLIFIC_PID=p&STUDY_ID=s20").await;
    assert_eq!(status, StatusCode::BAD_REQUEST);
    assert!(body.contains("20 different study links"), "{body}");
    let (status, _) = browser.get(&server, "/?PROLIFIC_PID=p&STUDY_ID=s3").await;
    assert_eq!(status, StatusCode::OK, "a known link is always welcome");
    assert_eq!(recruitments(&server).await.len(), 20);
}

#[tokio::test]
async fn without_a_completion_or_a_recruitment_the_end_screen_shows_none() {
    // A server with no completion configured: a recruited participant's trials are
    // attributed, their end screen has no code.
    let plain = Server::start();
    let browser = Browser::consented(&plain).await;
    let (status, _) = browser.get(&plain, &prolific_link("robot-positioning")).await;
    assert_eq!(status, StatusCode::OK);
    let id = play_trial(&browser, &plain).await;
    assert_eq!(
        trial_recruitment(&plain, &id).await,
        Some((PID.to_owned(), STUDY.to_owned()))
    );
    let end = end_screen(&browser, &plain, &id).await;
    assert!(
        !end.contains("class=\"completion") && !end.contains("Study progress"),
        "{end}"
    );
    // No researcher key on this server: a request with one is refused, saying so.
    let (status, body) = download(&browser, &plain, "/results/trials.csv", Some(KEY)).await;
    assert_eq!(status, StatusCode::FORBIDDEN);
    assert!(body.contains("no researcher key"), "{body}");

    // A completion configured: a participant who came on their own sees none of it.
    let study = study_server("1");
    let browser = Browser::consented(&study).await;
    let id = play_trial(&browser, &study).await;
    let end = end_screen(&browser, &study, &id).await;
    assert!(
        !end.contains(CODE) && !end.contains("class=\"completion") && !end.contains("Study progress"),
        "{end}"
    );
}

/// Breaks out of an attribute and of text (as tests/escaping.rs).
const PAYLOAD: &str = "\"'><script>alert(1)</script><img src=x onerror=alert(2)>";

#[tokio::test]
async fn link_values_and_configured_text_are_escaped() {
    // The completion URL is the operator's, but printable ASCII may still carry quotes and
    // angle brackets: the end screen must escape it.
    let server = Server::start_with_args(&[
        "--completion-code",
        CODE,
        "--completion-url",
        "https://example.org/done?cc={code}&x=\"'><b>",
    ]);
    let browser = Browser::consented(&server).await;
    let encoded: String = PAYLOAD.bytes().map(|b| format!("%{b:02X}")).collect();
    for name in [
        "PROLIFIC_PID",
        "STUDY_ID",
        "SESSION_ID",
        "workerId",
        "hitId",
        "assignmentId",
    ] {
        for page in ["/", "/consent", "/play/robot-positioning"] {
            // The id parameters alone; study and session ids with a good participant id.
            let path = if matches!(name, "PROLIFIC_PID" | "workerId") {
                format!("{page}?{name}={encoded}")
            } else if matches!(name, "STUDY_ID" | "SESSION_ID") {
                format!("{page}?PROLIFIC_PID={PID}&{name}={encoded}")
            } else {
                format!("{page}?workerId=W1&{name}={encoded}")
            };
            let (status, body) = browser.get(&server, &path).await;
            assert_eq!(status, StatusCode::BAD_REQUEST, "{path}");
            for markup in ["<script>alert", "<img src=x", "'><"] {
                assert!(!body.contains(markup), "{path} shows {markup:?}:\n{body}");
            }
        }
    }
    assert!(recruitments(&server).await.is_empty());

    let (status, _) = browser.get(&server, &prolific_link("robot-positioning")).await;
    assert_eq!(status, StatusCode::OK);
    let id = play_trial(&browser, &server).await;
    let end = end_screen(&browser, &server, &id).await;
    assert!(
        end.contains(&format!(
            "href=\"https://example.org/done?cc={CODE}&amp;x=&quot;&#39;&gt;&lt;b&gt;\""
        )),
        "{end}"
    );
    assert!(!end.contains("<b>"), "{end}");
}

#[tokio::test]
async fn settings_that_cannot_be_right_stop_the_server() {
    let dir = tempfile::tempdir().unwrap();
    let refused: [(&[&str], &str); 6] = [
        (&["--completion-code", "not a code"], "--completion-code"),
        (&["--completion-url", "javascript:alert(1)"], "--completion-url"),
        (
            &["--completion-url", "https://x.org/?cc={code}"],
            "no --completion-code",
        ),
        (
            &[
                "--completion-code",
                "A",
                "--completion-url",
                "https://x.org/?p={participant}",
            ],
            "only placeholder",
        ),
        (
            &["--completion-code", "A", "--completion-trials", "0"],
            "--completion-trials",
        ),
        (&["--researcher-key", "short"], "--researcher-key"),
    ];
    for (args, says) in refused {
        let database_url = common::fresh_database_url(dir.path(), "refused.db");
        let output = std::process::Command::new(env!("CARGO_BIN_EXE_swarmcontrol"))
            .args(["serve", "--addr", "127.0.0.1:0", "--database-url", &database_url])
            .args(args)
            .env("RUST_LOG", "error")
            .env_remove("SWARMCONTROL_COMPLETION_CODE")
            .env_remove("SWARMCONTROL_COMPLETION_URL")
            .env_remove("SWARMCONTROL_RESEARCHER_KEY")
            .output()
            .unwrap();
        assert!(!output.status.success(), "{args:?} started");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains(says), "{args:?}: {stderr}");
        assert!(output.stdout.is_empty(), "{args:?} printed a listening line");
    }
}
