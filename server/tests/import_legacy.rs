//! `swarmcontrol import-legacy` (and `serve --import-legacy`) against the real export of the
//! original site, datasets/swarmcontrol-2013/show_results1014.csv: every row read (bare CR line
//! ends, a header naming fewer columns than the rows hold), the exact counts, idempotence,
//! and values read back from the database.

mod common;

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

    // Participants kept verbatim: 2,917 distinct values, `#NAME?` (several people) included.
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
    let pool = open(&database_url).await;
    let ids_after: Vec<(String,)> = sqlx::query_as("SELECT id FROM imported_trials ORDER BY row_hash")
        .fetch_all(&pool)
        .await
        .unwrap();
    assert_eq!(ids_after, ids_before);
    pool.close().await;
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
    let (status, _) = common::Browser::new(&server).get(&server, "/").await;
    assert!(status.is_success() || status.is_redirection(), "{status}");
}
