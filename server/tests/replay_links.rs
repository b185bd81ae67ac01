//! The links to a trial's replay page (`/trials/{id}/replay`) and the words around them:
//! `GET /api/trials/{id}` gives its `replay_url` to its sender in every status, the end
//! screen links "Watch your replay" whatever the status, every results page links per group
//! the fastest, median and slowest verified win and a typical abandoned trial among the
//! trials it counts (never a rejected or pending one; `trials=first` respected; the SQL
//! path of a date range choosing as the in-memory tables do), and the consent page and
//! /my-data say that a verified trial's replay is anyone's who has its link. Runs on SQLite
//! and, with SWARM_TEST_POSTGRES_URL, on PostgreSQL.
//!
//! Wins of known times are the won "Varying number" fixture (N = 30, 3103 ticks) with idle
//! ticks before its first input: the swarm waits, and the win comes that many ticks later.

mod common;

use common::{end_screen, Browser, Server};
use serde_json::{json, Value};
use swarm_core::input::InputRun;

const FIXTURE: &str = "varying-number-n30";
const FIXTURE_TICKS: u64 = 3103;
/// The bins of "Varying number": N = 30 is in "20–49", the fifth.
const GROUP: usize = 4;

/// The won fixture with `idle` ticks without input first.
fn late_win(idle: u64) -> Value {
    let mut record = common::won_fixture(FIXTURE);
    if idle > 0 {
        let input = record["input"].as_array_mut().unwrap();
        input.insert(0, json!({"n": idle, "k": 0}));
        record["completion_ticks"] = json!(FIXTURE_TICKS + idle);
    }
    record
}

/// A trial id that sorts before every random one (version 4, variant bits set), the
/// `n`th: exemplars of one result are the smallest id among their candidates, so a trial
/// that must not be chosen is given one of these.
fn early_id(n: u32) -> String {
    format!("00000000-0000-4000-8000-{n:012}")
}

/// Submits `record` for a fresh trial of `browser` at N = 30 (under the id `id`, or a random
/// one); its id.
async fn submit_at_30(server: &Server, browser: &Browser, mut record: Value, id: Option<&str>) -> String {
    let a = match id {
        Some(id) => {
            let seed = common::fresh_seed();
            server
                .assign_with_id(browser, "varying-number", &json!(30), seed, id)
                .await
        }
        None => server.assign_level(browser, "varying-number", &json!(30)).await,
    };
    record["seed"] = a["seed"].clone();
    common::submit_record(browser, server, &a, &record).await
}

/// A verified win of `browser` at N = 30, `idle` ticks slower than the fixture.
async fn win(server: &Server, browser: &Browser, idle: u64) -> String {
    win_as(server, browser, idle, None).await
}

async fn win_as(server: &Server, browser: &Browser, idle: u64, id: Option<&str>) -> String {
    let id = submit_at_30(server, browser, late_win(idle), id).await;
    let verdict = browser.await_verdict(server, &id).await;
    assert_eq!(verdict["status"], "verified", "{verdict}");
    assert_eq!(verdict["completion_ticks"], json!(FIXTURE_TICKS + idle));
    id
}

/// A verified abandoned trial of `browser` at N = `parameter`: `keys` ticks of one key, then
/// idle until the pause ran out.
async fn abandon(server: &Server, browser: &Browser, parameter: u32, keys: u32) -> String {
    let a = server.assign_level(browser, "varying-number", &json!(parameter)).await;
    let record = common::abandoned_record(&a, vec![InputRun::keys(keys, 2)]);
    let id = common::submit_record(browser, server, &a, &serde_json::to_value(&record).unwrap()).await;
    assert_eq!(browser.await_verdict(server, &id).await["status"], "verified");
    id
}

