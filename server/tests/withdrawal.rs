//! A participant's rights over their data, against the real binary: `/my-data` shows what
//! is stored about them, `/my-data.json` is their copy (input logs included), and the
//! withdrawal deletes it all, after which no API answer, download (`status=all` too),
//! results figure, end screen or star shows their trials, while the attrition table counts
//! their starts as withdrawn; a cross-site POST deletes nothing. `swarmcontrol withdraw`
//! does the same by our id or a recruiting service's. Runs on SQLite and, with
//! SWARM_TEST_POSTGRES_URL, on PostgreSQL.

mod common;

use std::process::Command;

use common::{analysed_n, fresh_seed, recruited, Browser, Server};
use reqwest::header::{CONTENT_TYPE, COOKIE};
use reqwest::StatusCode;
use serde_json::{json, Value};

const LEVEL: &str = "varying-number-n30";
const GAME: &str = "varying-number";
const KEY: &str = "researcher-key-for-tests-0123456789";

/// Rows of `table` about participant `id` (the participants table: its row).
async fn rows_of(server: &Server, table: &str, id: &str) -> i64 {
    let sql = match table {
        "participants" => "SELECT COUNT(*) FROM participants WHERE id = $1",
        "trials" => "SELECT COUNT(*) FROM trials WHERE participant_id = $1",
        "trial_assignments" => "SELECT COUNT(*) FROM trial_assignments WHERE participant_id = $1",
        "recruitments" => "SELECT COUNT(*) FROM recruitments WHERE participant_id = $1",
        other => panic!("unknown table {other}"),
    };
    let pool = server.db().await;
    let (n,): (i64,) = sqlx::query_as(sql).bind(id).fetch_one(&pool).await.unwrap();
    pool.close().await;
    n
}

async fn everything_about(server: &Server, id: &str) -> i64 {
    let mut n = 0;
    for table in ["participants", "trials", "trial_assignments", "recruitments"] {
        n += rows_of(server, table, id).await;
    }
    n
}

/// GET `path` as the holder of participant cookie `id` (a browser that kept it).
async fn get_as(server: &Server, id: &str, path: &str) -> (StatusCode, String) {
    let response = reqwest::Client::new()
        .get(server.url(path))
        .header(COOKIE, format!("participant={id}"))
        .send()
        .await
        .unwrap();
    (response.status(), response.text().await.unwrap())
}

async fn results(server: &Server) -> Value {
    Browser::new(server)
        .get_json(server, &format!("/api/results/{GAME}"))
        .await
}

/// The whole store's download of every trial, every status, with input logs.
async fn download_all(server: &Server) -> String {
    let response = reqwest::Client::new()
        .get(server.url("/results/trials.jsonl?status=all&input_logs=true"))
        .bearer_auth(KEY)
        .send()
        .await
        .unwrap();
    assert_eq!(response.status(), StatusCode::OK);
    response.text().await.unwrap()
}

async fn post_withdraw(browser: &Browser, server: &Server, body: &str, site: &str) -> reqwest::Response {
    browser
        .http
        .post(server.url("/my-data/withdraw"))
        .header(CONTENT_TYPE, "application/x-www-form-urlencoded")
        .header("sec-fetch-site", site)
        .body(body.to_owned())
        .send()
        .await
        .unwrap()
}

