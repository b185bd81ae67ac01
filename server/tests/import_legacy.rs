//! `swarmcontrol import-legacy` (and `serve --import-legacy`) against the real export of
//! the original site, datasets/swarmcontrol-2013/show_results1014.csv: every row read (bare
//! CR line ends, a header naming fewer columns than the rows hold), the exact counts
//! imported and rejected with their reasons and lines, idempotence, values read back from
//! the database, and the unknown participants (`#NAME?`, empty) that the analysis gives no
//! participant, also in a database that held the import before. Repeated and bad rows are
//! counted, not imported; an unreadable or foreign file fails with a clear message.

mod common;

use std::collections::{HashMap, HashSet};
use std::path::Path;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use sqlx::AnyPool;
use sqlx::Row;

/// Runs `swarmcontrol import-legacy FILE --database-url URL`.
fn import(file: &Path, database_url: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_swarmcontrol"))
        .arg("import-legacy")
        .arg(file)
        .args(["--database-url", database_url])
        .env("RUST_LOG", "warn")
        .env_remove("DATABASE_URL")
        .output()
        .expect("run swarmcontrol import-legacy")
}

fn stdout(output: &Output) -> String {
    String::from_utf8(output.stdout.clone()).unwrap()
}

fn stderr(output: &Output) -> String {
    String::from_utf8(output.stderr.clone()).unwrap()
}

/// The number after `label` on its report line, e.g. `rows read:  11941`.
fn reported(report: &str, label: &str) -> u64 {
    let line = report
        .lines()
        .find(|l| l.trim_start().starts_with(label))
        .unwrap_or_else(|| panic!("no {label:?} line in the report:\n{report}"));
    line.trim_start()[label.len()..]
        .split_whitespace()
        .next()
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no number on {line:?}"))
}

/// The (imported, already present) columns of a game's report line.
fn reported_game(report: &str, game_variant: &str) -> (u64, u64) {
    let line = report
        .lines()
        .find(|l| l.trim_start().starts_with(game_variant))
        .unwrap_or_else(|| panic!("no line for {game_variant} in the report:\n{report}"));
    let numbers: Vec<u64> = line.trim_start()[game_variant.len()..]
        .split_whitespace()
        .map(|n| n.parse().unwrap())
        .collect();
    (numbers[0], numbers[1])
}

async fn open(database_url: &str) -> AnyPool {
    common::open_database(database_url).await
}

async fn scalar(pool: &AnyPool, sql: &'static str) -> i64 {
    let (n,): (i64,) = sqlx::query_as(sql).fetch_one(pool).await.unwrap();
    n
}

/// The raw line `n` (1 = header) of the file, split on its bare CRs.
fn raw_line(file: &Path, n: usize) -> String {
    let text = std::fs::read_to_string(file).unwrap();
    text.split('\r').nth(n - 1).unwrap().to_owned()
}

const GAMES: [(&str, &str, i64); 6] = [
    ("varying-number", "constant-total-force", 26),
    ("varying-number", "diameter-force", 3391),
    ("varying-visualization", "original", 1624),
    ("varying-noise", "original", 819),
    ("varying-control", "original", 2432),
    ("robot-positioning", "original", 3644),
];

