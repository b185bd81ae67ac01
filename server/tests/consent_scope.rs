//! The server stores only what the consent page names, for as long as it says: the page's
//! list of stored fields covers every column of the tables with participant data in the
//! database a real server made; a study link's ids are held in a cookie until consent and
//! stored only then; the cookies last `--participant-cookie-days`; the rate-limit buckets
//! hold a keyed hash of the address, never the address, and a stale one is deleted on
//! time; `--retention-days` deletes old
//! recruiter ids and user agents. Runs on SQLite and, with SWARM_TEST_POSTGRES_URL, on
//! PostgreSQL.

mod common;

#[path = "../src/stored_data.rs"]
#[allow(dead_code)]
mod stored_data;

use std::collections::BTreeSet;
use std::time::Duration;

use common::{Browser, Server};
use reqwest::StatusCode;
use sqlx::AnyPool;

const PID: &str = "5f1e2d3c4b5a69788796a5b4";
const STUDY: &str = "60aabbccddeeff0011223344";

fn postgres(server: &Server) -> bool {
    server.database_url.starts_with("postgres")
}

/// The columns of `table` in the server's database, as `table.column`.
async fn columns(server: &Server, pool: &AnyPool, table: &str) -> Vec<String> {
    let sql = if postgres(server) {
        "SELECT column_name::text FROM information_schema.columns WHERE table_schema = current_schema() \
         AND table_name = $1"
    } else {
        "SELECT name FROM pragma_table_info($1)"
    };
    let rows: Vec<(String,)> = sqlx::query_as(sql).bind(table).fetch_all(pool).await.unwrap();
    rows.into_iter().map(|(c,)| format!("{table}.{c}")).collect()
}

/// The tables (not views) that have a `participant_id` column.
async fn tables_naming_participants(server: &Server, pool: &AnyPool) -> Vec<String> {
    let sql = if postgres(server) {
        "SELECT c.table_name::text FROM information_schema.columns c JOIN information_schema.tables t \
         ON t.table_schema = c.table_schema AND t.table_name = c.table_name \
         WHERE c.table_schema = current_schema() AND c.column_name = 'participant_id' AND t.table_type = 'BASE TABLE'"
    } else {
        "SELECT m.name FROM sqlite_master m, pragma_table_info(m.name) p \
         WHERE m.type = 'table' AND p.name = 'participant_id'"
    };
    let rows: Vec<(String,)> = sqlx::query_as(sql).fetch_all(pool).await.unwrap();
    rows.into_iter().map(|(t,)| t).collect()
}

#[tokio::test]
async fn the_consent_page_names_every_stored_column() {
    let server = Server::start_with_args(&["--contact", "study@example.org"]);
    let pool = server.db().await;
    let named: BTreeSet<&str> = stored_data::STORED
        .iter()
        .flat_map(|f| f.columns.iter().copied())
        .collect();
    let technical: BTreeSet<&str> = stored_data::NOT_PERSONAL.iter().copied().collect();
    assert_eq!(
        named.intersection(&technical).count(),
        0,
        "a column is either named or not personal"
    );
    for table in tables_naming_participants(&server, &pool).await {
        assert!(
            stored_data::PARTICIPANT_TABLES.contains(&table.as_str()),
            "table {table} holds participant ids but is not in stored_data::PARTICIPANT_TABLES"
        );
    }
    let mut in_store = BTreeSet::new();
    for table in stored_data::PARTICIPANT_TABLES {
        let found = columns(&server, &pool, table).await;
        assert!(!found.is_empty(), "no table {table} on {}", common::store_name());
        in_store.extend(found);
    }
    for column in &in_store {
        assert!(
            named.contains(column.as_str()) || technical.contains(column.as_str()),
            "{column} is stored but neither named on the consent page nor listed as not personal \
             (server/src/stored_data.rs), on {}",
            common::store_name()
        );
    }
    for column in named.iter().chain(&technical) {
        assert!(in_store.contains(*column), "{column} is listed but not stored");
    }
    pool.close().await;

    // The page shows every field, with its columns, the contact and the participant's page.
    let (status, page) = Browser::new(&server).get(&server, "/consent").await;
    assert_eq!(status, StatusCode::OK);
    for field in stored_data::STORED {
        assert!(
            page.contains(&format!("data-columns=\"{}\"", field.columns.join(" "))),
            "{page}"
        );
        let first_words: String = field.what.split(' ').take(6).collect::<Vec<_>>().join(" ");
        assert!(page.contains(&first_words), "{first_words:?} missing: {page}");
    }
    assert!(page.contains("study@example.org"), "{page}");
    assert!(page.contains("href=\"/my-data\""), "{page}");
    assert!(
        page.contains("Deleted within 3 minutes."),
        "the hashed addresses: {page}"
    );
    assert!(
        page.contains("the cookie with your browser's id lasts 365 days"),
        "{page}"
    );
    assert!(!page.contains("Deleted after"), "no retention set: {page}");
}

