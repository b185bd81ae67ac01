//! Which trials each view counts: every view but the sender's own reads the analysable
//! trials (verified by replay, and imported), by one rule. A forged win, a record submitted
//! for a trial the server handed out whose input log cannot win, is rejected by the replay
//! and then earns nothing: no star, no place in anyone's plot or "faster than" count,
//! nothing on the landing page, the results, their JSON or the default downloads (only with
//! `status=all`), nothing toward a completion code or the balanced assignment (three forged
//! wins at a level leave it the least played); its sender's end screen says it was rejected
//! and why. A trial awaiting its verdict (a server without verifiers) is marked hollow and
//! "being checked" for its sender, is in no one else's view, and enters them (and earns its
//! star) once the next server verifies it. The end screen shows the original site's 2013
//! players as the results page counts them. Runs on SQLite and, with
//! SWARM_TEST_POSTGRES_URL, on PostgreSQL.
//!
//! Genuine wins are the won fixtures, on levels handed out by the test-only assignment path
//! (`Server::assign`): the public API draws every level itself.

mod common;

use common::{analysed_n, end_screen, Browser, Server};
use reqwest::StatusCode;
use serde_json::{json, Value};

const CODE: &str = "FORGED1";
const PID: &str = "5f1e2d3c4b5a69788796a5b4";

/// A forged win of `game` at `parameter` on `seed` by `browser`: a record claiming a win in
/// one second that ten idle ticks cannot give. Returns its id once rejected.
async fn forge_win(server: &Server, browser: &Browser, game: &str, parameter: Value, seed: u64) -> String {
    let a = server.assign(browser, game, &parameter, seed).await;
    let record = json!({
        "game": game, "parameter": parameter, "seed": seed,
        "input": [{"n": 60, "k": 2}], "outcome": "won", "completion_ticks": 60,
    });
    let id = common::submit_record(browser, server, &a, &record).await;
    let verdict = browser.await_verdict(server, &id).await;
    assert_eq!(verdict["status"], "rejected", "{verdict}");
    id
}

/// An honest abandoned trial of `game` at `parameter` on `seed` (half a second of one key,
/// given up): verified whatever the level.
async fn abandon(server: &Server, browser: &Browser, game: &str, parameter: Value, seed: u64) -> String {
    let a = server.assign(browser, game, &parameter, seed).await;
    let record = common::abandoned_record(&a, vec![swarm_core::input::InputRun::keys(30, 2)]);
    let id = common::submit_record(browser, server, &a, &serde_json::to_value(&record).unwrap()).await;
    assert_eq!(browser.await_verdict(server, &id).await["status"], "verified");
    id
}

