//! The results pages, their JSON and the downloads, against the real server with the
//! original 2013 data imported at start (`serve --import-legacy`) and a live won trial of
//! our own: the visualisation experiment's page (four views, the ANOVA, the plots, no
//! script), the wins each group's cutoff excludes, the cutoff, date and source filters and
//! the 4xx of bad ones, the index and the data dictionary, and CSV / JSON Lines downloads
//! parsed back to every stored trial exactly (participants as the documented pseudonym,
//! which the test computes itself; no participant id anywhere in a download). The in-memory
//! counts equal SQL's and follow new trials.

mod common;

use std::collections::HashMap;

use common::{Browser, Server};
use reqwest::StatusCode;
use serde_json::{json, Value};
use swarm_core::input::InputLog;
use swarm_core::record::TrialRecord;

fn server_with_2013_data() -> Server {
    Server::start_with_args(&["--import-legacy", &common::legacy_file().display().to_string()])
}

async fn json_of(browser: &Browser, server: &Server, path: &str) -> (StatusCode, Value) {
    let response = browser.http.get(server.url(path)).send().await.unwrap();
    let status = response.status();
    (status, response.json().await.unwrap())
}

/// Plays the won "Varying number" fixture (N = 30) as a real trial, verified, so what the
/// test reads back is final.
async fn submit_won_trial(browser: &Browser, server: &Server) -> String {
    server
        .genuine_win(browser, "varying-number-n30", Some(common::fresh_seed()))
        .await
}

/// The same win sent as the play page sends it, with the browser's frame report beside the
/// record (a slow device: 47.5 simulated ticks and 23.8 frames per wall second).
async fn submit_won_trial_with_report(browser: &Browser, server: &Server) -> String {
    let mut record = common::won_fixture("varying-number-n30");
    record["seed"] = json!(common::fresh_seed());
    let a = server
        .assign(
            browser,
            "varying-number",
            &record["parameter"],
            record["seed"].as_u64().unwrap(),
        )
        .await;
    let body = json!({
        "trial_id": a["trial_id"],
        "record": record,
        "diagnostics": { "ticks_per_second": 47.5, "frames_per_second": 23.8 },
    });
    let response = browser
        .http
        .post(server.url("/api/trials"))
        .json(&body)
        .send()
        .await
        .unwrap();
    assert_eq!(response.status(), StatusCode::CREATED);
    let id = a["trial_id"].as_str().unwrap().to_owned();
    assert_eq!(browser.await_verdict(server, &id).await["status"], "verified");
    id
}

#[tokio::test]
async fn the_visualization_experiment_shows_its_four_views_the_anova_and_the_plots() {
    let server = server_with_2013_data();
    let browser = Browser::consented(&server).await;
    // Every trial of the file (trials=all): the default counts a participant's first per view.
    let (status, page) = browser.get(&server, "/results/varying-visualization?trials=all").await;
    assert_eq!(status, StatusCode::OK);
    for view in ["full-state", "convex-hull", "mean-variance", "mean"] {
        assert!(
            page.contains(&format!("<th scope=\"row\">{view}</th>")),
            "a row for {view}"
        );
    }
    assert!(
        page.contains("1624</strong> completed"),
        "the imported trials are counted"
    );
    assert!(page.contains("<strong>107</strong> excluded as slower than 300 s"));
    assert!(page.contains("One-way ANOVA") && page.contains("Between groups") && page.contains("Within groups"));
    assert!(page.contains("Welch") && page.contains("Kruskal"));
    assert!(page.contains("<svg class=\"results-plot\""), "a server-drawn plot");
    assert!(!page.contains("<script"), "the page needs no JavaScript");

    let (status, report) = json_of(&browser, &server, "/api/results/varying-visualization?trials=all").await;
    assert_eq!(status, StatusCode::OK);
    assert_eq!(report["counts"]["analysed"], 1517);
    // By default each 2013 participant counts once per view: 1357 of those wins.
    let (_, firsts) = json_of(&browser, &server, "/api/results/varying-visualization").await;
    assert_eq!(firsts["counts"]["analysed"], 1357);
    let levels = report["levels"].as_array().unwrap();
    assert_eq!(levels.len(), 4);
    let n: u64 = levels.iter().map(|l| l["n"].as_u64().unwrap()).sum();
    assert_eq!(n, 1517, "the groups hold every analysed trial");
    // The page prints the JSON's numbers.
    let mean = levels[3]["mean"].as_f64().unwrap();
    assert!(
        page.contains(&format!("<td class=\"num\">{mean:.1}</td>")),
        "the mean of 'mean' ({mean:.1}) is on the page"
    );
    let anova = &report["anova"];
    assert_eq!(anova["between"]["df"], 3);
    assert_eq!(anova["within"]["df"], 1513);
    let (ssb, ssw) = (
        anova["between"]["ss"].as_f64().unwrap(),
        anova["within"]["ss"].as_f64().unwrap(),
    );
    assert!((anova["eta_squared"].as_f64().unwrap() - ssb / (ssb + ssw)).abs() < 1e-12);
    assert!(
        anova["p"].as_f64().unwrap() < 1e-6,
        "the views differ (the paper's finding)"
    );
}