async fn recruitments(server: &Server) -> Vec<(String, String)> {
    let pool = server.db().await;
    let rows = sqlx::query_as("SELECT participant_id, external_id FROM recruitments ORDER BY first_seen_at")
        .fetch_all(&pool)
        .await
        .unwrap();
    pool.close().await;
    rows
}

#[tokio::test]
async fn recruiter_ids_are_stored_only_once_consent_is_given() {
    let server = Server::start();
    let link = format!("/?PROLIFIC_PID={PID}&STUDY_ID={STUDY}");

    // A visitor who never consents: nothing of the link in the store.
    let passer_by = Browser::new(&server);
    let arrived = passer_by.http.get(server.url(&link)).send().await.unwrap();
    assert_eq!(arrived.status(), StatusCode::OK);
    let held = common::set_cookie(&arrived, "referral").expect("the link's ids are held in a cookie");
    assert!(
        held.contains("Max-Age=3600") && held.contains("HttpOnly") && held.contains("SameSite=Lax"),
        "{held}"
    );
    let participant = common::set_cookie(&arrived, "participant").unwrap();
    assert!(
        participant.contains(&format!("Max-Age={}", 365 * 24 * 3600)),
        "{participant}"
    );
    let (_, consent) = passer_by.get(&server, "/consent").await;
    assert!(consent.contains("Recruited through Prolific"), "{consent}");
    let (status, _) = passer_by.get(&server, "/play/robot-positioning").await;
    assert_eq!(status, StatusCode::SEE_OTHER);
    assert_eq!(recruitments(&server).await, [], "on {}", common::store_name());

    // The same visitor accepts: the held ids are stored with them and the cookie cleared.
    let accepted = passer_by.accept_consent(&server).await;
    let cleared = common::set_cookie(&accepted, "referral").expect("the held cookie is cleared");
    assert!(cleared.contains("Max-Age=0"), "{cleared}");
    let consent_cookie = common::set_cookie(&accepted, "consent").unwrap();
    assert!(
        consent_cookie.contains(&format!("Max-Age={}", 365 * 24 * 3600)),
        "{consent_cookie}"
    );
    let id = passer_by.cookie("participant").unwrap();
    assert_eq!(recruitments(&server).await, [(id.clone(), PID.to_owned())]);

    // Once consented, a link is stored at once and sets no cookie.
    let again = passer_by
        .http
        .get(server.url(&format!("{link}&SESSION_ID=s2")))
        .send()
        .await
        .unwrap();
    assert_eq!(common::set_cookie(&again, "referral"), None);
    assert_eq!(recruitments(&server).await.len(), 2);
}

#[tokio::test]
async fn the_cookies_last_as_the_setting_says() {
    let server = Server::start_with_args(&["--participant-cookie-days", "30"]);
    let browser = Browser::new(&server);
    let first = browser.http.get(server.url("/")).send().await.unwrap();
    let participant = common::set_cookie(&first, "participant").unwrap();
    assert!(
        participant.contains(&format!("Max-Age={}", 30 * 24 * 3600)),
        "{participant}"
    );
    let accepted = browser.accept_consent(&server).await;
    let consent = common::set_cookie(&accepted, "consent").unwrap();
    assert!(consent.contains(&format!("Max-Age={}", 30 * 24 * 3600)), "{consent}");
    let (_, page) = browser.get(&server, "/consent").await;
    assert!(page.contains("lasts 30 days"), "{page}");
}