#[tokio::test]
async fn a_participant_sees_takes_and_withdraws_their_data() {
    let server = Server::start_with_args(&["--researcher-key", KEY]);
    let me = recruited(&server, "PIDME123").await;
    let id = me.cookie("participant").unwrap();
    let win = server.genuine_win(&me, LEVEL, Some(fresh_seed())).await;
    // A start of their own through the API: a held level, no record yet.
    let started = me.post_json(&server, "/api/trials/start", &json!({"game": GAME})).await;
    assert!(started["trial_id"].is_string(), "{started}");
    let other = Browser::consented(&server).await;
    let others_win = server.genuine_win(&other, LEVEL, Some(fresh_seed())).await;

    // What is stored, in words.
    let (status, page) = me.get(&server, "/my-data").await;
    assert_eq!(status, StatusCode::OK);
    for shown in [
        id.as_str(),
        "PIDME123",
        "study1",
        "swarm-server-tests/1.0",
        GAME,
        "verified",
        "won",
    ] {
        assert!(page.contains(shown), "/my-data lacks {shown}: {page}");
    }
    assert!(!page.contains(&others_win), "someone else's trial on /my-data");
    let (_, landing) = me.get(&server, "/").await;
    assert!(landing.contains("href=\"/my-data\""), "the footer links to /my-data");
    assert!(landing.contains("1 game won"), "the star before the withdrawal");

    // Their copy: the download's fields and the input log.
    let copy = me.get_json(&server, "/my-data.json").await;
    assert_eq!(copy["participant"]["id"], id.as_str());
    assert!(copy["participant"]["consented_at"].is_string(), "{copy}");
    assert_eq!(copy["recruitments"][0]["participant"], "PIDME123");
    let trials = copy["trials"].as_array().unwrap();
    assert_eq!(trials.len(), 1, "{copy}");
    assert_eq!(trials[0]["trial_id"], win.as_str());
    assert_eq!(trials[0]["recruiter_participant"], "prolific:PIDME123");
    assert!(!trials[0]["input_log"].as_array().unwrap().is_empty(), "the input log");
    for column in ["first_at_level", "participant_trial_index", "completion_seconds"] {
        assert!(trials[0].get(column).is_some(), "{column} in the copy");
    }

    let before = results(&server).await;
    assert_eq!(analysed_n(&before), 2);
    let assigned = before["attrition"]["total"]["assigned"].as_u64().unwrap();
    assert_eq!(before["attrition"]["total"]["withdrawn"], 0);
    assert!(download_all(&server).await.contains(&win));
    let stored = everything_about(&server, &id).await;
    assert!(stored >= 5, "participant, trial, two starts, a recruitment: {stored}");

    // Refused: from another site, and without the confirmation.
    let cross = post_withdraw(&me, &server, "confirm=yes", "cross-site").await;
    assert_eq!(cross.status(), StatusCode::FORBIDDEN);
    let unconfirmed = post_withdraw(&me, &server, "", "same-origin").await;
    assert_eq!(unconfirmed.status(), StatusCode::BAD_REQUEST);
    assert_eq!(everything_about(&server, &id).await, stored, "nothing deleted");

    // The withdrawal.
    let done = post_withdraw(&me, &server, "confirm=yes", "same-origin").await;
    assert_eq!(done.status(), StatusCode::OK);
    for cookie in ["participant", "consent"] {
        let set = common::set_cookie(&done, cookie).unwrap_or_else(|| panic!("{cookie} not cleared"));
        assert!(set.contains("Max-Age=0"), "{set}");
    }
    let said = done.text().await.unwrap();
    assert!(said.contains("1 game you played"), "{said}");
    assert!(said.contains("2 games handed out to you, and 1 level held"), "{said}");
    assert!(said.contains("1 recruiter ID<"), "{said}");
    assert_eq!(everything_about(&server, &id).await, 0, "every row about them is gone");

    // Nowhere any more, while their starts are counted as withdrawn.
    let after = results(&server).await;
    assert_eq!(analysed_n(&after), 1, "{after}");
    assert_eq!(after["attrition"]["total"]["assigned"].as_u64().unwrap(), assigned);
    assert_eq!(after["attrition"]["total"]["withdrawn"], 2, "{}", after["attrition"]);
    assert_eq!(after["attrition"]["total"]["won"], 1);
    let at_30 = after["attrition"]["levels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["withdrawn"].as_u64().unwrap())
        .sum::<u64>();
    assert_eq!(at_30, 2, "per level");
    let (_, page) = Browser::new(&server).get(&server, &format!("/results/{GAME}")).await;
    assert!(page.contains("Withdrawn"), "the attrition table's column");
    let download = download_all(&server).await;
    assert!(!download.contains(&win) && !download.contains(&id), "{download}");
    assert!(download.contains(&others_win));
    // A browser that kept the old cookie is a stranger to it all.
    assert_eq!(
        get_as(&server, &id, &format!("/api/trials/{win}")).await.0,
        StatusCode::NOT_FOUND
    );
    assert_eq!(
        get_as(&server, &id, &format!("/trials/{win}/end")).await.0,
        StatusCode::NOT_FOUND
    );
    assert!(!get_as(&server, &id, "/").await.1.contains("game won"), "no star");
    let (_, mine) = get_as(&server, &id, "/my-data.json").await;
    assert_eq!(serde_json::from_str::<Value>(&mine).unwrap()["trials"], json!([]));

    // The browser that withdrew is a fresh visitor: a new id, asked for consent again.
    let (_, consent) = me.get(&server, "/consent").await;
    assert!(!consent.contains("already agreed"), "{consent}");
    let new_id = me.cookie("participant").unwrap();
    assert_ne!(new_id, id);
}

/// `swarmcontrol withdraw` on the server's store, printing what it deleted.
fn withdraw(server: &Server, args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_swarmcontrol"))
        .args(["withdraw", "--database-url", &server.database_url])
        .args(args)
        .env("RUST_LOG", "error")
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.success(), text)
}

#[tokio::test]
async fn the_researcher_withdraws_by_our_id_or_the_recruiters() {
    let server = Server::start();
    // One Prolific participant on two browsers: two of our participants.
    let first = recruited(&server, "PIDCLI77").await;
    let second = recruited(&server, "PIDCLI77").await;
    let (a, b) = (
        first.cookie("participant").unwrap(),
        second.cookie("participant").unwrap(),
    );
    assert_ne!(a, b);
    server.genuine_win(&first, LEVEL, Some(fresh_seed())).await;
    let by_ours = Browser::consented(&server).await;
    let c = by_ours.cookie("participant").unwrap();
    server.genuine_win(&by_ours, LEVEL, Some(fresh_seed())).await;
    let stays = Browser::consented(&server).await;
    server.genuine_win(&stays, LEVEL, Some(fresh_seed())).await;
    assert_eq!(analysed_n(&results(&server).await), 3);

    let (ok, said) = withdraw(&server, &["--recruiter-participant", "PIDCLI77"]);
    assert!(ok, "{said}");
    assert!(said.contains(&format!("withdrew participant {a}")), "{said}");
    assert!(said.contains(&format!("withdrew participant {b}")), "{said}");
    assert!(said.contains("1 trials"), "{said}");
    assert!(said.contains("1 recruiter ids"), "{said}");
    assert_eq!(
        everything_about(&server, &a).await + everything_about(&server, &b).await,
        0
    );

    let (ok, said) = withdraw(&server, &["--participant", &c]);
    assert!(ok, "{said}");
    assert!(said.contains("1 participant, 1 trials"), "{said}");
    assert_eq!(everything_about(&server, &c).await, 0);

    let after = results(&server).await;
    assert_eq!(analysed_n(&after), 1, "the server's tables dropped them: {after}");
    assert_eq!(after["attrition"]["total"]["withdrawn"], 2);
    assert_eq!(after["attrition"]["total"]["won"], 1);

    let (ok, said) = withdraw(&server, &["--participant", &c]);
    assert!(!ok && said.contains("nothing was deleted"), "{said}");
    let (ok, said) = withdraw(&server, &["--recruiter-participant", "NOBODY"]);
    assert!(!ok && said.contains("nothing was deleted"), "{said}");
}