#[tokio::test]
async fn a_forged_win_earns_nothing_and_its_sender_is_told_why() {
    let server = Server::start_with_args(&[
        "--balanced",
        "varying-visualization",
        "--completion-code",
        CODE,
        "--completion-trials",
        "1",
    ]);
    let a = Browser::consented(&server).await;
    let b = Browser::consented(&server).await;
    let forger = Browser::consented(&server).await;
    // The forger came through a study link: their trials count toward a completion code.
    let (status, _) = forger.get(&server, &format!("/?PROLIFIC_PID={PID}")).await;
    assert_eq!(status, StatusCode::OK);

    let a_win = server.genuine_win(&a, "varying-number-n30", Some(11)).await;
    server.genuine_win(&b, "varying-number-n30", Some(12)).await;
    let forged = forge_win(&server, &forger, "varying-number", json!(30), 13).await;

    // Its sender's end screen: rejected, why, no star, no time, no code.
    let end = end_screen(&forger, &server, &forged).await;
    assert!(end.contains(r#"data-status="rejected""#), "{end}");
    assert!(end.contains("This game was not counted"), "{end}");
    assert!(end.contains("claims won"), "the reason: {end}");
    assert!(!end.contains("You finished"), "{end}");
    assert!(
        !end.contains(r#"class="this-game""#),
        "a rejected game is not plotted: {end}"
    );
    assert_eq!(end.matches("star filled").count(), 0, "{end}");
    assert!(!end.contains(CODE), "{end}");
    assert!(end.contains("Study progress: 0 of 1 game played"), "{end}");
    let view = forger.get_json(&server, &format!("/api/trials/{forged}")).await;
    assert_eq!(view["status"], "rejected");
    assert!(
        view["rejection_reason"].as_str().unwrap().contains("claims won"),
        "{view}"
    );
    // Nobody else's.
    let (status, _) = a.get(&server, &format!("/trials/{forged}/end")).await;
    assert_eq!(status, StatusCode::NOT_FOUND);
    let (status, _) = a.get(&server, &format!("/api/trials/{forged}")).await;
    assert_eq!(status, StatusCode::NOT_FOUND);

    // Another player's plot and ranking: B's win only (the forged one, far faster, would
    // make it "0 of the 2").
    let end = end_screen(&a, &server, &a_win).await;
    assert!(
        end.contains("You were faster than 0 of the 1 other finished game at number of robots 30."),
        "{end}"
    );
    assert!(
        end.contains("1 finished game played here, 0 on the original site (2013), 1 of yours"),
        "{end}"
    );

    // The landing page: no star, nothing being checked.
    let (_, landing) = forger.get(&server, "/").await;
    assert_eq!(landing.matches("star filled").count(), 0);
    assert!(!landing.contains("being checked"));
    assert_eq!(landing.matches(r#"aria-label="0 games won""#).count(), 6, "{landing}");

    // The results, their JSON and the default downloads: the two genuine wins.
    let results = a.get_json(&server, "/api/results/varying-number").await;
    assert_eq!(analysed_n(&results), 2, "{results}");
    assert_eq!(results["counts"]["completed"], 2);
    assert_eq!(results["counts"]["rejected"], 1);
    let (_, page) = a.get(&server, "/results/varying-number").await;
    assert!(page.contains("Trials: <strong>2</strong> completed"), "{page}");
    assert!(page.contains("1 rejected by it"), "{page}");
    for path in [
        "/results/varying-number/trials.csv",
        "/results/trials.jsonl",
        "/results/trials.csv?input_logs=true",
    ] {
        let (status, body) = a.get(&server, path).await;
        assert_eq!(status, StatusCode::OK, "{path}");
        assert!(!body.contains(&forged), "{path} lists the forged trial");
    }
    let (_, all) = a.get(&server, "/results/varying-number/trials.csv?status=all").await;
    assert!(
        all.contains(&forged) && all.contains("claims won"),
        "status=all lists it: {all}"
    );

    // The balanced assignment: three forged wins at mean-variance count for nothing, so with
    // one analysable trial at each other view it is the only least-played level.
    for (seed, view) in [(21, "full-state"), (22, "convex-hull"), (23, "mean")] {
        abandon(&server, &a, "varying-visualization", json!(view), seed).await;
    }
    for seed in 24..27 {
        forge_win(&server, &forger, "varying-visualization", json!("mean-variance"), seed).await;
    }
    for _ in 0..3 {
        let started = b
            .post_json(&server, "/api/trials/start", &json!({"game": "varying-visualization"}))
            .await;
        assert_eq!(started["parameter"], "mean-variance", "{started}");
    }
    // The forger's study: still no code after four rejected trials.
    let end = end_screen(&forger, &server, &forged).await;
    assert!(
        end.contains("Study progress: 0 of 1 game played") && !end.contains(CODE),
        "{end}"
    );
}

#[tokio::test]
async fn a_pending_trial_is_in_no_one_elses_view_until_verified() {
    let server = Server::start();
    let other = Browser::consented(&server).await;
    let player = Browser::consented(&server).await;
    let other_win = server.genuine_win(&other, "varying-number-n30", Some(31)).await;
    // A server that does not verify: the player's genuine win stays pending.
    let server = server.restart_with_args(&["--verify-workers", "0"]);
    let a = server.assign(&player, "varying-number", &json!(30), 32).await;
    let mut record = common::won_fixture("varying-number-n30");
    record["seed"] = json!(32);
    let pending = common::submit_record(&player, &server, &a, &record).await;

    let mine = end_screen(&player, &server, &pending).await;
    assert!(mine.contains(r#"data-status="pending""#), "{mine}");
    assert!(
        mine.contains("You finished in 51.7 seconds!") && mine.contains("Being checked"),
        "{mine}"
    );
    assert!(
        mine.contains(r#"class="mine pending""#),
        "hollow while being checked: {mine}"
    );
    assert!(
        mine.contains("faster than 0 of the 1 other finished game"),
        "ranked among the others: {mine}"
    );
    assert_eq!(mine.matches("star filled").count(), 0, "the star waits for the verdict");
    assert!(mine.contains("1 more win being checked"), "{mine}");
    let (_, landing) = player.get(&server, "/").await;
    assert!(
        landing.contains("1 more win being checked") && !landing.contains("star filled"),
        "{landing}"
    );

    let before = end_screen(&other, &server, &other_win).await;
    assert!(
        before.contains("0 finished games played here, 0 on the original site (2013), 1 of yours"),
        "the other's own only: {before}"
    );
    assert!(!before.contains("faster than"), "no other finished game yet: {before}");
    let results = other.get_json(&server, "/api/results/varying-number").await;
    assert_eq!((analysed_n(&results), &results["counts"]["pending"]), (1, &json!(1)));
    let (_, csv) = other.get(&server, "/results/varying-number/trials.csv").await;
    assert!(!csv.contains(&pending));

    // A server that verifies takes the pending trial at its start.
    let server = server.restart_with_args(&[]);
    assert_eq!(player.await_verdict(&server, &pending).await["status"], "verified");
    let after = end_screen(&other, &server, &other_win).await;
    assert!(
        after.contains("1 finished game played here, 0 on the original site (2013), 1 of yours"),
        "{after}"
    );
    assert!(after.contains("faster than 0 of the 1 other finished game"), "{after}");
    let results = other.get_json(&server, "/api/results/varying-number").await;
    assert_eq!((analysed_n(&results), &results["counts"]["pending"]), (2, &json!(0)));
    let (_, csv) = other.get(&server, "/results/varying-number/trials.csv").await;
    assert!(csv.contains(&pending));
    let mine = end_screen(&player, &server, &pending).await;
    assert!(mine.contains(r#"data-status="verified""#), "{mine}");
    assert!(
        !mine.contains("Being checked:") && !mine.contains("more win being checked"),
        "{mine}"
    );
    assert_eq!(mine.matches("star filled").count(), 1, "{mine}");
}

#[tokio::test]
async fn a_trials_status_is_shown_to_its_participant_alone() {
    // A server that does not verify: the trial stays pending.
    let server = Server::start_with_args(&["--verify-workers", "0"]);
    let player = Browser::consented(&server).await;
    let a = server
        .assign(&player, "varying-number", &json!(30), common::fresh_seed())
        .await;
    let record = common::abandoned_record(&a, vec![swarm_core::input::InputRun::keys(30, 2)]);
    let id = common::submit_record(&player, &server, &a, &serde_json::to_value(&record).unwrap()).await;
    let status = |b: &Browser, id: String| b.http.get(server.url(&format!("/api/trials/{id}/status"))).send();

    let pending = status(&player, id.clone()).await.unwrap();
    assert_eq!(pending.status(), StatusCode::OK);
    assert_eq!(
        pending.text().await.unwrap(),
        format!(r#"{{"id":"{id}","status":"pending"}}"#)
    );
    let other = Browser::consented(&server).await;
    let theirs = status(&other, id.clone()).await.unwrap();
    assert_eq!(theirs.status(), StatusCode::NOT_FOUND);
    assert_eq!(
        theirs.json::<Value>().await.unwrap(),
        json!({ "error": format!("no trial {id} of this participant") })
    );
    let malformed = status(&player, "not-a-uuid".into()).await.unwrap();
    assert_eq!(malformed.status(), StatusCode::BAD_REQUEST);
    assert_eq!(
        malformed.json::<Value>().await.unwrap(),
        json!({ "error": "trial id \"not-a-uuid\" is not a UUID" })
    );

    // A server that verifies takes it at its start; a forged win is rejected, saying why.
    let server = server.restart_with_args(&[]);
    assert_eq!(player.await_verdict(&server, &id).await["status"], "verified");
    let verified = player.get_json(&server, &format!("/api/trials/{id}/status")).await;
    assert_eq!(verified, json!({ "id": id, "status": "verified" }));
    let forged = forge_win(&server, &player, "varying-number", json!(30), common::fresh_seed()).await;
    let view = player.get_json(&server, &format!("/api/trials/{forged}")).await;
    let rejected = player.get_json(&server, &format!("/api/trials/{forged}/status")).await;
    assert_eq!(
        rejected,
        json!({ "id": forged, "status": "rejected", "rejection_reason": view["rejection_reason"] })
    );
}

#[tokio::test]
async fn the_end_screen_shows_the_original_sites_players() {
    let file = common::legacy_file();
    let server = Server::start_with_args(&["--import-legacy", file.to_str().unwrap()]);
    let player = Browser::consented(&server).await;
    let id = abandon(&server, &player, "varying-noise", json!(0), 41).await;
    let end = end_screen(&player, &server, &id).await;
    let imported = player
        .get_json(&server, "/api/results/varying-noise?source=imported")
        .await["counts"]["analysed"]
        .as_u64()
        .unwrap();
    assert!(imported > 500, "the 2013 export has hundreds of them: {imported}");
    assert!(
        end.contains(&format!(
            "0 finished games played here, {imported} on the original site (2013)"
        )),
        "{end}"
    );
    assert!(!end.contains("No finished games yet"), "{end}");
}