#[tokio::test]
async fn imports_the_real_export_exactly_once() {
    let file = common::legacy_file();
    let dir = tempfile::tempdir().unwrap();
    // A directory that does not exist yet: db::connect creates it, as for `serve`.
    let database_url = common::fresh_database_url(dir.path(), "data/legacy.db");

    let started = Instant::now();
    let first = import(&file, &database_url);
    let took = started.elapsed();
    let report = stdout(&first);
    assert!(first.status.success(), "import failed: {}\n{report}", stderr(&first));
    // Far less in practice (about 0.5 s for a debug build); generous for loaded CI machines.
    assert!(took < Duration::from_secs(30), "the import took {took:?}");

    // Bare CR line ends were read as lines: 11,941 rows, not one giant row.
    assert_eq!(reported(&report, "rows read:"), 11_941, "{report}");
    assert_eq!(reported(&report, "imported:"), 11_936, "{report}");
    assert_eq!(reported(&report, "already present:"), 0, "{report}");
    assert_eq!(reported(&report, "rejected:"), 5, "{report}");
    assert!(
        report.contains("5  empty task, mode and run time (lines 5974, 5976, 5979, 5986, 6287)"),
        "{report}"
    );
    for (game, variant, n) in GAMES {
        assert_eq!(
            reported_game(&report, &format!("{game} ({variant})")),
            (n as u64, 0),
            "{report}"
        );
    }
    assert!(!report.contains("foraging"), "no forage rows in this export:\n{report}");
    assert!(
        report.contains("note: 169 of the file's rows have an unknown participant"),
        "{report}"
    );

    let pool = open(&database_url).await;
    assert_eq!(scalar(&pool, "SELECT COUNT(*) FROM imported_trials").await, 11_936);
    assert_eq!(
        scalar(&pool, "SELECT COUNT(*) FROM analysis_trials WHERE origin = 'imported'").await,
        11_936
    );
    assert_eq!(
        scalar(
            &pool,
            "SELECT COUNT(*) FROM imported_trials WHERE source = 'swarmcontrol-2013'"
        )
        .await,
        11_936
    );
    // The last data line is line 11,942, the rejected ones are missing.
    assert_eq!(
        scalar(&pool, "SELECT MAX(source_line) FROM imported_trials").await,
        11_942
    );
    assert_eq!(scalar(&pool, "SELECT MIN(source_line) FROM imported_trials").await, 2);
    assert_eq!(
        scalar(
            &pool,
            "SELECT COUNT(*) FROM imported_trials WHERE source_line IN (5974, 5976, 5979, 5986, 6287)"
        )
        .await,
        0
    );
    for (game, variant, n) in GAMES {
        let (count,): (i64,) = sqlx::query_as("SELECT COUNT(*) FROM imported_trials WHERE game = $1 AND variant = $2")
            .bind(game)
            .bind(variant)
            .fetch_one(&pool)
            .await
            .unwrap();
        assert_eq!(count, n, "{game} ({variant})");
    }
    // The 26 older-scaling rows are exactly those before 2013-08-23.
    assert_eq!(
        scalar(
            &pool,
            "SELECT COUNT(*) FROM imported_trials WHERE game = 'varying-number' \
             AND (variant = 'constant-total-force') <> (created_at < '2013-08-23')"
        )
        .await,
        0
    );

    // Participants kept verbatim: 2,917 distinct values, `#NAME?` (several people) and the
    // empty value included; the analysis sees the 2,915 others (below).
    assert_eq!(
        scalar(
            &pool,
            "SELECT COUNT(DISTINCT original_participant) FROM imported_trials"
        )
        .await,
        2_917
    );
    assert_eq!(
        scalar(
            &pool,
            "SELECT COUNT(*) FROM imported_trials WHERE original_participant = '#NAME?'"
        )
        .await,
        167
    );
    assert_eq!(
        scalar(
            &pool,
            "SELECT COUNT(*) FROM imported_trials WHERE original_participant = ''"
        )
        .await,
        2
    );

    assert_unknown_participants_in_the_view(&pool).await;

    // The unnamed seventh column: user agents of the later rows are stored, early rows have none.
    assert_eq!(
        scalar(&pool, "SELECT COUNT(*) FROM imported_trials WHERE user_agent IS NULL").await,
        1_604
    );
    assert_eq!(
        scalar(
            &pool,
            "SELECT MIN(source_line) FROM imported_trials WHERE user_agent IS NOT NULL"
        )
        .await,
        1_606
    );

    // Every timestamp in our format, every parameter in its game's domain shape (checked
    // here rather than in SQL, whose pattern and JSON functions differ between the stores).
    let rows: Vec<(String, String, String)> = sqlx::query_as("SELECT game, parameter, created_at FROM imported_trials")
        .fetch_all(&pool)
        .await
        .unwrap();
    let timestamp_shape = |t: &str| {
        let b = t.as_bytes();
        b.len() == 24
            && t.starts_with("2013-")
            && t.ends_with(".000Z")
            && [4, 7].iter().all(|&i| b[i] == b'-')
            && b[10] == b'T'
            && [13, 16].iter().all(|&i| b[i] == b':')
            && [5, 6, 8, 9, 11, 12, 14, 15, 17, 18]
                .iter()
                .all(|&i| b[i].is_ascii_digit())
    };
    for (game, parameter, created_at) in &rows {
        assert!(timestamp_shape(created_at), "{game}: created_at {created_at:?}");
        let value: serde_json::Value = serde_json::from_str(parameter).unwrap();
        match game.as_str() {
            "varying-number" | "varying-noise" | "robot-positioning" => {
                assert!(value.is_u64(), "{game}: parameter {parameter}")
            }
            "varying-visualization" | "varying-control" => assert!(value.is_string(), "{game}: parameter {parameter}"),
            other => panic!("unexpected game {other}"),
        }
    }
    assert_eq!(rows.len(), 11_936);

    // Spot checks. The first data row, compared with the file's own line 2.
    assert_eq!(
        raw_line(&file, 2),
        "pyramid_building,8.4,1298a14055b8b0e86233f8ee1631da03,243.906,2013-08-07 19:21:22 UTC,8,"
    );
    let first_row = sqlx::query("SELECT * FROM imported_trials WHERE source_line = 2")
        .fetch_one(&pool)
        .await
        .unwrap();
    let text = |name: &str| first_row.try_get::<Option<String>, _>(name).unwrap();
    assert_eq!(text("game").as_deref(), Some("varying-noise"));
    assert_eq!(text("variant").as_deref(), Some("original"));
    assert_eq!(text("parameter").as_deref(), Some("168")); // 20 × 8.4 %
    assert_eq!(text("original_task").as_deref(), Some("pyramid_building"));
    assert_eq!(text("original_mode").as_deref(), Some("8.4"));
    assert_eq!(
        text("original_participant").as_deref(),
        Some("1298a14055b8b0e86233f8ee1631da03")
    );
    assert_eq!(text("original_run_time").as_deref(), Some("243.906"));
    assert_eq!(text("original_created_at").as_deref(), Some("2013-08-07 19:21:22 UTC"));
    assert_eq!(text("original_robot_count").as_deref(), Some("8"));
    assert_eq!(text("user_agent"), None);
    assert_eq!(text("created_at").as_deref(), Some("2013-08-07T19:21:22.000Z"));
    assert_eq!(first_row.try_get::<i64, _>("completion_ticks").unwrap(), 14_634); // 243.906 × 60
    let row_hash = text("row_hash").unwrap();
    assert!(row_hash.len() == 64 && row_hash.bytes().all(|b| b.is_ascii_hexdigit()));
    let id = uuid::Uuid::parse_str(&text("id").unwrap()).unwrap();
    assert_eq!(id.get_version_num(), 5);
    let imported_at = text("imported_at").unwrap();
    assert!(
        imported_at.ends_with('Z') && imported_at.as_str() > "2026",
        "{imported_at}"
    );

    // Line 4, the first maze row: older force scaling, the robot count as parameter.
    let (game, variant, parameter): (String, String, String) =
        sqlx::query_as("SELECT game, variant, parameter FROM imported_trials WHERE source_line = 4")
            .fetch_one(&pool)
            .await
            .unwrap();
    assert_eq!(
        (game.as_str(), variant.as_str(), parameter.as_str()),
        ("varying-number", "constant-total-force", "386")
    );

    // Line 15, the first `mean & variance` row, has our name for the mode.
    assert!(raw_line(&file, 15).starts_with("varying_visualization,mean & variance,726cdc07"));
    let (parameter, mode): (String, String) =
        sqlx::query_as("SELECT parameter, original_mode FROM imported_trials WHERE source_line = 15")
            .fetch_one(&pool)
            .await
            .unwrap();
    assert_eq!(
        (parameter.as_str(), mode.as_str()),
        ("\"mean-variance\"", "mean & variance")
    );
    assert_eq!(
        scalar(
            &pool,
            "SELECT COUNT(*) FROM imported_trials WHERE original_mode = 'mean & variance' \
             AND parameter = '\"mean-variance\"'"
        )
        .await,
        309
    );

    // Every pyramid row with level 2.5 is 50 % noise; levels written without a decimal too.
    assert_eq!(
        scalar(
            &pool,
            "SELECT COUNT(*) FROM imported_trials WHERE original_mode = '2.5'"
        )
        .await,
        5
    );
    assert_eq!(
        scalar(
            &pool,
            "SELECT COUNT(*) FROM imported_trials WHERE original_mode = '2.5' AND parameter <> '50'"
        )
        .await,
        0
    );
    assert_eq!(
        scalar(
            &pool,
            "SELECT COUNT(*) FROM imported_trials WHERE original_mode = '10' AND parameter = '200'"
        )
        .await,
        2
    );

    // Line 1606, the first row with a user agent.
    assert_eq!(
        raw_line(&file, 1606),
        "robot_positioning,default,FN_JclIrOOo0mndjxW17Nw,3.779,2013-09-04 06:58:04 UTC,3,\
         Mozilla/5.0 (X11; Linux x86_64; rv:20.0) Gecko/20100101 Firefox/20.0 Iceweasel/20.0"
    );
    let (ua, parameter, ticks): (String, String, i64) =
        sqlx::query_as("SELECT user_agent, parameter, completion_ticks FROM imported_trials WHERE source_line = 1606")
            .fetch_one(&pool)
            .await
            .unwrap();
    assert_eq!(
        ua,
        "Mozilla/5.0 (X11; Linux x86_64; rv:20.0) Gecko/20100101 Firefox/20.0 Iceweasel/20.0"
    );
    assert_eq!((parameter.as_str(), ticks), ("3", 227)); // 3.779 × 60 = 226.74

    // The last line: a quoted user agent with commas, read without its quotes.
    assert!(raw_line(&file, 11_942).ends_with(",\"Mozilla/5.0 (Windows NT 6.1; WOW64) AppleWebKit/537.36 (KHTML, like Gecko) Chrome/30.0.1599.69 Safari/537.36\""));
    let (ua, controller): (String, String) =
        sqlx::query_as("SELECT user_agent, parameter FROM imported_trials WHERE source_line = 11942")
            .fetch_one(&pool)
            .await
            .unwrap();
    assert_eq!(
        ua,
        "Mozilla/5.0 (Windows NT 6.1; WOW64) AppleWebKit/537.36 (KHTML, like Gecko) Chrome/30.0.1599.69 Safari/537.36"
    );
    assert_eq!(controller, "\"attractive\"");

    let ids_before: Vec<(String,)> = sqlx::query_as("SELECT id FROM imported_trials ORDER BY row_hash")
        .fetch_all(&pool)
        .await
        .unwrap();
    pool.close().await;

    // A second import stores nothing and says why.
    let second = import(&file, &database_url);
    let report = stdout(&second);
    assert!(second.status.success(), "{}", stderr(&second));
    assert_eq!(reported(&report, "rows read:"), 11_941, "{report}");
    assert_eq!(reported(&report, "imported:"), 0, "{report}");
    assert_eq!(reported(&report, "already present:"), 11_936, "{report}");
    assert_eq!(reported(&report, "rejected:"), 5, "{report}");
    for (game, variant, n) in GAMES {
        assert_eq!(
            reported_game(&report, &format!("{game} ({variant})")),
            (0, n as u64),
            "{report}"
        );
    }
    assert!(
        report.contains("note: 169 of the file's rows have an unknown participant"),
        "{report}"
    );
    let pool = open(&database_url).await;
    let ids_after: Vec<(String,)> = sqlx::query_as("SELECT id FROM imported_trials ORDER BY row_hash")
        .fetch_all(&pool)
        .await
        .unwrap();
    assert_eq!(ids_after, ids_before);
    pool.close().await;
}

