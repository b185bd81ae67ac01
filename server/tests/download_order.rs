//! The downloads without a sort (issue 32: a million trials in bounded memory): each row's
//! place among its participant's trials (`participant_trial_index`, `first_at_level`),
//! now counted per row (`crate::trials::analysable::place_columns`), equals what the window
//! over every trial gave before, on a store of interleaved participants, levels, statuses,
//! origins, ties and missing starts, beside the imported 2013 trials; and the rows come in
//! the documented order, stored time then id (docs/data-dictionary.md).

mod common;

use std::collections::HashMap;

use common::{Browser, Server};
use sqlx::Row;

/// The window the downloads ranked by until issue 32 (`ranked` in analysable.rs), over
/// every trial of the game: each trial's id, index and first-at-level flag.
const WINDOW: &str = "SELECT r.id, \
    CASE WHEN r.participant IS NULL THEN NULL ELSE \
    ROW_NUMBER() OVER (PARTITION BY r.origin, r.participant, r.game ORDER BY r.started_at NULLS FIRST, r.created_at, r.id) END AS idx, \
    CAST(CASE WHEN r.analysable = 0 THEN 0 WHEN r.participant IS NULL THEN 1 \
    WHEN ROW_NUMBER() OVER (PARTITION BY r.origin, r.participant, r.game, r.variant, r.parameter, r.analysable \
    ORDER BY r.started_at NULLS FIRST, r.created_at, r.id) = 1 THEN 1 ELSE 0 END AS BIGINT) AS first \
    FROM (SELECT v.*, CASE WHEN v.status IN ('verified', 'imported') THEN 1 ELSE 0 END AS analysable \
    FROM (SELECT * FROM analysis_trials WHERE game = 'varying-number') v) r";

#[tokio::test]
async fn each_rows_place_among_its_participants_trials_is_the_windows_and_rows_come_oldest_first() {
    let server = Server::start_with_args(&["--import-legacy", &common::legacy_file().display().to_string()]);
    let browser = Browser::consented(&server).await;
    // A real verified win beside the rows written behind the server's back.
    server
        .genuine_win(&browser, "varying-number-n30", Some(common::fresh_seed()))
        .await;
    let db = server.db_writer().await;
    let participants = ["p-a", "p-b", "p-c"];
    for p in participants {
        sqlx::query("INSERT INTO participants (id, created_at, consented_at) VALUES ($1, $2, $2)")
            .bind(format!("00000000-0000-4000-8000-{p}"))
            .bind("2026-12-13T00:00:00.000Z")
            .execute(&db)
            .await
            .unwrap();
    }
    let statuses = ["verified", "verified", "rejected", "verified", "pending"];
    for i in 0..40u32 {
        let participant = format!("00000000-0000-4000-8000-{}", participants[(i * 7 % 3) as usize]);
        let id = format!("00000000-0000-4000-9000-{:012}", (i * 17) % 40);
        let parameter = ["10", "30", "100"][(i % 3) as usize];
        // Starts out of the stored order (late verdicts), ties (every fifth start shared
        // with the one before) and a few missing (trials stored before starts were kept).
        let started = (i % 11 != 4).then(|| format!("2026-12-14T10:{:02}:00.000Z", (i - i % 5 / 4) * 13 % 60));
        let created = format!("2026-12-14T11:{:02}:00.000Z", (i * 29) % 37);
        let source = if i % 6 == 5 { "ai" } else { "live" };
        let seed = i64::try_from(common::fresh_seed()).unwrap();
        sqlx::query(
            "INSERT INTO trial_assignments (trial_id, participant_id, game, variant, parameter, seed, created_at) \
             VALUES ($1, $2, 'varying-number', 'constant-total-force', $3, $4, $5)",
        )
        .bind(&id)
        .bind(&participant)
        .bind(parameter)
        .bind(seed)
        .bind(started.clone().unwrap_or_else(|| created.clone()))
        .execute(&db)
        .await
        .unwrap();
        sqlx::query(
            "INSERT INTO trials (id, participant_id, game, variant, parameter, seed, outcome, completion_ticks, \
             input_log, source, status, created_at, started_at) \
             VALUES ($1, $2, 'varying-number', 'constant-total-force', $3, $4, $5, $6, '[]', $7, $8, $9, $10)",
        )
        .bind(&id)
        .bind(&participant)
        .bind(parameter)
        .bind(seed)
        .bind(if i % 4 == 3 { "abandoned" } else { "won" })
        .bind(i64::from(1200 + i))
        .bind(source)
        .bind(statuses[(i % 5) as usize])
        .bind(&created)
        .bind(started)
        .execute(&db)
        .await
        .unwrap();
    }

    let expected: HashMap<String, (Option<i64>, i64)> = sqlx::query(WINDOW)
        .fetch_all(&db)
        .await
        .unwrap()
        .iter()
        .map(|row| (row.get("id"), (row.get("idx"), row.get("first"))))
        .collect();
    // `source=all` is live and imported; the automatic controller's come on their own.
    let mut rows = Vec::new();
    for source in ["all", "ai"] {
        let (status, csv) = browser
            .get(
                &server,
                &format!("/results/varying-number/trials.csv?status=all&source={source}"),
            )
            .await;
        assert_eq!(status, reqwest::StatusCode::OK);
        let these = common::csv_rows(&csv);
        // Oldest first: stored time, then id.
        let order: Vec<(&str, &str)> = these
            .iter()
            .map(|r| (r["created_at"].as_str(), r["trial_id"].as_str()))
            .collect();
        let mut sorted = order.clone();
        sorted.sort();
        assert_eq!(order, sorted, "the download's order is stored time, then id");
        rows.extend(these);
    }
    let listed: std::collections::HashSet<&str> = rows.iter().map(|r| r["trial_id"].as_str()).collect();
    let missing: Vec<&String> = expected.keys().filter(|id| !listed.contains(id.as_str())).collect();
    assert_eq!(
        rows.len(),
        expected.len(),
        "every trial of the game, each once: {missing:?}"
    );
    assert!(rows.iter().any(|r| r["origin"] == "imported") && rows.iter().any(|r| r["origin"] == "ai"));
    let mut repeated = 0;
    for row in &rows {
        let (index, first) = expected[&row["trial_id"]];
        let index = index.map_or_else(String::new, |i| i.to_string());
        assert_eq!(
            (row["participant_trial_index"].as_str(), row["first_at_level"].as_str()),
            (index.as_str(), if first == 1 { "true" } else { "false" }),
            "{row:?}"
        );
        repeated += usize::from(index.parse::<i64>().is_ok_and(|i| i > 1));
    }
    assert!(repeated > 20, "participants with many trials: {repeated}");
}
