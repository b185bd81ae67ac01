//! One participant, one voice, against the real server: a participant with three verified
//! wins at one level counts once in the results (the in-memory tables and the SQL of a
//! filtered page alike), in their stars and in another player's "faster than", and three
//! times with `trials=all`; the downloads list all three, in order, with the first marked.

mod common;

use common::{Browser, Server};
use serde_json::Value;

const LEVEL: &str = "varying-number-n30";

/// The results JSON's count of analysed trials and the group of N = 30 (bin 20–49).
async fn analysed(browser: &Browser, server: &Server, query: &str) -> (u64, u64, Option<f64>, Value) {
    let report = browser
        .get_json(server, &format!("/api/results/varying-number{query}"))
        .await;
    let group = report["levels"]
        .as_array()
        .and_then(|levels| levels.iter().find(|l| l["label"] == "20–49"))
        .unwrap_or_else(|| panic!("{query}: {report}"))
        .clone();
    (
        report["counts"]["analysed"].as_u64().unwrap(),
        group["n"].as_u64().unwrap(),
        group["mean"].as_f64(),
        report["filter"].clone(),
    )
}

async fn download(browser: &Browser, server: &Server, path: &str) -> String {
    let response = browser.http.get(server.url(path)).send().await.unwrap();
    assert_eq!(response.status(), reqwest::StatusCode::OK);
    response.text().await.unwrap()
}

#[tokio::test]
async fn a_participants_repeated_wins_at_a_level_count_once_unless_all_are_asked_for() {
    let server = Server::start();
    let repeater = Browser::consented(&server).await;
    let mut theirs = Vec::new();
    for _ in 0..3 {
        theirs.push(server.genuine_win(&repeater, LEVEL, Some(common::fresh_seed())).await);
    }
    let other = Browser::consented(&server).await;
    let others_win = server.genuine_win(&other, LEVEL, Some(common::fresh_seed())).await;
    let fixture_seconds = common::won_fixture(LEVEL)["completion_ticks"].as_f64().unwrap() / 60.0;

    // The in-memory tables (no filter) and SQL (a date range) agree, for both choices.
    for range in ["", "from=2000-01-01&"] {
        let (n, group, mean, filter) = analysed(&other, &server, &format!("?{range}")).await;
        assert_eq!((n, group), (2, 2), "each participant once by default ({range:?})");
        assert_eq!(filter["trials"], "first");
        assert!((mean.unwrap() - fixture_seconds).abs() < 1e-9);
        let (n, group, _, filter) = analysed(&other, &server, &format!("?{range}trials=all")).await;
        assert_eq!((n, group), (4, 4), "every verified trial with trials=all ({range:?})");
        assert_eq!(filter["trials"], "all");
    }
    // "Only mine" (SQL through the participant's own trials).
    let (n, ..) = analysed(&repeater, &server, "?mine=true").await;
    assert_eq!(n, 1);
    let (n, ..) = analysed(&repeater, &server, "?mine=true&trials=all").await;
    assert_eq!(n, 3);

    // The results page offers the choice and links the JSON with it.
    let (_, page) = other.get(&server, "/results/varying-number?trials=all").await;
    assert!(
        page.contains(r#"<select name="trials">"#),
        "the filter form offers the choice"
    );
    assert!(page.contains(r#"<option value="all" selected>"#));
    let (status, _) = other.get(&server, "/results/varying-number?trials=every").await;
    assert_eq!(status, reqwest::StatusCode::BAD_REQUEST);

    // Stars: one level won, one star, however often it was won again.
    let (_, end) = repeater.get(&server, &format!("/trials/{}/end", theirs[2])).await;
    assert!(end.contains(r#"aria-label="1 game won""#), "{end}");
    // The other player's time stands among the repeater's first win only.
    let (_, end) = other.get(&server, &format!("/trials/{others_win}/end")).await;
    assert!(end.contains(" of the 1 other finished game at "), "{end}");

    // The download keeps all three, numbered in the order they were played.
    let csv = download(&other, &server, "/results/varying-number/trials.csv").await;
    let mut reader = csv::ReaderBuilder::new().from_reader(csv.as_bytes());
    let header = reader.headers().unwrap().clone();
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (id, index, first) = (
        column("trial_id"),
        column("participant_trial_index"),
        column("first_at_level"),
    );
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 4);
    let listed: Vec<(String, String)> = theirs
        .iter()
        .map(|t| {
            let row = rows.iter().find(|r| &r[id] == t).expect("every trial is listed");
            (row[index].to_owned(), row[first].to_owned())
        })
        .collect();
    let expected = [("1", "true"), ("2", "false"), ("3", "false")];
    assert_eq!(listed, expected.map(|(i, f)| (i.to_owned(), f.to_owned())));
    let jsonl = download(&other, &server, "/results/varying-number/trials.jsonl").await;
    let line: Value = jsonl
        .lines()
        .map(|l| serde_json::from_str::<Value>(l).unwrap())
        .find(|v| v["trial_id"] == others_win.as_str())
        .unwrap();
    assert_eq!(
        (line["participant_trial_index"].clone(), line["first_at_level"].clone()),
        (1.into(), true.into())
    );
}