/// Imported trials per participant as `analysis_trials` (every grouping's source) shows
/// them: the number of participants and the most trials of one.
async fn imported_participants(pool: &AnyPool) -> (i64, i64) {
    let distinct = scalar(
        pool,
        "SELECT COUNT(DISTINCT participant) FROM analysis_trials WHERE origin = 'imported'",
    )
    .await;
    let most = scalar(
        pool,
        "SELECT MAX(n) FROM (SELECT COUNT(*) AS n FROM analysis_trials \
         WHERE origin = 'imported' AND participant IS NOT NULL GROUP BY participant) p",
    )
    .await;
    (distinct, most)
}

/// The fixed view: the 167 `#NAME?` and 2 empty rows have no participant, the 2,915 known
/// values remain, the largest of them a real one (125 trials, where `#NAME?` had 167); the
/// raw values are unchanged.
async fn assert_unknown_participants_in_the_view(pool: &AnyPool) {
    assert_eq!(
        scalar(
            pool,
            "SELECT COUNT(*) FROM analysis_trials WHERE origin = 'imported' AND participant IS NULL"
        )
        .await,
        169
    );
    assert_eq!(
        scalar(
            pool,
            "SELECT COUNT(*) FROM analysis_trials WHERE participant = '#NAME?' OR participant = ''"
        )
        .await,
        0
    );
    assert_eq!(imported_participants(pool).await, (2_915, 125));
    assert_eq!(
        scalar(
            pool,
            "SELECT COUNT(*) FROM analysis_trials a JOIN imported_trials i ON i.id = a.id \
             WHERE (a.participant IS NULL) <> (i.original_participant IN ('', '#NAME?'))"
        )
        .await,
        0,
        "exactly the rows of unknown participant lose it"
    );
    assert_eq!(
        scalar(
            pool,
            "SELECT COUNT(*) FROM analysis_trials a JOIN imported_trials i ON i.id = a.id \
             WHERE a.participant <> i.original_participant"
        )
        .await,
        0,
        "the known ones are kept verbatim"
    );
}