#[tokio::test]
async fn each_group_says_how_many_wins_the_cutoff_excludes_and_uneven_cuts_are_flagged() {
    let server = server_with_2013_data();
    let browser = Browser::consented(&server).await;
    let (_, report) = json_of(&browser, &server, "/api/results/varying-noise?trials=all").await;
    let levels = report["levels"].as_array().unwrap();
    let excluded: Vec<u64> = levels.iter().map(|l| l["excluded"].as_u64().unwrap()).collect();
    // The 2013 data: 213 of the 819 wins of Varying noise are slower than 300 s, from 17 of
    // 93 (18.3 %) at 80–99 % noise to 30 of 67 (44.8 %) at 180–200 %.
    assert_eq!(
        (
            report["counts"]["completed"].clone(),
            report["counts"]["excluded"].clone()
        ),
        (json!(819), json!(213))
    );
    assert_eq!(excluded, [23, 26, 18, 20, 17, 25, 19, 13, 22, 30]);
    assert_eq!(excluded.iter().sum::<u64>(), 213, "every excluded win is in a group");
    let share = |i: usize| levels[i]["excluded_share"].as_f64().unwrap();
    assert!((share(4) - 17.0 / 93.0).abs() < 1e-12 && (share(9) - 30.0 / 67.0).abs() < 1e-12);
    let check = &report["cutoff_check"];
    assert_eq!(check["warning"], true);
    assert_eq!(
        check["large"].as_array().unwrap().len(),
        10,
        "every group loses more than 10 %"
    );
    assert_eq!(
        (check["least_cut"].clone(), check["most_cut"].clone()),
        (json!("80–99"), json!("180–200"))
    );
    let spread = check["spread_points"].as_f64().unwrap();
    assert!((spread - 100.0 * (30.0 / 67.0 - 17.0 / 93.0)).abs() < 1e-9, "{spread}");
    let (_, page) = browser.get(&server, "/results/varying-noise").await;
    assert!(
        page.contains("<td class=\"num\">30 (44.8 %)</td>"),
        "the share on the page"
    );
    assert!(
        page.contains("excludes more than 10.0 % of the wins in every group")
            && page.contains("differs by 26.5 percentage points between 80–99 (18.3 %) and 180–200 (44.8 %)"),
        "the warning names the threshold and the groups"
    );

    // A cutoff no 2013 win exceeds excludes nothing and warns of nothing.
    let (_, all_in) = json_of(&browser, &server, "/api/results/varying-noise?cutoff=86400").await;
    assert!(all_in["levels"].as_array().unwrap().iter().all(|l| l["excluded"] == 0));
    assert_eq!(all_in["cutoff_check"]["warning"], false);
    let (_, page) = browser.get(&server, "/results/varying-noise?cutoff=86400").await;
    assert!(!page.contains("Mind the cutoff"));
    // Named levels too: the visualization's 107 excluded wins, view by view.
    let (_, views) = json_of(&browser, &server, "/api/results/varying-visualization?trials=all").await;
    let lost: u64 = views["levels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["excluded"].as_u64().unwrap())
        .sum();
    assert_eq!(lost, 107, "the 107 excluded wins, by view");
}

#[tokio::test]
async fn the_cutoff_date_and_source_filters_change_what_is_counted() {
    let server = server_with_2013_data();
    let browser = Browser::consented(&server).await;
    let get = |q: &'static str| {
        let (browser, server) = (&browser, &server);
        async move {
            json_of(browser, server, &format!("/api/results/varying-visualization{q}"))
                .await
                .1
        }
    };
    // Every trial of the file (trials=all), whose totals the assertions know.
    let at_300 = get("?trials=all").await;
    let at_350 = get("?cutoff=350&trials=all").await;
    let counts = |r: &Value, k: &str| r["counts"][k].as_u64().unwrap();
    assert!(counts(&at_350, "excluded") < counts(&at_300, "excluded"));
    assert_eq!(counts(&at_350, "completed"), counts(&at_300, "completed"));
    assert_eq!(counts(&at_350, "analysed") + counts(&at_350, "excluded"), 1624);
    assert_eq!(at_350["filter"]["cutoff_seconds"], 350.0);

    let live = get("?source=live&trials=all").await;
    assert_eq!(counts(&live, "completed"), 0, "nothing was played here yet");
    assert!(live["anova"].is_null());
    let imported = get("?source=imported&trials=all").await;
    assert_eq!(counts(&imported, "imported"), 1624);

    let august = get("?from=2013-08-01&to=2013-08-31&trials=all").await;
    let autumn = get("?from=2013-09-01&to=2013-12-31&trials=all").await;
    let before = get("?to=2013-07-31&trials=all").await;
    assert_eq!(
        counts(&august, "completed") + counts(&autumn, "completed") + counts(&before, "completed"),
        1624,
        "the days partition the trials"
    );
    assert!(counts(&august, "completed") > 0 && counts(&autumn, "completed") > 0);

    let binned = json_of(&browser, &server, "/api/results/varying-number?bins=1,100,500")
        .await
        .1;
    assert_eq!(binned["levels"].as_array().unwrap().len(), 2);
    assert_eq!(binned["filter"]["bins"], json!([1, 100, 500]));
    assert!(binned["trend"]["quadratic"]["coefficients"].as_array().unwrap().len() == 3);
}