/// The exemplars of the 20–49 group of `/api/results/varying-number?QUERY`, as
/// (kinds, trial id, value).
async fn exemplars(browser: &Browser, server: &Server, query: &str) -> Vec<(Vec<String>, String, f64)> {
    let results = browser
        .get_json(server, &format!("/api/results/varying-number?{query}"))
        .await;
    let level = &results["levels"][GROUP];
    assert_eq!(level["label"], "20–49", "{results}");
    level["exemplars"]
        .as_array()
        .unwrap_or_else(|| panic!("{results}"))
        .iter()
        .map(|e| {
            let id = e["trial"].as_str().unwrap().to_owned();
            assert_eq!(e["replay_url"], format!("/trials/{id}/replay"));
            let kinds = e["kinds"]
                .as_array()
                .unwrap()
                .iter()
                .map(|k| k.as_str().unwrap().to_owned());
            (kinds.collect(), id, e["value"].as_f64().unwrap())
        })
        .collect()
}

fn kinds(names: &[&str]) -> Vec<String> {
    names.iter().map(|n| (*n).to_owned()).collect()
}

#[tokio::test]
async fn the_sender_gets_the_replay_link_in_every_status() {
    let server = Server::start();
    let player = Browser::consented(&server).await;
    let won = win(&server, &player, 0).await;
    // A forged win: its log cannot win, so the replay rejects it.
    let forged = json!({
        "game": "varying-number", "parameter": 30, "seed": 0,
        "input": [{"n": 60, "k": 2}], "outcome": "won", "completion_ticks": 60,
    });
    let rejected = submit_at_30(&server, &player, forged, None).await;
    assert_eq!(player.await_verdict(&server, &rejected).await["status"], "rejected");
    // A server that does not verify: the next trial stays pending.
    let server = server.restart_with_args(&["--verify-workers", "0"]);
    let pending = submit_at_30(&server, &player, late_win(0), None).await;

    for (id, status) in [(&won, "verified"), (&rejected, "rejected"), (&pending, "pending")] {
        let view = player.get_json(&server, &format!("/api/trials/{id}")).await;
        assert_eq!(view["status"], status, "{view}");
        let url = format!("/trials/{id}/replay");
        assert_eq!(view["replay_url"], url.as_str(), "{view}");
        let end = end_screen(&player, &server, id).await;
        let link = format!(r#"href="{url}">Watch your replay</a>"#);
        assert!(
            end.contains(&link),
            "the {status} trial's end screen links its replay: {end}"
        );
    }
    // Another participant gets no view of the trial, and so no link.
    let other = Browser::consented(&server).await;
    let theirs = other.get_json(&server, &format!("/api/trials/{won}")).await;
    assert!(theirs.get("replay_url").is_none(), "{theirs}");

    // The consent page and /my-data say who may watch a replay, and that withdrawal removes it.
    let words = "can be watched by anyone who has its link; withdrawing deletes your replays with your games.";
    let (_, consent) = Browser::new(&server).get(&server, "/consent").await;
    assert!(consent.contains(words), "{consent}");
    assert!(consent.contains("<strong>Replays.</strong>"), "{consent}");
    let (_, mine) = player.get(&server, "/my-data").await;
    assert!(mine.contains(words), "{mine}");
}

#[tokio::test]
async fn a_results_page_links_the_fastest_median_slowest_and_a_typical_abandoned_replay() {
    let server = Server::start();
    let [a, b, c, forger, f, g, h] = [(); 7].map(|_| Browser::new(&server));
    for browser in [&a, &b, &c, &forger, &f, &g, &h] {
        browser.accept_consent(&server).await;
    }
    // Firsts: a at 3103 ticks, b at 3203, c at 3403; a again at 3403, not a first, under an
    // id that sorts before c's (so only the rule of firsts keeps it from being the slowest).
    let a1 = win(&server, &a, 0).await;
    let b1 = win(&server, &b, 100).await;
    let c1 = win(&server, &c, 300).await;
    let a2 = win_as(&server, &a, 300, Some(&early_id(1))).await;
    // Abandoned after 630, 660 and 690 ticks (30, 60, 90 of keys, then the idle pause), at
    // three values of the group.
    abandon(&server, &f, 25, 30).await;
    let typical = abandon(&server, &g, 30, 60).await;
    abandon(&server, &h, 40, 90).await;
    // A rejected record claiming the median's very time, and (below) a pending one too, both
    // under ids that sort first.
    let forged = json!({
        "game": "varying-number", "parameter": 30, "seed": 0,
        "input": [{"n": 3203, "k": 0}], "outcome": "won", "completion_ticks": 3203,
    });
    let rejected = submit_at_30(&server, &forger, forged, Some(&early_id(2))).await;
    assert_eq!(forger.await_verdict(&server, &rejected).await["status"], "rejected");
    let server = server.restart_with_args(&["--verify-workers", "0"]);
    let pending = submit_at_30(&server, &forger, late_win(100), Some(&early_id(3))).await;
    assert_eq!(
        forger.get_json(&server, &format!("/api/trials/{pending}")).await["status"],
        "pending"
    );
    let viewer = Browser::consented(&server).await;
    let typical_entry = (kinds(&["typical-abandoned"]), typical.clone(), 11.0);
    let seconds = |idle: u64| (FIXTURE_TICKS + idle) as f64 / 60.0;

    // The default counts each participant's first per level: a1, b1, c1.
    let first = vec![
        (kinds(&["best"]), a1.clone(), seconds(0)),
        (kinds(&["median"]), b1.clone(), seconds(100)),
        (kinds(&["worst"]), c1.clone(), seconds(300)),
        typical_entry.clone(),
    ];
    assert_eq!(exemplars(&viewer, &server, "").await, first);
    // A date range is counted by SQL for the request, and chooses alike.
    assert_eq!(exemplars(&viewer, &server, "from=2000-01-01").await, first);
    // Every trial: the median of four is the second (b1); of the two slowest, a's second
    // has the smaller id.
    let all = vec![
        (kinds(&["best"]), a1.clone(), seconds(0)),
        (kinds(&["median"]), b1.clone(), seconds(100)),
        (kinds(&["worst"]), a2.clone(), seconds(300)),
        typical_entry.clone(),
    ];
    assert_eq!(exemplars(&viewer, &server, "trials=all").await, all);
    assert_eq!(exemplars(&viewer, &server, "trials=all&to=2999-12-31").await, all);
    // A 54 s cutoff keeps a1 and b1 (51.7 s, 53.4 s): the median of two is the first.
    assert_eq!(
        exemplars(&viewer, &server, "trials=all&cutoff=54").await,
        [
            (kinds(&["best", "median"]), a1.clone(), seconds(0)),
            (kinds(&["worst"]), b1.clone(), seconds(100)),
            typical_entry.clone(),
        ]
    );
    // "Only mine": a's own trials, of which a1 is the first.
    assert_eq!(
        exemplars(&a, &server, "mine=true").await,
        [(kinds(&["best", "median", "worst"]), a1.clone(), seconds(0))]
    );
    // The imported trials have no log to replay; the controller's runs are none of these.
    assert!(exemplars(&viewer, &server, "source=imported").await.is_empty());
    assert!(exemplars(&viewer, &server, "source=ai").await.is_empty());

    // The page: accessible links with the result in words, no rejected or pending trial.
    let (status, page) = viewer.get(&server, "/results/varying-number").await;
    assert_eq!(status, reqwest::StatusCode::OK);
    for (id, text) in [
        (&a1, "fastest win, 51.7 s"),
        (&b1, "median win, 53.4 s"),
        (&c1, "slowest win, 56.7 s"),
        (&typical, "typical abandoned game, 11.0 s"),
    ] {
        let link = format!(r#"<a href="/trials/{id}/replay" aria-label="{text}, number of robots 20–49">{text}</a>"#);
        assert!(page.contains(&link), "{link} in {page}");
    }
    assert!(!page.contains(&a2), "a's second trial is not counted by default");
    for hidden in [&rejected, &pending] {
        assert!(
            !page.contains(hidden.as_str()),
            "a trial that is not verified is linked"
        );
        let (_, all_page) = viewer.get(&server, "/results/varying-number?trials=all").await;
        assert!(!all_page.contains(hidden.as_str()));
    }
}