/// The migration before the one that gives unknown imported participants none.
const BEFORE_UNKNOWN_PARTICIPANTS: i64 = 20261219000003 - 1;

/// A writable pool on a test database (`common::open_database` is read-only on SQLite).
async fn open_writable(database_url: &str) -> AnyPool {
    sqlx::any::install_default_drivers();
    let url = if database_url.starts_with("sqlite:") {
        format!("{database_url}?mode=rwc")
    } else {
        database_url.to_owned()
    };
    sqlx::any::AnyPoolOptions::new()
        .max_connections(1)
        .connect(&url)
        .await
        .expect("open the test database for writing")
}

/// Copies every imported trial, as stored, from one database to another.
async fn copy_imported_trials(from: &AnyPool, to: &AnyPool) -> usize {
    let rows = sqlx::query(
        "SELECT id, source, row_hash, source_line, game, variant, parameter, original_task, original_mode, \
         original_participant, original_run_time, original_created_at, original_robot_count, user_agent, \
         completion_ticks, created_at, imported_at FROM imported_trials ORDER BY source_line",
    )
    .fetch_all(from)
    .await
    .unwrap();
    let mut tx = to.begin().await.unwrap();
    for row in &rows {
        let text = |i: usize| row.try_get::<Option<String>, _>(i).unwrap();
        let int = |i: usize| row.try_get::<i64, _>(i).unwrap();
        sqlx::query(
            "INSERT INTO imported_trials (id, source, row_hash, source_line, game, variant, parameter, \
             original_task, original_mode, original_participant, original_run_time, original_created_at, \
             original_robot_count, user_agent, completion_ticks, created_at, imported_at) \
             VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14, $15, $16, $17)",
        )
        .bind(text(0))
        .bind(text(1))
        .bind(text(2))
        .bind(int(3))
        .bind(text(4))
        .bind(text(5))
        .bind(text(6))
        .bind(text(7))
        .bind(text(8))
        .bind(text(9))
        .bind(text(10))
        .bind(text(11))
        .bind(text(12))
        .bind(text(13))
        .bind(int(14))
        .bind(text(15))
        .bind(text(16))
        .execute(&mut *tx)
        .await
        .unwrap();
    }
    tx.commit().await.unwrap();
    rows.len()
}