#[tokio::test]
async fn bad_filters_are_4xx_that_say_what_is_wrong() {
    let server = Server::start();
    let browser = Browser::consented(&server).await;
    for (query, needle) in [
        ("?cutoff=-1", "cutoff"),
        ("?cutoff=abc", "cutoff"),
        ("?from=2013-13-01", "from must be a date"),
        ("?from=2013-09-01&to=2013-08-01", "after"),
        ("?source=everything", "source must be one of"),
        ("?mine=maybe", "mine must be true or false"),
        ("?bins=1,2", "cover the whole domain"),
        ("?cutof=300", "unknown query parameter"),
        ("?cutoff=1&cutoff=2", "twice"),
    ] {
        let (status, body) = json_of(&browser, &server, &format!("/api/results/varying-number{query}")).await;
        assert_eq!(status, StatusCode::BAD_REQUEST, "{query}");
        let message = body["error"].as_str().unwrap_or_default();
        assert!(message.contains(needle), "{query}: {body}");
        let (status, page) = browser.get(&server, &format!("/results/varying-number{query}")).await;
        assert_eq!(status, StatusCode::BAD_REQUEST, "{query}");
        assert!(page.contains("Bad request"));
    }
    let (status, body) = json_of(&browser, &server, "/api/results/no-such-game").await;
    assert_eq!(status, StatusCode::NOT_FOUND);
    assert!(body["error"].as_str().unwrap().contains("no-such-game"));
    let (status, _) = browser.get(&server, "/results/no-such-game").await;
    assert_eq!(status, StatusCode::NOT_FOUND);
    let (status, _) = browser.get(&server, "/results/varying-number/trials.xlsx").await;
    assert_eq!(status, StatusCode::NOT_FOUND);
}

/// A row of `analysis_trials`: id, origin, source, status, participant (an imported row's:
/// the import's pseudonym; none for an imported row of unknown participant), game, variant, parameter, outcome, end reason,
/// completion ticks, created at.
type StoredRow = (
    String,
    String,
    String,
    String,
    Option<String>,
    String,
    String,
    String,
    String,
    Option<String>,
    i64,
    String,
);

