//! The SQLite pool and the schema migrations.

use std::str::FromStr;
use std::time::Duration;

use sqlx::sqlite::{SqliteConnectOptions, SqliteJournalMode, SqlitePool, SqlitePoolOptions, SqliteSynchronous};

/// The migrations of `migrations/`, embedded so the binary needs no files besides static/.
static MIGRATOR: sqlx::migrate::Migrator = sqlx::migrate!("../migrations");

/// Opens (creating if missing) the database at `url` and brings its schema up to date.
pub async fn connect(url: &str) -> Result<SqlitePool, Box<dyn std::error::Error>> {
    let options = SqliteConnectOptions::from_str(url)
        .map_err(|e| format!("invalid DATABASE_URL {url:?}: {e}"))?
        .create_if_missing(true)
        // WAL lets page views read while a trial is being written.
        .journal_mode(SqliteJournalMode::Wal)
        // FULL: a trial is on disk before we acknowledge it, even across an OS crash or power
        // loss (NORMAL would survive only application crashes). An acknowledged trial is
        // never lost; the fsync per commit is cheap next to a player's minutes of play.
        .synchronous(SqliteSynchronous::Full)
        .foreign_keys(true)
        // Writers queue for the single write lock instead of failing at once.
        .busy_timeout(Duration::from_secs(5));

    // SQLite creates the file but not its directory (data/ on a fresh checkout).
    let file = options.get_filename();
    if let Some(dir) = file.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create database directory {}: {e}", dir.display()))?;
    }

    let pool = SqlitePoolOptions::new()
        .max_connections(8)
        // A stuck pool should fail health checks and requests quickly, not hang them.
        .acquire_timeout(Duration::from_secs(5))
        .connect_with(options)
        .await
        .map_err(|e| format!("cannot open database {url:?}: {e}"))?;
    MIGRATOR
        .run(&pool)
        .await
        .map_err(|e| format!("cannot migrate database {url:?}: {e}"))?;
    Ok(pool)
}