async fn ids_and_hashes(pool: &AnyPool) -> Vec<(String, String, String)> {
    sqlx::query_as("SELECT id, row_hash, original_participant FROM imported_trials ORDER BY id")
        .fetch_all(pool)
        .await
        .unwrap()
}

/// A database that held the import before unknown participants existed (its schema made by
/// the migrations before that one, its rows those of a real import) gets them at the next
/// start, without a re-import: same rows, ids and hashes, and a download in which the 169
/// rows have no participant rather than one shared by all of them.
#[tokio::test]
async fn a_database_holding_the_import_gets_unknown_participants_at_its_next_start() {
    let file = common::legacy_file();
    let dir = tempfile::tempdir().unwrap();
    let donor_url = common::fresh_database_url(dir.path(), "donor.db");
    let old_url = common::fresh_database_url(dir.path(), "old.db");

    let output = import(&file, &donor_url);
    assert!(output.status.success(), "{}", stderr(&output));
    let donor = open(&donor_url).await;
    let stored = ids_and_hashes(&donor).await;

    let migrations = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../migrations")
        .join(common::store_name());
    let migrator = sqlx::migrate::Migrator::new(migrations.as_path()).await.unwrap();
    let old = open_writable(&old_url).await;
    migrator.run_to(BEFORE_UNKNOWN_PARTICIPANTS, &old).await.unwrap();
    assert_eq!(copy_imported_trials(&donor, &old).await, 11_936);
    donor.close().await;

    // Before: `#NAME?` and the empty value are two people, `#NAME?` the one with most trials.
    assert_eq!(
        scalar(
            &old,
            "SELECT COUNT(*) FROM analysis_trials WHERE origin = 'imported' AND participant IS NULL"
        )
        .await,
        0
    );
    assert_eq!(
        scalar(
            &old,
            "SELECT COUNT(*) FROM analysis_trials WHERE participant = '#NAME?'"
        )
        .await,
        167
    );
    assert_eq!(
        scalar(&old, "SELECT COUNT(*) FROM analysis_trials WHERE participant = ''").await,
        2
    );
    assert_eq!(imported_participants(&old).await, (2_917, 167));
    old.close().await;

    // The next start migrates; nothing is imported again.
    let server = common::Server::start_on_database(&old_url, &[]);
    let pool = server.db().await;
    assert_eq!(scalar(&pool, "SELECT COUNT(*) FROM imported_trials").await, 11_936);
    assert_unknown_participants_in_the_view(&pool).await;
    assert_eq!(ids_and_hashes(&pool).await, stored, "rows, ids and hashes as imported");
    let unknown: HashSet<String> =
        sqlx::query_as::<_, (String,)>("SELECT id FROM imported_trials WHERE original_participant IN ('', '#NAME?')")
            .fetch_all(&pool)
            .await
            .unwrap()
            .into_iter()
            .map(|(id,)| id)
            .collect();
    assert_eq!(unknown.len(), 169);
    pool.close().await;

    let browser = common::Browser::consented(&server).await;
    let (status, csv) = browser.get(&server, "/results/trials.csv").await;
    assert!(status.is_success(), "{status}");
    let mut reader = csv::ReaderBuilder::new().from_reader(csv.as_bytes());
    let participant_at = reader
        .headers()
        .unwrap()
        .iter()
        .position(|h| h == "participant")
        .unwrap();
    let participants: HashMap<String, String> = reader
        .records()
        .map(|r| {
            let r = r.unwrap();
            (r[0].to_owned(), r[participant_at].to_owned())
        })
        .collect();
    assert_eq!(participants.len(), 11_936);
    for id in &unknown {
        assert_eq!(participants[id], "", "trial {id}: no participant");
    }
    let known: HashSet<&String> = participants
        .iter()
        .filter(|(id, _)| !unknown.contains(*id))
        .map(|(_, p)| p)
        .collect();
    assert_eq!(known.len(), 2_915);
    assert!(known
        .iter()
        .all(|p| p.starts_with("imported:") && p.len() > "imported:".len() && p.as_str() != "imported:#NAME?"));

    let (status, jsonl) = browser.get(&server, "/results/trials.jsonl").await;
    assert!(status.is_success(), "{status}");
    let mut unknown_in_json = 0;
    for line in jsonl.lines() {
        let trial: serde_json::Value = serde_json::from_str(line).unwrap();
        let id = trial["trial_id"].as_str().unwrap();
        if unknown.contains(id) {
            assert!(trial["participant"].is_null(), "{trial}");
            unknown_in_json += 1;
        } else {
            assert!(
                trial["participant"].as_str().unwrap().len() > "imported:".len(),
                "{trial}"
            );
        }
    }
    assert_eq!(unknown_in_json, 169);
    // The pseudonyms the migration drew for an import made before them.
    assert_no_original_values(&csv);
    assert_no_original_values(&jsonl);
}