/// Every trial the database holds, as the download should show it: trial id → fields.
async fn stored_trials(server: &Server) -> HashMap<String, Vec<String>> {
    let pool = server.db().await;
    let rows: Vec<StoredRow> = sqlx::query_as(
        "SELECT v.id, v.origin, v.source, v.status, \
             CASE WHEN v.origin = 'imported' THEN ip.pseudonym ELSE v.participant END, v.game, v.variant, \
             v.parameter, v.outcome, v.end_reason, v.completion_ticks, v.created_at FROM analysis_trials v \
             LEFT JOIN imported_trials it ON it.id = v.id AND v.origin = 'imported' \
             LEFT JOIN imported_participants ip ON ip.original = it.original_participant",
    )
    .fetch_all(&pool)
    .await
    .unwrap();
    pool.close().await;
    rows.into_iter()
        .map(
            |(
                id,
                origin,
                source,
                status,
                participant,
                game,
                variant,
                parameter,
                outcome,
                end_reason,
                ticks,
                created,
            )| {
                let parameter = match serde_json::from_str::<Value>(&parameter).unwrap() {
                    Value::String(s) => s,
                    other => other.to_string(),
                };
                let fields = vec![
                    id.clone(),
                    origin.clone(),
                    source,
                    status,
                    participant
                        .map(|p| common::published_participant(&origin, &p))
                        .unwrap_or_default(),
                    game,
                    variant,
                    parameter,
                    outcome,
                    end_reason.unwrap_or_default(),
                    ticks.to_string(),
                    format!("{:.3}", ticks as f64 / 60.0),
                    created,
                ];
                (id, fields)
            },
        )
        .collect()
}

#[tokio::test]
async fn the_csv_download_gives_back_every_trial_exactly() {
    let server = server_with_2013_data();
    let browser = Browser::consented(&server).await;
    let live_id = submit_won_trial_with_report(&browser, &server).await;
    let participant = browser.cookie("participant").unwrap();
    let stored = stored_trials(&server).await;
    assert_eq!(stored.len(), 11_937, "11,936 imported and one live");

    let response = browser
        .http
        .get(server.url("/results/trials.csv?input_logs=true"))
        .send()
        .await
        .unwrap();
    assert_eq!(response.status(), StatusCode::OK);
    assert!(response.headers()["content-type"]
        .to_str()
        .unwrap()
        .starts_with("text/csv"));
    assert!(response.headers()["content-disposition"]
        .to_str()
        .unwrap()
        .contains("attachment"));
    let body = response.bytes().await.unwrap();
    let mut reader = csv::ReaderBuilder::new().from_reader(body.as_ref());
    let header: Vec<String> = reader.headers().unwrap().iter().map(str::to_owned).collect();
    assert_eq!(
        header,
        [
            "trial_id",
            "origin",
            "source",
            "status",
            "participant",
            "game",
            "variant",
            "definition_version",
            "parameter",
            "outcome",
            "end_reason",
            "completion_ticks",
            "completion_seconds",
            "score",
            "created_at",
            "participant_trial_index",
            "first_at_level",
            "controller",
            "rejection_reason",
            "recruiter",
            "recruiter_participant",
            "recruiter_study",
            "recruiter_session",
            "client_ticks_per_second",
            "client_frames_per_second",
            "seed",
            "final_hash",
            "input_log"
        ]
    );
    let mut seen = 0;
    for record in reader.records() {
        let record = record.unwrap();
        let mut fields: Vec<String> = record.iter().map(str::to_owned).collect();
        // The definition's version: the live trial's (Varying number's file), none for imported rows.
        let version = fields.remove(7);
        let live_version = swarm_core::games::find("varying-number").unwrap().version.unwrap();
        assert_eq!(version, if fields[1] == "imported" { "" } else { live_version });
        assert_eq!(fields.remove(12), "", "no score: Varying number measures time");
        let expected = &stored[&fields[0]];
        assert_eq!(&fields[..13], &expected[..], "trial {}", fields[0]);
        // Each trial's place among its participant's (none for an unknown participant).
        let (index, first) = (fields.remove(13), fields.remove(13));
        assert_eq!(index.is_empty(), fields[4].is_empty(), "trial {}", fields[0]);
        assert!(index.is_empty() || index.parse::<u64>().unwrap() >= 1);
        assert!(
            first == "true" || (first == "false" && index != "1"),
            "{first} at {index}"
        );
        assert_eq!(fields[9], "", "no end reason: every trial here was won");
        assert_eq!(fields[13], "", "no controller: people's trials");
        assert_eq!(fields[14], "", "nothing rejected");
        assert_eq!(fields[15..19], ["", "", "", ""], "nobody was recruited");
        if fields[0] == live_id {
            assert_eq!(fields[19..21], ["47.5", "23.8"], "the browser's frame report as sent");
            assert!(
                !fields[21].is_empty() && fields[22].len() == 16,
                "its seed and final hash"
            );
            let log: InputLog = serde_json::from_str(&fields[23]).unwrap();
            let fixture: TrialRecord =
                serde_json::from_str(include_str!("../../tests/fixtures/won-varying-number-n30.json")).unwrap();
            assert_eq!(log, fixture.input, "the input log comes back exactly");
        } else {
            assert_eq!(fields[19..21], ["", ""], "imported trials have no frame report");
            assert_eq!(
                fields[21..24],
                ["", "", ""],
                "imported trials have no seed, final hash or input log"
            );
        }
        // Identifiers no spreadsheet can take for a number, a date or a formula.
        // (Empty: an imported trial of unknown participant.)
        assert!(
            fields[4].starts_with("live:")
                || fields[4].starts_with("imported:")
                || (fields[1] == "imported" && fields[4].is_empty())
        );
        assert!(
            !fields[4].contains(&participant),
            "the participant id is the cookie: never published"
        );
        seen += 1;
    }
    assert_eq!(seen, stored.len(), "every trial, once");
    // 2013's `#NAME?` (167 rows) and empty (2) values are nobody in particular: no
    // participant, rather than one shared by all of them.
    let unknown = stored
        .values()
        .filter(|f| f[1] == "imported" && f[4].is_empty())
        .count();
    assert_eq!(unknown, 169, "imported trials of unknown participant");
    assert!(!stored
        .values()
        .any(|f| f[4] == "imported:#NAME?" || f[4] == "imported:"));
}

