//! Every started trial accounted for: a seeded set of "Robot positioning" trials played
//! through the real HTTP API at three levels, with known counts of every way a trial ends
//! (won, the time limit, idle, left, an old record without an end reason, rejected by the
//! replay, never reported, still running), must come back as the results page's attrition
//! table, in its JSON and in the downloads, with the chi-square test of finishing against
//! the level computed here independently. Runs on SQLite and, with SWARM_TEST_POSTGRES_URL,
//! on PostgreSQL.

mod common;

use common::{submit_record, won_fixture, Browser, Server};
use reqwest::StatusCode;
use serde_json::{json, Value};
use swarm_core::input::{InputRun, Keys};
use swarm_core::record::EndReason;

const GAME: &str = "robot-positioning";

/// How one start of the test ends.
#[derive(Clone, Copy, Debug)]
enum Play {
    Won,
    TimeLimit,
    Idle,
    /// Idle, from a record that states no end reason (a client from before them).
    IdleUnstated,
    Left,
    /// Idle, then its end reason erased: a trial verified before end reasons were stored.
    ReasonNotRecorded,
    /// A won record two ticks faster than its log: rejected by the replay.
    Forged,
    /// No record, started two hours ago.
    NeverReported,
    /// No record, started a minute ago.
    Running,
}

/// The test's trials: per level, how many end each way.
const PLAN: [(u32, &[(Play, usize)]); 3] = [
    (
        1,
        &[
            (Play::Won, 20),
            (Play::Left, 1),
            (Play::NeverReported, 1),
            (Play::Forged, 1),
            (Play::Running, 1),
        ],
    ),
    (
        2,
        &[
            (Play::Left, 5),
            (Play::Idle, 3),
            (Play::TimeLimit, 1),
            (Play::NeverReported, 2),
            (Play::Running, 1),
        ],
    ),
    (
        3,
        &[
            (Play::Left, 4),
            (Play::Idle, 2),
            (Play::IdleUnstated, 1),
            (Play::ReasonNotRecorded, 1),
            (Play::NeverReported, 3),
        ],
    ),
];

/// A time as the server stores it, `minutes` before now.
fn minutes_ago(minutes: i64) -> String {
    let f = time::macros::format_description!("[year]-[month]-[day]T[hour]:[minute]:[second].[subsecond digits:3]Z");
    (time::OffsetDateTime::now_utc() - time::Duration::minutes(minutes))
        .format(&f)
        .unwrap()
}

/// Test-only writes behind the server's back: a start's time, or a stored trial's end reason.
async fn write(server: &Server, sql: &str, value: Option<&str>, id: &str) {
    let pool = server.db_writer().await;
    sqlx::query(sqlx::AssertSqlSafe(sql.to_owned()))
        .bind(value)
        .bind(id)
        .execute(&pool)
        .await
        .unwrap();
    pool.close().await;
}