/// None of the 2013 file's participant values (the MD5 hashes of IP addresses, the cookies)
/// is in `download`: the import's pseudonyms stand for them.
fn assert_no_original_values(download: &str) {
    let file = std::fs::read_to_string(common::legacy_file()).unwrap();
    let mut reader = csv::Reader::from_reader(file.as_bytes());
    let at = reader
        .headers()
        .unwrap()
        .iter()
        .position(|h| h == "Participant")
        .unwrap();
    let values: HashSet<String> = reader
        .records()
        .map(|r| r.unwrap()[at].to_owned())
        .filter(|v| v.len() >= 16)
        .collect();
    let md5 = values
        .iter()
        .filter(|v| v.len() == 32 && v.bytes().all(|b| b.is_ascii_hexdigit()))
        .count();
    assert!(md5 > 0 && values.len() > 2_000, "{md5} MD5 values of {}", values.len());
    let published: HashSet<&str> = download
        .split(|c: char| c.is_whitespace() || matches!(c, ',' | '"' | ':' | '{' | '}'))
        .collect();
    for value in &values {
        assert!(!published.contains(value.as_str()), "{value} is published");
    }
}

#[tokio::test]
async fn repeated_and_bad_rows_in_a_file_are_counted_not_imported() {
    let dir = tempfile::tempdir().unwrap();
    let database_url = common::fresh_database_url(dir.path(), "small.db");
    let file = dir.path().join("small.csv");
    let rows = [
        "Task,Mode,Participant,Run time,Created at,Robot count,",
        "robot_positioning,default,abc,12.5,2013-09-20 10:00:00 UTC,3,UA",
        "robot_positioning,default,abc,12.5,2013-09-20 10:00:00 UTC,3,UA",
        "robot_positioning,default,abc,12.5,2013-09-20 10:00:00 UTC,3,other UA",
        "pyramid_building,10.5,abc,12.5,2013-09-20 10:00:00 UTC,8,",
        "pyramid_building,lots,abc,12.5,2013-09-20 10:00:00 UTC,8,",
        "forage,global,abc,12.5,2013-10-27 10:00:00 UTC,100,",
        "taskOpenLoop,default,abc,12.5,2013-10-27 10:00:00 UTC,5,",
        "maze_positioning,default,abc,soon,2013-10-27 10:00:00 UTC,5,",
    ];
    std::fs::write(&file, rows.join("\r")).unwrap();

    let output = import(&file, &database_url);
    let report = stdout(&output);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(reported(&report, "rows read:"), 8, "{report}");
    assert_eq!(reported(&report, "imported:"), 3, "{report}");
    assert_eq!(reported(&report, "already present:"), 1, "{report}");
    assert!(
        report.contains("(1 of them repeat an earlier row of this file)"),
        "{report}"
    );
    assert_eq!(reported(&report, "rejected:"), 4, "{report}");
    assert!(
        report.contains("1  parameter outside the game's domain (lines 5)"),
        "{report}"
    );
    assert!(report.contains("1  bad noise level"), "{report}");
    assert!(report.contains("(lines 6): \"lots\""), "{report}");
    assert!(
        report.contains("1  unknown task (lines 8): \"taskOpenLoop\""),
        "{report}"
    );
    assert!(report.contains("(lines 9): \"soon\""), "{report}");
    assert_eq!(reported_game(&report, "foraging (original)"), (1, 0), "{report}");
    assert_eq!(
        reported_game(&report, "robot-positioning (original)"),
        (2, 1),
        "{report}"
    );

    let pool = open(&database_url).await;
    assert_eq!(scalar(&pool, "SELECT COUNT(*) FROM imported_trials").await, 3);
    let lines: Vec<(i64,)> = sqlx::query_as("SELECT source_line FROM imported_trials ORDER BY source_line")
        .fetch_all(&pool)
        .await
        .unwrap();
    assert_eq!(lines, [(2,), (4,), (7,)]);
    pool.close().await;
}