#[tokio::test]
async fn the_json_lines_download_and_only_mine_agree_with_the_database() {
    let server = server_with_2013_data();
    let browser = Browser::consented(&server).await;
    let live_id = submit_won_trial(&browser, &server).await;

    let body = browser
        .http
        .get(server.url("/results/varying-number/trials.jsonl"))
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    let lines: Vec<Value> = body.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 3417 + 1);
    assert!(lines.iter().all(|l| l["game"] == "varying-number"));
    let live: Vec<&Value> = lines.iter().filter(|l| l["origin"] == "live").collect();
    assert_eq!(live.len(), 1);
    assert_eq!(live[0]["trial_id"], live_id.as_str());
    assert_eq!(live[0]["parameter"], 30);
    assert_eq!(live[0]["completion_ticks"], 3103);
    assert!(live[0].get("input_log").is_none(), "no logs unless asked");
    // Sent without a frame report, as by pages from before it: accepted, and null.
    assert_eq!(live[0]["client_ticks_per_second"], Value::Null);
    assert_eq!(live[0]["client_frames_per_second"], Value::Null);
    let participant = browser.cookie("participant").unwrap();
    assert_eq!(
        live[0]["participant"],
        common::published_participant("live", &participant)
    );
    assert!(
        !body.contains(&participant),
        "the participant id is the cookie: never published"
    );

    let mine = json_of(&browser, &server, "/api/results/varying-number?mine=true")
        .await
        .1;
    assert_eq!(mine["counts"]["completed"], 1);
    let bin = mine["levels"].as_array().unwrap().iter().find(|l| l["n"] == 1).unwrap();
    assert_eq!(bin["label"], "20–49");
    assert!((bin["mean"].as_f64().unwrap() - 3103.0 / 60.0).abs() < 1e-9);
    let (_, page) = browser.get(&server, "/results/varying-number").await;
    assert!(page.contains("class=\"mine\""), "my trial is marked on the plots");
    let other = Browser::consented(&server).await;
    let theirs = json_of(&other, &server, "/api/results/varying-number?mine=true")
        .await
        .1;
    assert_eq!(theirs["counts"]["completed"], 0, "someone else's 'mine' is empty");
}