/// Starts a trial at `level` for a participant of its own (each participant's level is
/// held until won: one browser per start) and ends it as `play` says.
async fn play(server: &Server, game: &str, level: u32, play: Play) {
    let browser = Browser::consented(server).await;
    let a = server.assign_level(&browser, game, &json!(level)).await;
    let id = a["trial_id"].as_str().unwrap().to_owned();
    let abandoned = |reason: Option<EndReason>| {
        let mut r = common::abandoned_record(&a, vec![InputRun::keys(30, Keys::LEFT)]);
        r.end_reason = reason;
        serde_json::to_value(r).unwrap()
    };
    let record = match play {
        Play::Won | Play::Forged => {
            let fixture = if game == GAME {
                "robot-positioning-n1"
            } else {
                "varying-number-n30"
            };
            let mut r = won_fixture(fixture);
            r["seed"] = a["seed"].clone();
            if let Play::Forged = play {
                r["completion_ticks"] = json!(r["completion_ticks"].as_u64().unwrap() - 2);
            }
            r
        }
        Play::TimeLimit => {
            // Pushing up against the wall for the whole limit: two robots reach no goal so.
            let limit = swarm_core::games::find(game).unwrap().max_ticks;
            let mut r = common::left_record(&a, vec![InputRun::keys(limit, Keys::UP)]);
            r.end_reason = Some(EndReason::TimeLimit);
            serde_json::to_value(r).unwrap()
        }
        Play::Idle | Play::ReasonNotRecorded => abandoned(Some(EndReason::Idle)),
        Play::IdleUnstated => abandoned(None),
        Play::Left => serde_json::to_value(common::left_record(&a, vec![InputRun::keys(20, Keys::RIGHT)])).unwrap(),
        Play::NeverReported | Play::Running => {
            let at = minutes_ago(if let Play::Running = play { 1 } else { 120 });
            write(
                server,
                "UPDATE trial_assignments SET created_at = $1 WHERE trial_id = $2",
                Some(&at),
                &id,
            )
            .await;
            return;
        }
    };
    submit_record(&browser, server, &a, &record).await;
    let verdict = browser.await_verdict(server, &id).await;
    let expected = match play {
        Play::Won => ("verified", Value::Null),
        Play::Forged => ("rejected", Value::Null),
        Play::TimeLimit => ("verified", json!("time-limit")),
        Play::Left => ("verified", json!("left")),
        _ => ("verified", json!("idle")),
    };
    assert_eq!(
        (verdict["status"].as_str().unwrap(), verdict["end_reason"].clone()),
        expected,
        "{play:?}: {verdict}"
    );
    if let Play::ReasonNotRecorded = play {
        write(server, "UPDATE trials SET end_reason = $1 WHERE id = $2", None, &id).await;
    }
}

async fn json_of(browser: &Browser, server: &Server, path: &str) -> Value {
    let response = browser.http.get(server.url(path)).send().await.unwrap();
    assert_eq!(response.status(), StatusCode::OK, "{path}");
    response.json().await.unwrap()
}

const COLUMNS: [&str; 11] = [
    "label",
    "assigned",
    "won",
    "time_limit",
    "idle",
    "left",
    "reason_not_recorded",
    "rejected",
    "pending",
    "never_reported",
    "running",
];

/// The attrition rows (levels with starts, then the total) as text, for the test's output.
fn printed(attrition: &Value) -> String {
    let rows = attrition["levels"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["assigned"] != 0);
    let mut out = COLUMNS.join("  ") + "\n";
    for row in rows.chain([&attrition["total"]]) {
        let cell = |c: &str| {
            let text = match &row[c] {
                Value::String(s) => s.clone(),
                v => v.to_string(),
            };
            format!("{text:>width$}", width = c.len())
        };
        out += &(COLUMNS.map(cell).join("  ") + "\n");
    }
    out
}

/// Pearson's X² of a contingency table from its definition, Σ (O − E)² / E with
/// E = row total · column total / N, over the rows and columns that have counts.
fn pearson(table: &[[u64; 2]]) -> (f64, u64) {
    let rows: Vec<&[u64; 2]> = table.iter().filter(|r| r[0] + r[1] > 0).collect();
    let n: u64 = rows.iter().map(|r| r[0] + r[1]).sum();
    let columns = [0, 1].map(|j| rows.iter().map(|r| r[j]).sum::<u64>());
    let mut x2 = 0.0;
    for r in &rows {
        for j in 0..2 {
            let expected = (r[0] + r[1]) as f64 * columns[j] as f64 / n as f64;
            x2 += (r[j] as f64 - expected).powi(2) / expected;
        }
    }
    (x2, n)
}

