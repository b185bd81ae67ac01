//! The game pages against the real binary: every game's play page with its instructions and
//! science, the sandbox with its settings and their validation, the end screen after a
//! saved trial (the time, everyone's results, the stars, the next experiment), the landing
//! page's previews and the player's stars, and the still pictures of the server: each
//! game's preview scene (an unknown game a JSON 404) and any trial's start scene (a JSON
//! 400 for a level that is none).

mod common;

use common::{Browser, Server};
use reqwest::StatusCode;
use serde_json::json;
use swarm_core::game::InputModel;
use swarm_core::games;
use swarm_core::input::{InputRun, Keys};
use swarm_core::record::{EndReason, TrialRecord};

fn input_of(game: &swarm_core::game::GameDefinition) -> InputModel {
    game.scene(&game.domain.levels()[0], None, 1).unwrap().input
}

#[tokio::test]
async fn every_game_has_a_play_page_with_its_instructions_and_science() {
    let server = Server::start();
    let browser = Browser::consented(&server).await;
    for game in games::all() {
        let (status, html) = browser.get(&server, &format!("/play/{}", game.name)).await;
        assert_eq!(status, StatusCode::OK, "{}", game.name);
        let html = common::unhashed(&html);
        assert!(html.contains(&format!(r#"data-game="{}""#, game.name)), "{}", game.name);
        assert!(
            html.contains(r#"role="img" aria-label="The game field of "#),
            "{}: the canvas has an accessible name",
            game.name
        );
        assert!(html.contains("<h2>How to play</h2>") && html.contains("<h2>The science</h2>"));
        assert!(!game.science.is_empty(), "{} has science text", game.name);
        // Text is HTML-escaped, so compare the first words only.
        let first_words: String = game.science[0].chars().take(20).collect();
        assert!(html.contains(&first_words), "{}: {first_words}", game.name);
        assert!(html.contains(r#"id="end-screen""#));
        assert!(
            html.contains(
                r#"<link rel="preload" id="client-module" href="/static/pkg/swarm_client_bg.wasm" as="fetch" crossorigin="anonymous">"#
            ) && html.contains(r#"<link rel="modulepreload" id="client-glue" href="/static/pkg/swarm_client.js">"#),
            "{}: the play bundle is asked for beside the HTML",
            game.name
        );
        assert!(html.contains(&format!(r#"href="/sandbox/{}""#, game.name)));
        match input_of(game) {
            InputModel::Keyboard { .. } => {
                assert!(html.contains(r#"data-arrow="left""#), "{}: on-screen arrows", game.name);
                assert!(!html.contains("mouse-game"));
            }
            InputModel::Mouse { .. } => {
                assert!(!html.contains("data-arrow"), "{}: no arrows for mouse games", game.name);
                assert!(html.contains("game mouse-game"));
            }
        }
    }
}

#[tokio::test]
async fn the_sandbox_takes_any_level_and_view_and_refuses_nonsense() {
    let server = Server::start();
    let browser = Browser::new(&server);
    // No consent needed: nothing is recorded.
    let (status, html) = browser.get(&server, "/sandbox/varying-number").await;
    assert_eq!(status, StatusCode::OK);
    assert!(html.contains(r#"data-sandbox data-parameter="1" data-view="" data-seed="1""#));
    let (status, html) = browser
        .get(&server, "/sandbox/foraging?parameter=global&view=mean-variance&seed=77")
        .await;
    assert_eq!(status, StatusCode::OK);
    assert!(html.contains(r#"data-parameter="&quot;global&quot;" data-view="mean-variance" data-seed="77""#));
    assert!(html.contains(r#"<option value="global" selected>"#));
    assert!(html.contains(r#"<option value="mean-variance" selected>"#));

    for (query, needle) in [
        ("/sandbox/varying-number?parameter=0", "outside the domain"),
        ("/sandbox/varying-number?parameter=lots", "not a whole number"),
        ("/sandbox/varying-noise?parameter=3", "steps of 2"),
        ("/sandbox/varying-control?parameter=magnetic", "outside the domain"),
        ("/sandbox/varying-number?view=blurry", "there is no view"),
        ("/sandbox/varying-number?seed=-1", "the seed must be"),
        ("/sandbox/varying-number?seed=9007199254740992", "the seed must be"),
    ] {
        let (status, html) = browser.get(&server, query).await;
        assert_eq!(status, StatusCode::BAD_REQUEST, "{query}");
        assert!(html.contains(needle), "{query}: {html}");
    }
    let (status, _) = browser.get(&server, "/sandbox/chess").await;
    assert_eq!(status, StatusCode::NOT_FOUND);
}

/// An honest abandoned trial of `game` (a few ticks of one key, given up): returns its id
/// once verified.
async fn abandon_one(browser: &Browser, server: &Server, game: &str) -> String {
    let started = browser
        .post_json(server, "/api/trials/start", &json!({ "game": game }))
        .await;
    let record = TrialRecord {
        end_reason: Some(EndReason::Idle),
        ..common::abandoned_record(&started, vec![InputRun::keys(30, Keys::RIGHT)])
    };
    let id = common::submit_record(browser, server, &started, &serde_json::to_value(&record).unwrap()).await;
    assert_eq!(browser.await_verdict(server, &id).await["status"], "verified");
    id
}

#[tokio::test]
async fn the_end_screen_shows_the_time_everyones_results_the_stars_and_the_next_experiment() {
    let server = Server::start();
    let me = Browser::consented(&server).await;
    let other = Browser::consented(&server).await;
    let another = Browser::consented(&server).await;
    // Genuine wins (the won fixture at N = 30, which wins on any seed), verified, by two
    // other players (one participant's wins at a level count once).
    server.genuine_win(&other, "varying-number-n30", Some(101)).await;
    server.genuine_win(&another, "varying-number-n30", Some(102)).await;
    abandon_one(&me, &server, "varying-number").await;
    let id = server.genuine_win(&me, "varying-number-n30", Some(103)).await;

    let (status, html) = me.get(&server, &format!("/trials/{id}/end")).await;
    assert_eq!(status, StatusCode::OK);
    assert!(html.contains("You finished in 51.7 seconds!"), "{html}");
    assert!(html.contains(r#"data-status="verified""#), "{html}");
    assert!(
        html.contains("2 finished games played here, 0 on the original site (2013), 1 of yours"),
        "the other players' two wins, this one (abandoned games are not plotted): {html}"
    );
    assert!(
        html.contains("You were faster than 0 of the 2 other finished games at number of robots 30."),
        "{html}"
    );
    assert_eq!(html.matches(r#"class="mine""#).count(), 1);
    assert_eq!(html.matches(r#"class="this-game""#).count(), 1);
    assert_eq!(html.matches("star filled").count(), 1, "one win, one star");
    assert!(html.contains(r#"href="/play/varying-number">Play again</a>"#));
    assert!(html.contains(r#"href="/play/varying-visualization">Next experiment: Varying visualization</a>"#));

    // Someone else's trial, or none at all: not found, no details.
    let (status, _) = other.get(&server, &format!("/trials/{id}/end")).await;
    assert_eq!(status, StatusCode::NOT_FOUND);
    let (status, _) = me.get(&server, "/trials/not-a-uuid/end").await;
    assert_eq!(status, StatusCode::NOT_FOUND);

    // The last experiment's next one wraps around to the first.
    let id = abandon_one(&me, &server, "foraging").await;
    let (_, html) = me.get(&server, &format!("/trials/{id}/end")).await;
    assert!(
        html.contains(
            "This game ended unfinished after 10.5 seconds: no input for 10 seconds, and nobody came back \
             during the 30-second pause."
        ),
        "the seconds of play and the idle seconds in one sentence that does not contradict itself: {html}"
    );
    assert!(html.contains(r#"href="/play/varying-number">Next experiment: Varying number</a>"#));
}

#[tokio::test]
async fn the_landing_page_has_a_preview_per_game_and_the_players_stars() {
    let server = Server::start();
    let me = Browser::consented(&server).await;
    for seed in 1..=4 {
        server.genuine_win(&me, "varying-number-n30", Some(seed)).await;
    }
    let (status, html) = me.get(&server, "/").await;
    assert_eq!(status, StatusCode::OK);
    for game in games::all() {
        assert!(
            html.contains(&format!(r#"<canvas class="preview" data-preview="{}""#, game.name)),
            "{}",
            game.name
        );
    }
    assert!(common::unhashed(&html).contains(r#"src="/static/js/previews.js""#));
    for game in games::all() {
        assert!(
            html.contains(&format!(r#"<img class="preview-still" src="/preview/{}""#, game.name)),
            "{}: a still picture under the live preview",
            game.name
        );
    }
    // Four verified wins of varying number, all at N = 30: one level won, one star (stars
    // count as the results do, a participant's first trial per level); the others show
    // three (four for varying visualization) empty stars. (Rows longer than three:
    // `crate::stars`'s tests.)
    assert!(html.contains(r#"aria-label="1 game won""#));
    assert_eq!(html.matches("star filled").count(), 1);
    assert_eq!(html.matches(r#"class="star""#).count(), 2 + 3 * 4 + 4);
    assert!(!html.contains("being checked"), "{html}");
}

#[tokio::test]
async fn each_game_has_a_still_picture_of_its_preview_scene_and_unknown_ones_a_json_404() {
    let server = Server::start();
    let http = reqwest::Client::new();
    for game in games::all() {
        let response = http
            .get(server.url(&format!("/preview/{}", game.name)))
            .send()
            .await
            .unwrap();
        assert_eq!(response.status(), StatusCode::OK, "{}", game.name);
        assert_eq!(response.headers()["content-type"], "image/svg+xml");
        assert!(
            response.headers().get("set-cookie").is_none(),
            "an asset makes no participant"
        );
        let svg = response.text().await.unwrap();
        let scene = game.scene(&game.preview_level(), None, 1).unwrap();
        assert!(
            svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""),
            "{}",
            game.name
        );
        assert_eq!(
            svg.matches("class=\"robot\"").count(),
            scene.robots.len(),
            "{}",
            game.name
        );
    }
    let response = http.get(server.url("/preview/no-such-game")).send().await.unwrap();
    assert_eq!(response.status(), StatusCode::NOT_FOUND);
    let body: serde_json::Value = serde_json::from_str(&response.text().await.unwrap()).unwrap();
    assert_eq!(body["error"], "there is no experiment named \"no-such-game\"");
}

#[tokio::test]
async fn a_still_picture_of_any_trials_start_scene_and_a_json_400_for_a_level_that_is_none() {
    let server = Server::start();
    let http = reqwest::Client::new();
    let get = |query: &'static str| {
        let request = http.get(server.url(&format!("/preview/varying-number?{query}")));
        async move {
            let response = request.send().await.unwrap();
            (response.status(), response.text().await.unwrap())
        }
    };
    let (status, svg) = get("parameter=7&seed=3&variant=constant-total-force").await;
    assert_eq!(status, StatusCode::OK);
    assert_eq!(svg.matches("class=\"robot\"").count(), 7, "the level's robots");
    let (_, other_seed) = get("parameter=7&seed=4&variant=constant-total-force").await;
    let (_, same_seed) = get("parameter=7&seed=3&variant=constant-total-force").await;
    assert_eq!(same_seed, svg, "one level and seed, one picture");
    // Another seed of the same level: as many robots.
    assert_eq!(other_seed.matches("class=\"robot\"").count(), 7);
    for (query, says) in [
        ("parameter=0&seed=1", "0"),
        ("parameter=seven&seed=1", "is not a whole number"),
        ("parameter=7&seed=-1", "the seed must be a whole number"),
        ("parameter=7&seed=1&variant=nope", "nope"),
    ] {
        let (status, body) = get(query).await;
        assert_eq!(status, StatusCode::BAD_REQUEST, "{query}");
        let body: serde_json::Value = serde_json::from_str(&body).unwrap();
        let error = body["error"].as_str().unwrap();
        assert!(error.contains(says), "{query}: {error}");
    }
}

#[tokio::test]
async fn the_end_screen_names_the_original_sites_players_only_where_their_trials_are() {
    const ORIGINAL: &str = "by the original site's players (2013)";
    // No import: nobody from 2013 in the plot, so not in its legend.
    let server = Server::start();
    let browser = Browser::consented(&server).await;
    let id = server
        .genuine_win(&browser, "varying-number-n30", Some(common::fresh_seed()))
        .await;
    let page = common::end_screen(&browser, &server, &id).await;
    assert!(page.contains("played here") && !page.contains(ORIGINAL), "{page}");

    // With the 2013 data: their trials are in the plot, and the legend says whose they are.
    let file = common::legacy_file();
    let server = Server::start_with_args(&["--import-legacy", file.to_str().unwrap()]);
    let browser = Browser::consented(&server).await;
    let id = server
        .genuine_win(&browser, "varying-number-n30", Some(common::fresh_seed()))
        .await;
    let page = common::end_screen(&browser, &server, &id).await;
    assert!(page.contains(ORIGINAL), "{page}");
}