#[tokio::test]
async fn the_index_and_the_data_dictionary_list_everything() {
    let server = server_with_2013_data();
    let browser = Browser::consented(&server).await;
    let (status, page) = browser.get(&server, "/results").await;
    assert_eq!(status, StatusCode::OK);
    for game in swarm_core::games::all() {
        assert!(page.contains(&format!("href=\"/results/{}\"", game.name)));
    }
    assert!(
        page.contains("<td class=\"num\">3644</td>"),
        "robot positioning's imported trials"
    );
    let (_, landing) = browser.get(&server, "/").await;
    assert!(
        landing.contains("<a href=\"/results\">Results</a>"),
        "every page's header leads to the results"
    );
    for game in swarm_core::games::all() {
        assert!(
            landing.contains(&format!("href=\"/results/{}\"", game.name)),
            "a card links its results"
        );
    }
    let (status, page) = browser.get(&server, "/results/columns").await;
    assert_eq!(status, StatusCode::OK);
    for column in ["trial_id", "participant", "completion_seconds", "input_log"] {
        assert!(page.contains(&format!("<code>{column}</code>")));
    }
}

#[tokio::test]
async fn the_in_memory_counts_agree_with_sql_and_follow_new_trials() {
    let server = server_with_2013_data();
    let browser = Browser::consented(&server).await;
    // Without dates the numbers come from each server's in-memory counts; any date range
    // makes them come from SQL. Over all days the two must agree exactly.
    let numbers = |r: &Value| {
        json!([
            r["counts"],
            r["levels"],
            r["anova"],
            r["welch"],
            r["kruskal_wallis"],
            r["trend"]
        ])
    };
    for game in ["varying-number", "varying-visualization", "robot-positioning"] {
        for q in ["", "cutoff=350", "source=imported"] {
            let cached = json_of(&browser, &server, &format!("/api/results/{game}?{q}")).await.1;
            let sql = json_of(&browser, &server, &format!("/api/results/{game}?{q}&from=2000-01-01"))
                .await
                .1;
            assert_eq!(numbers(&cached), numbers(&sql), "{game}?{q}");
        }
    }
    // A new trial shows at once (read by rowid), as does an update (the epoch).
    let before = json_of(&browser, &server, "/api/results/varying-number").await.1;
    assert_eq!(before["counts"]["live"], 0);
    submit_won_trial(&browser, &server).await;
    let after = json_of(&browser, &server, "/api/results/varying-number").await.1;
    assert_eq!(after["counts"]["live"], 1);
    assert_eq!(
        after["counts"]["analysed"],
        before["counts"]["analysed"].as_u64().unwrap() + 1
    );
    let (status, _) = browser.get(&server, "/healthz").await;
    assert_eq!(status, StatusCode::OK);
}

#[tokio::test]
async fn an_anova_of_groups_whose_times_do_not_vary_says_it_cannot_be_computed() {
    // Two levels of "Varying number", each played twice in the same time by different
    // people (an import, so no replay is needed): the groups differ, nothing varies within.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("constant.csv");
    let mut rows = String::from("Task,Mode,Participant,Run time,Created at,Robot count,\n");
    for (participant, seconds, robots) in [("p1", 20.0, 10), ("p2", 20.0, 10), ("p3", 40.0, 400), ("p4", 40.0, 400)] {
        rows.push_str(&format!(
            "maze_positioning,default,participant-{participant}-abcdefgh,{seconds:.1},2013-09-20 10:00:00 UTC,{robots},UA\n"
        ));
    }
    std::fs::write(&file, rows).unwrap();
    let server = Server::start_with_args(&["--import-legacy", file.to_str().unwrap()]);
    let browser = Browser::consented(&server).await;
    let (status, page) = browser.get(&server, "/results/varying-number").await;
    assert_eq!(status, StatusCode::OK);
    assert!(
        page.contains("The ANOVA cannot be computed: the times do not vary within any group"),
        "{page}"
    );
    assert!(
        !page.contains("0.00e0") && !page.contains('∞'),
        "no F = ∞, no p = 0: {page}"
    );
    assert!(page.contains("Welch's ANOVA: needs two groups with at least two different times each."));
}