#[tokio::test]
async fn every_start_is_counted_by_how_it_ended_and_finishing_is_tested_against_the_level() {
    let server = Server::start();
    for (level, plays) in PLAN {
        for (how, times) in plays {
            for _ in 0..*times {
                play(&server, GAME, level, *how).await;
            }
        }
    }
    let browser = Browser::consented(&server).await;
    let report = json_of(&browser, &server, &format!("/api/results/{GAME}")).await;
    let attrition = &report["attrition"];
    println!(
        "attrition of {GAME} on {} (never reported after {} minutes):\n{}",
        common::store_name(),
        attrition["never_reported_after_minutes"],
        printed(attrition)
    );
    let row = |i: usize| -> Vec<u64> {
        let r = &attrition["levels"][i];
        COLUMNS[1..].iter().map(|c| r[c].as_u64().unwrap()).collect()
    };
    //                assigned won limit idle left unrec rejected pending never running
    assert_eq!(row(0), [24, 20, 0, 0, 1, 0, 1, 0, 1, 1], "level 1");
    assert_eq!(row(1), [12, 0, 1, 3, 5, 0, 0, 0, 2, 1], "level 2");
    assert_eq!(row(2), [11, 0, 0, 3, 4, 1, 0, 0, 3, 0], "level 3");
    for i in 3..10 {
        assert_eq!(row(i)[0], 0, "level {}: no starts", i + 1);
    }
    let total: Vec<u64> = COLUMNS[1..]
        .iter()
        .map(|c| attrition["total"][c].as_u64().unwrap())
        .collect();
    assert_eq!(total, [47, 20, 1, 6, 10, 1, 1, 0, 6, 2]);
    assert_eq!(attrition["never_reported_after_minutes"], 60);

    // Finished (won) against not finished (time limit, idle, left, no reason, never
    // reported): [[20, 2], [0, 11], [0, 11]]. Every expected count is at least 5 (10, 12;
    // 5, 6; 5, 6), so Cochran's rule holds. X² = 110/3 by hand, and with df = 2 the χ²
    // survival function is exp(−x/2): p = exp(−55/3) = 1.0912757e-8 (mpmath: 1 −
    // gammainc(1, 55/3), which scipy.stats.chi2.sf(110/3, 2) computes too).
    let (x2, n) = pearson(&[[20, 2], [0, 11], [0, 11]]);
    assert!((x2 - 110.0 / 3.0).abs() < 1e-12, "{x2}");
    let test = &attrition["finishing_test"];
    println!(
        "finished against not finished: X² = {}, df = {}, p = {}, Cramér's V = {}, N = {}, smallest expected {}, Cochran's rule {}",
        test["statistic"], test["df"], test["p"], test["cramers_v"], test["n"], test["min_expected"],
        if test["cochran_satisfied"] == true { "holds" } else { "broken" }
    );
    let close = |key: &str, want: f64| {
        let got = test[key].as_f64().unwrap();
        assert!((got - want).abs() <= 1e-9 * want.abs(), "{key}: {got} against {want}");
    };
    close("statistic", x2);
    close("p", (-x2 / 2.0).exp());
    close("p", 1.091_275_734_649_12e-8);
    close("cramers_v", (x2 / n as f64).sqrt());
    assert_eq!(
        (test["df"].clone(), test["n"].clone(), test["groups_used"].clone()),
        (json!(2), json!(44), json!(3))
    );
    assert_eq!(test["cochran_satisfied"], true);
    close("min_expected", 5.0);
    assert_eq!(attrition["finishing"], "depends");

    // The page: the table (with the column for records without an end reason, as one
    // exists) and what the test says.
    let (status, page) = browser.get(&server, &format!("/results/{GAME}")).await;
    assert_eq!(status, StatusCode::OK);
    assert!(page.contains("Trials started here by people, per number of robots, by how they ended"));
    assert!(page.contains("<th scope=\"col\">Abandoned, reason not recorded</th>"));
    let level_1 = "<tr><th scope=\"row\">1</th><td class=\"num\">24</td><td class=\"num\">20</td>";
    assert!(page.contains(level_1), "the row of level 1");
    assert!(page.contains("<tfoot><tr><th scope=\"row\">all</th><td class=\"num\">47</td>"));
    assert!(
        page.contains(
            "Pearson's χ² = 36.667, df = 2, p &lt; 0.0001 (1.09e-8), Cramér's V = 0.913 (N = 44 trials in 3 groups)"
        ),
        "the test's figures"
    );
    assert!(page.contains("Finishing depends on the level:"));
    assert!(page.contains("compare different kinds of players"));
    assert!(page.contains("no record 60 minutes after the start"));

    // The same numbers by SQL (a date range, on the day of the start) as from the
    // in-memory tables; bins merge the groups; "only mine" is one start; imported trials
    // have none.
    let by_sql = json_of(&browser, &server, &format!("/api/results/{GAME}?from=2000-01-01")).await;
    assert_eq!(by_sql["attrition"], report["attrition"], "the two paths agree");
    let merged = json_of(&browser, &server, &format!("/api/results/{GAME}?bins=1,2,10")).await;
    let assigned: Vec<&Value> = merged["attrition"]["levels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| &r["assigned"])
        .collect();
    assert_eq!(assigned, [&json!(24), &json!(23)]);
    let future = json_of(&browser, &server, &format!("/api/results/{GAME}?from=2999-01-01")).await;
    assert_eq!(future["attrition"]["total"]["assigned"], 0);
    let mine = json_of(&browser, &server, &format!("/api/results/{GAME}?mine=true")).await;
    assert_eq!(
        mine["attrition"]["total"]["assigned"], 0,
        "this browser started nothing"
    );
    let imported = json_of(&browser, &server, &format!("/api/results/{GAME}?source=imported")).await;
    assert!(imported["attrition"].is_null());
    let (_, page) = browser.get(&server, &format!("/results/{GAME}?source=imported")).await;
    assert!(page.contains("have no record of their starts"));

    // The downloads carry each trial's end reason.
    let (_, csv) = browser
        .get(&server, &format!("/results/{GAME}/trials.csv?status=all"))
        .await;
    let mut reader = csv::ReaderBuilder::new().from_reader(csv.as_bytes());
    let at = reader
        .headers()
        .unwrap()
        .iter()
        .position(|h| h == "end_reason")
        .unwrap();
    let mut reasons: Vec<String> = reader.records().map(|r| r.unwrap()[at].to_owned()).collect();
    reasons.sort();
    let count = |r: &str| reasons.iter().filter(|x| *x == r).count();
    assert_eq!(
        (count(""), count("idle"), count("left"), count("time-limit")),
        (20 + 1 + 1, 6, 10, 1),
        "wins, the forged win and the one without a reason; {reasons:?}"
    );
    let (_, jsonl) = browser.get(&server, &format!("/results/{GAME}/trials.jsonl")).await;
    for line in jsonl.lines().map(|l| serde_json::from_str::<Value>(l).unwrap()) {
        if line["outcome"] == "won" {
            assert!(line["end_reason"].is_null(), "{line}");
        }
    }
}

#[tokio::test]
async fn too_few_trials_for_the_test_are_said_to_be_too_few() {
    let server = Server::start();
    // Varying number: 2 wins at N = 30, a trial left at N = 1, one never reported at N = 3.
    play(&server, "varying-number", 30, Play::Won).await;
    play(&server, "varying-number", 30, Play::Won).await;
    play(&server, "varying-number", 1, Play::Left).await;
    play(&server, "varying-number", 3, Play::NeverReported).await;
    let browser = Browser::consented(&server).await;
    let report = json_of(&browser, &server, "/api/results/varying-number").await;
    let attrition = &report["attrition"];
    println!("attrition of varying-number:\n{}", printed(attrition));
    let test = &attrition["finishing_test"];
    assert_eq!(test["cochran_satisfied"], false, "{test}");
    assert_eq!(attrition["finishing"], "expected-counts-too-small");
    // [[0, 1], [0, 1], [2, 0]] in the bins 1, 2–4 and 20–49: X² = 4, df = 2.
    let (x2, _) = pearson(&[[0, 1], [0, 1], [2, 0]]);
    assert!((test["statistic"].as_f64().unwrap() - x2).abs() < 1e-12);
    let (_, page) = browser.get(&server, "/results/varying-number").await;
    assert!(
        page.contains("Expected counts are too small for the test: 6 of 6 cells"),
        "{page}"
    );
    assert!(page.contains("<th scope=\"row\">20–49</th><td class=\"num\">2</td><td class=\"num\">2</td>"));
    assert!(!page.contains("Finishing depends on the level"));
}