#[tokio::test]
async fn unreadable_or_foreign_files_fail_with_a_clear_message() {
    let dir = tempfile::tempdir().unwrap();
    let database_url = common::fresh_database_url(dir.path(), "bad.db");

    let missing = dir.path().join("no-such-file.csv");
    let output = import(&missing, &database_url);
    assert!(!output.status.success());
    let message = stderr(&output);
    assert!(
        message.contains("cannot read") && message.contains("no-such-file.csv"),
        "{message}"
    );

    let foreign = dir.path().join("trials.csv");
    std::fs::write(&foreign, "id,game,parameter\n1,varying-number,12\n").unwrap();
    let output = import(&foreign, &database_url);
    assert!(!output.status.success());
    let message = stderr(&output);
    assert!(message.contains("not a SwarmControl.net results export"), "{message}");
    assert!(
        message.contains("Task,Mode,Participant,Run time,Created at,Robot count,"),
        "{message}"
    );

    let empty = dir.path().join("empty.csv");
    std::fs::write(&empty, "").unwrap();
    let output = import(&empty, &database_url);
    assert!(!output.status.success());
    assert!(stderr(&output).contains("empty"), "{}", stderr(&output));

    let pool = open(&database_url).await;
    assert_eq!(scalar(&pool, "SELECT COUNT(*) FROM imported_trials").await, 0);
    pool.close().await;
}

#[tokio::test]
async fn serve_imports_at_start_up() {
    let file = common::legacy_file();
    let file = file.to_str().unwrap();
    let server = common::Server::start_with_args(&["--import-legacy", file]);
    let pool = server.db().await;
    assert_eq!(scalar(&pool, "SELECT COUNT(*) FROM imported_trials").await, 11_936);
    pool.close().await;
    // Still serving.
    let browser = common::Browser::consented(&server).await;
    let (status, _) = browser.get(&server, "/").await;
    assert!(status.is_success() || status.is_redirection(), "{status}");
    // Its participants under the import's pseudonyms, one per original value, in every download.
    for path in [
        "/results/trials.csv",
        "/results/trials.jsonl",
        "/results/trials.csv?status=all",
    ] {
        let (status, download) = browser.get(&server, path).await;
        assert!(status.is_success(), "{path}: {status}");
        assert_no_original_values(&download);
    }
    let pool = server.db().await;
    assert_eq!(scalar(&pool, "SELECT COUNT(*) FROM imported_participants").await, 2_915);
    pool.close().await;
}