#[tokio::test]
async fn rate_limits_keep_no_address() {
    let server = Server::start_with_args(&["--rate-limit-address", "600", "--rate-limit-participant", "600"]);
    let browser = Browser::consented(&server).await;
    for _ in 0..3 {
        let (status, _) = browser.get(&server, "/").await;
        assert_eq!(status, StatusCode::OK);
    }
    let pool = server.db().await;
    let buckets: Vec<(String,)> = sqlx::query_as("SELECT bucket FROM rate_limit_buckets")
        .fetch_all(&pool)
        .await
        .unwrap();
    pool.close().await;
    if postgres(&server) {
        let addresses: Vec<&str> = buckets.iter().filter_map(|(b,)| b.strip_prefix("address:")).collect();
        assert_eq!(addresses.len(), 1, "{buckets:?}");
        assert!(
            addresses[0].len() == 32 && addresses[0].bytes().all(|b| b.is_ascii_hexdigit()),
            "a keyed hash: {buckets:?}"
        );
        assert!(buckets.iter().all(|(b,)| !b.contains("127.0.0.1")), "{buckets:?}");

        // A second server on the store reads the same key: one address, one bucket.
        let second = Server::start_on_database(
            &server.database_url,
            &["--rate-limit-address", "600", "--rate-limit-participant", "600"],
        );
        let (status, _) = Browser::new(&second).get(&second, "/").await;
        assert_eq!(status, StatusCode::OK);
        let pool = server.db().await;
        let (addresses,): (i64,) =
            sqlx::query_as("SELECT COUNT(*) FROM rate_limit_buckets WHERE bucket LIKE 'address:%'")
                .fetch_one(&pool)
                .await
                .unwrap();
        pool.close().await;
        assert_eq!(addresses, 1, "the servers share one key");

        // A bucket past its window is deleted on time, with no traffic at all.
        let pool = server.db_writer().await;
        sqlx::query(
            "INSERT INTO rate_limit_buckets (bucket, tokens, at_ms, allowed) VALUES ('address:stale', 1, 0, 1)",
        )
        .execute(&pool)
        .await
        .unwrap();
        let started = std::time::Instant::now();
        loop {
            let (left,): (i64,) =
                sqlx::query_as("SELECT COUNT(*) FROM rate_limit_buckets WHERE bucket = 'address:stale'")
                    .fetch_one(&pool)
                    .await
                    .unwrap();
            if left == 0 {
                break;
            }
            assert!(
                started.elapsed() < Duration::from_secs(45),
                "a stale bucket outlived the 30 s prune"
            );
            tokio::time::sleep(Duration::from_millis(250)).await;
        }
        pool.close().await;
    } else {
        assert_eq!(buckets, [], "a SQLite server keeps its buckets in memory");
    }
}

#[tokio::test]
async fn retention_deletes_old_recruiter_ids_and_user_agents() {
    let server = Server::start();
    let old = Browser::consented(&server).await;
    let recent = Browser::consented(&server).await;
    for (browser, pid) in [(&old, PID), (&recent, "6a0b1c2d3e4f5a6b7c8d9e0f")] {
        let (status, _) = browser
            .get(&server, &format!("/?PROLIFIC_PID={pid}&STUDY_ID={STUDY}"))
            .await;
        assert_eq!(status, StatusCode::OK);
    }
    let old_trial = server.genuine_win(&old, "varying-number-n30", Some(201)).await;
    let recent_trial = server.genuine_win(&recent, "varying-number-n30", Some(202)).await;
    let old_id = old.cookie("participant").unwrap();
    let pool = server.db_writer().await;
    for sql in [
        "UPDATE recruitments SET first_seen_at = '2020-01-01T00:00:00.000Z', last_seen_at = '2020-01-01T00:00:00.000Z' \
         WHERE participant_id = $1",
        "UPDATE trials SET created_at = '2020-01-01T00:00:00.000Z' WHERE participant_id = $1",
    ] {
        sqlx::query(sql).bind(&old_id).execute(&pool).await.unwrap();
    }
    pool.close().await;

    let server = server.restart_with_args(&["--retention-days", "30"]);
    let user_agent = |trial: String| {
        let server = &server;
        async move {
            let pool = server.db().await;
            let (ua,): (Option<String>,) = sqlx::query_as("SELECT user_agent FROM trials WHERE id = $1")
                .bind(trial)
                .fetch_one(&pool)
                .await
                .unwrap();
            pool.close().await;
            ua
        }
    };
    let started = std::time::Instant::now();
    while recruitments(&server).await.len() != 1 || user_agent(old_trial.clone()).await.is_some() {
        assert!(
            started.elapsed() < Duration::from_secs(30),
            "retention did not run on {}",
            common::store_name()
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    let recent_id = recent.cookie("participant").unwrap();
    assert_eq!(
        recruitments(&server).await,
        [(recent_id, "6a0b1c2d3e4f5a6b7c8d9e0f".to_owned())]
    );
    assert_eq!(
        user_agent(recent_trial).await.as_deref(),
        Some("swarm-server-tests/1.0")
    );
    let pool = server.db().await;
    let (tied,): (i64,) = sqlx::query_as(
        "SELECT COUNT(*) FROM trial_assignments WHERE recruitment_id IS NOT NULL AND participant_id = $1",
    )
    .bind(&old_id)
    .fetch_one(&pool)
    .await
    .unwrap();
    pool.close().await;
    assert_eq!(tied, 0, "the old trials keep no link to the deleted recruitment");
    let (_, page) = Browser::new(&server).get(&server, "/consent").await;
    assert!(page.contains("Deleted after 30 days, or when you withdraw."), "{page}");
}
