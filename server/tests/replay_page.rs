//! The replay page (`/trials/{id}/replay`): a verified trial's is anyone's to watch, and
//! carries the trial as stored (its record, the server's final-state hash) for the browser
//! to replay; a rejected or pending trial's is its sender's alone (anyone else gets 404, as
//! for a made-up id), saying so; a withdrawn trial's is gone. Runs on SQLite and, with
//! SWARM_TEST_POSTGRES_URL, on PostgreSQL. (That the browser's replay reaches the stored
//! win with the same hash is the browser suite's, tests/e2e/lib/replay.mjs.)

mod common;

use common::{Browser, Server};
use reqwest::StatusCode;
use serde_json::{json, Value};

/// The JSON data block `id` of a page.
fn data_block(page: &str, id: &str) -> Value {
    let start = format!(r#"<script type="application/json" id="{id}">"#);
    let from = page.find(&start).unwrap_or_else(|| panic!("no {id} block: {page}")) + start.len();
    let to = from + page[from..].find("</script>").unwrap();
    serde_json::from_str(&page[from..to].replace("<\\/", "</")).unwrap()
}

#[tokio::test]
async fn a_verified_trials_replay_is_anyones_and_carries_the_stored_trial() {
    let server = Server::start();
    let player = Browser::consented(&server).await;
    let id = server.genuine_win(&player, "varying-number-n30", None).await;
    let fixture = common::won_fixture("varying-number-n30");

    for (who, browser) in [("its player", &player), ("anyone", &Browser::new(&server))] {
        let (status, page) = browser.get(&server, &format!("/trials/{id}/replay")).await;
        assert_eq!(status, StatusCode::OK, "{who}: {page}");
        assert!(page.contains(&format!(r#"data-replay="{id}""#)), "{page}");
        assert!(
            common::unhashed(&page).contains("/static/js/replay.js")
                && common::unhashed(&page).contains("/static/watch-pkg/"),
            "{page}"
        );
        let trial = data_block(&page, "replay-trial");
        assert_eq!(trial["id"], id.as_str());
        assert_eq!(trial["status"], "verified");
        assert_eq!(trial["record"]["completion_ticks"], fixture["completion_ticks"]);
        assert_eq!(trial["record"]["input"], fixture["input"], "the log as stored");
        let hash = trial["final_hash"].as_str().expect("the server's hash");
        assert!(
            hash.len() == 16 && hash.chars().all(|c| c.is_ascii_hexdigit()),
            "{hash}"
        );
        assert_eq!(
            data_block(&page, "experiment-definitions"),
            json!([]),
            "a built-in game's definition is the client's own"
        );
        assert!(!page.contains("Only you can watch"), "{who}: a verified game is public");
    }
    // Any spelling of the id; a made-up one and a non-id are absent, saying why.
    let (status, _) = player
        .get(&server, &format!("/trials/{}/replay", id.to_uppercase()))
        .await;
    assert_eq!(status, StatusCode::OK);
    let (status, page) = player
        .get(&server, "/trials/00000000-0000-4000-8000-000000000000/replay")
        .await;
    assert_eq!(status, StatusCode::NOT_FOUND);
    assert!(
        page.contains("there is no replay of trial 00000000-0000-4000-8000-000000000000"),
        "{page}"
    );
    let (status, page) = player.get(&server, "/trials/nonsense/replay").await;
    assert_eq!(status, StatusCode::NOT_FOUND);
    assert!(page.contains("is not a UUID"), "{page}");
}

#[tokio::test]
async fn a_rejected_or_pending_trials_replay_is_its_senders_alone() {
    let server = Server::start();
    let forger = Browser::consented(&server).await;
    let a = server.assign(&forger, "varying-number", &json!(30), 7).await;
    let forged = json!({
        "game": "varying-number", "parameter": 30, "seed": 7,
        "input": [{"n": 60, "k": 2}], "outcome": "won", "completion_ticks": 60,
    });
    let id = common::submit_record(&forger, &server, &a, &forged).await;
    assert_eq!(forger.await_verdict(&server, &id).await["status"], "rejected");

    let (status, page) = forger.get(&server, &format!("/trials/{id}/replay")).await;
    assert_eq!(status, StatusCode::OK, "{page}");
    assert!(
        page.contains("Only you can watch this replay: the server rejected the game"),
        "{page}"
    );
    assert_eq!(data_block(&page, "replay-trial")["status"], "rejected");
    let other = Browser::consented(&server).await;
    let (status, page) = other.get(&server, &format!("/trials/{id}/replay")).await;
    assert_eq!(status, StatusCode::NOT_FOUND, "{page}");
    assert!(page.contains(&format!("there is no replay of trial {id}")), "{page}");

    // Pending: a server that verifies nothing.
    let server = server.restart_with_args(&["--verify-workers", "0"]);
    let b = server.assign(&forger, "varying-number", &json!(30), 8).await;
    let record = common::abandoned_record(&b, vec![swarm_core::input::InputRun::keys(30, 2)]);
    let pending = common::submit_record(&forger, &server, &b, &serde_json::to_value(&record).unwrap()).await;
    let (status, page) = forger.get(&server, &format!("/trials/{pending}/replay")).await;
    assert_eq!(status, StatusCode::OK, "{page}");
    assert!(
        page.contains("Only you can watch this replay while the server has not verified"),
        "{page}"
    );
    let (status, _) = other.get(&server, &format!("/trials/{pending}/replay")).await;
    assert_eq!(status, StatusCode::NOT_FOUND);
}

#[tokio::test]
async fn a_withdrawn_trials_replay_is_gone() {
    let server = Server::start();
    let player = Browser::consented(&server).await;
    let id = server.genuine_win(&player, "varying-number-n30", None).await;
    let viewer = Browser::new(&server);
    assert_eq!(
        viewer.get(&server, &format!("/trials/{id}/replay")).await.0,
        StatusCode::OK
    );
    let withdrawn = common::withdraw(&player, &server).await;
    assert!(withdrawn.status().is_success(), "{}", withdrawn.status());
    assert_eq!(
        viewer.get(&server, &format!("/trials/{id}/replay")).await.0,
        StatusCode::NOT_FOUND
    );
}
