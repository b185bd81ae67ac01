//! The store: one code path through sqlx's `Any` driver to SQLite (the embedded default, a
//! file the server creates) or PostgreSQL (the shared store of several servers), chosen by
//! the scheme of `DATABASE_URL`, with each store's migrations applied at start.
//!
//! The SQL elsewhere is written once for both: `$1`-style parameters (SQLite reads `$1` as
//! a named parameter numbered in order of appearance, which is the same binding), types that
//! decode alike (integers as BIGINT, `CASE ... THEN 1 ELSE 0` instead of a boolean
//! expression), no `rowid`. What differs between the stores is here, in [`Backend`].

use std::time::Duration;

use sqlx::any::{AnyConnectOptions, AnyPoolOptions};
use sqlx::{AnyPool, Executor};

/// The migrations of `migrations/sqlite` and `migrations/postgres`, embedded so the binary
/// needs no files besides static/. Same tables, columns and meaning; the SQLite history is
/// the one existing databases went through, PostgreSQL's starts at today's schema.
static SQLITE_MIGRATOR: sqlx::migrate::Migrator = sqlx::migrate!("../migrations/sqlite");
static POSTGRES_MIGRATOR: sqlx::migrate::Migrator = sqlx::migrate!("../migrations/postgres");

/// Which database the pool talks to: the few things the SQL cannot say the same way.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    Sqlite,
    Postgres,
}

impl Backend {
    pub fn of_url(url: &str) -> Result<Self, String> {
        match url.split_once(':').map(|(scheme, _)| scheme) {
            Some("sqlite") => Ok(Backend::Sqlite),
            Some("postgres" | "postgresql") => Ok(Backend::Postgres),
            _ => Err(format!(
                "DATABASE_URL {:?}: expected sqlite://FILE or postgres://USER@HOST/DATABASE",
                redacted(url)
            )),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Backend::Sqlite => "sqlite",
            Backend::Postgres => "postgres",
        }
    }

    /// The column that numbers imported trials in insertion order (the results tables read
    /// new ones by it): SQLite's implicit `rowid`, PostgreSQL's identity column `seq`.
    pub fn imported_seq(self) -> &'static str {
        match self {
            Backend::Sqlite => "rowid",
            Backend::Postgres => "seq",
        }
    }

    /// What a claim of pending trials adds to its row lock: on PostgreSQL, rows another
    /// server has claimed in a transaction still open are skipped, not waited for. SQLite
    /// has one writer at a time, so a claim is atomic anyway.
    pub fn skip_locked(self) -> &'static str {
        match self {
            Backend::Sqlite => "",
            Backend::Postgres => " FOR UPDATE SKIP LOCKED",
        }
    }

    /// A statement that serialises the transactions giving out `verified_seq` until they
    /// commit, so the numbers follow the commits across servers (the results read new
    /// trials by it and must never see 7 committed before 6). SQLite: its write lock does.
    pub fn verified_seq_lock(self) -> Option<&'static str> {
        match self {
            Backend::Sqlite => None,
            Backend::Postgres => Some("SELECT pg_advisory_xact_lock(7266361)"),
        }
    }
}

/// SQL assembled at run time with `?` placeholders, numbered `$1, $2, …` in order, the form
/// both stores read (a `?` inside a quoted literal stays).
pub fn numbered(sql: &str) -> String {
    let mut out = String::with_capacity(sql.len() + 16);
    let (mut n, mut quoted) = (0, false);
    for c in sql.chars() {
        match c {
            '\'' => {
                quoted = !quoted;
                out.push(c);
            }
            '?' if !quoted => {
                n += 1;
                out.push('$');
                out.push_str(&n.to_string());
            }
            _ => out.push(c),
        }
    }
    out
}

/// A pool and what it is connected to.
#[derive(Clone)]
pub struct Store {
    pub pool: AnyPool,
    pub backend: Backend,
}

/// Opens (for SQLite: creating if missing) the database at `url` and brings its schema up
/// to date. Several servers starting at once on one PostgreSQL are safe: sqlx takes an
/// advisory lock around the migrations.
pub async fn connect(url: &str) -> Result<Store, Box<dyn std::error::Error>> {
    connect_unredacted(url)
        .await
        .map_err(|e| redacted_in(&e.to_string(), url).into())
}

async fn connect_unredacted(url: &str) -> Result<Store, Box<dyn std::error::Error>> {
    sqlx::any::install_default_drivers();
    let backend = Backend::of_url(url)?;
    let shown = redacted(url);
    let mut options: AnyConnectOptions = url
        .parse()
        .map_err(|e| format!("invalid DATABASE_URL {shown:?}: {e}"))?;
    if backend == Backend::Sqlite {
        options = sqlite_options(url, options)?;
    }
    let pool = AnyPoolOptions::new()
        .max_connections(8)
        // A stuck pool should fail health checks and requests quickly, not hang them.
        .acquire_timeout(Duration::from_secs(5))
        .after_connect(move |conn, _meta| {
            Box::pin(async move {
                if backend == Backend::Sqlite {
                    conn.execute(SQLITE_SESSION).await?;
                }
                Ok(())
            })
        })
        .connect_with(options)
        .await
        .map_err(|e| format!("cannot open database {shown:?}: {e}"))?;
    let migrator = match backend {
        Backend::Sqlite => &SQLITE_MIGRATOR,
        Backend::Postgres => &POSTGRES_MIGRATOR,
    };
    migrator
        .run(&pool)
        .await
        .map_err(|e| format!("cannot migrate database {shown:?}: {e}"))?;
    Ok(Store { pool, backend })
}

/// The password of a PostgreSQL URL (`postgres://user:PASSWORD@host/db` or
/// `?password=PASSWORD`), if it has one.
fn password(url: &str) -> Option<&str> {
    let (_, rest) = url.split_once("://")?;
    let authority = rest.split(['/', '?']).next().unwrap_or(rest);
    let in_userinfo = authority
        .rsplit_once('@')
        .and_then(|(userinfo, _)| userinfo.split_once(':'))
        .map(|(_, password)| password);
    let in_query = rest
        .split_once('?')
        .and_then(|(_, query)| query.split('&').find_map(|pair| pair.strip_prefix("password=")));
    in_userinfo.or(in_query).filter(|p| !p.is_empty())
}

/// `url` as it may be shown in a message or log: its password, if any, replaced by `***`.
pub fn redacted(url: &str) -> String {
    redacted_in(url, url)
}

/// `text` with the password of `url` replaced by `***` wherever it occurs (an error from
/// the driver may quote the URL, or the password, again).
pub fn redacted_in(text: &str, url: &str) -> String {
    match password(url) {
        Some(password) => text.replace(password, "***"),
        None => text.to_owned(),
    }
}

/// Every SQLite connection's settings (sqlx's `Any` driver takes only what the URL says).
/// WAL lets page views read while a trial is being written. `synchronous = FULL`: a trial is
/// on disk before we acknowledge it, even across an OS crash or power loss (NORMAL would
/// survive only application crashes); the fsync per commit is shared by a group of trials.
/// Writers queue for the single write lock for up to 5 s instead of failing at once.
const SQLITE_SESSION: &str =
    "PRAGMA journal_mode = WAL; PRAGMA synchronous = FULL; PRAGMA foreign_keys = ON; PRAGMA busy_timeout = 5000;";

/// A SQLite URL made to create its file if missing (`mode=rwc`), and the file's directory
/// created: SQLite creates the file but not its directory (data/ on a fresh checkout).
fn sqlite_options(url: &str, options: AnyConnectOptions) -> Result<AnyConnectOptions, String> {
    let rest = url.strip_prefix("sqlite:").unwrap_or(url);
    let path = rest.strip_prefix("//").unwrap_or(rest);
    let (file, query) = path.split_once('?').unwrap_or((path, ""));
    if file.is_empty() || file == ":memory:" || query.contains("mode=memory") {
        return Ok(options);
    }
    if let Some(dir) = std::path::Path::new(file)
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
    {
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create database directory {}: {e}", dir.display()))?;
    }
    if query.contains("mode=") {
        return Ok(options);
    }
    let separator = if query.is_empty() { '?' } else { '&' };
    format!("{url}{separator}mode=rwc")
        .parse()
        .map_err(|e| format!("invalid DATABASE_URL {url:?}: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn placeholders_are_numbered_outside_literals() {
        assert_eq!(
            numbered("SELECT 'a?' FROM t WHERE x = ? AND y IN (?, ?)"),
            "SELECT 'a?' FROM t WHERE x = $1 AND y IN ($2, $3)"
        );
    }

    #[test]
    fn passwords_are_redacted_wherever_they_are_quoted() {
        assert_eq!(
            redacted("postgres://swarm:s3cr%40t@db.example:5432/x"),
            "postgres://swarm:***@db.example:5432/x"
        );
        assert_eq!(
            redacted("postgres://swarm@db.example/x?sslmode=require&password=hunter2"),
            "postgres://swarm@db.example/x?sslmode=require&password=***"
        );
        assert_eq!(
            redacted("postgres://swarm@db.example/x"),
            "postgres://swarm@db.example/x"
        );
        assert_eq!(redacted("sqlite://data/x.db"), "sqlite://data/x.db");
        assert_eq!(
            redacted_in(
                "auth failed: hunter2 at postgres://u:hunter2@h/x",
                "postgres://u:hunter2@h/x"
            ),
            "auth failed: *** at postgres://u:***@h/x"
        );
        let err = Backend::of_url("mysql://u:hunter2@h/x").unwrap_err();
        assert!(!err.contains("hunter2"), "{err}");
    }

    #[test]
    fn the_scheme_chooses_the_store() {
        assert_eq!(Backend::of_url("sqlite://data/x.db"), Ok(Backend::Sqlite));
        assert_eq!(Backend::of_url("sqlite::memory:"), Ok(Backend::Sqlite));
        assert_eq!(
            Backend::of_url("postgres://swarm@127.0.0.1:5432/x"),
            Ok(Backend::Postgres)
        );
        assert_eq!(Backend::of_url("postgresql://h/x"), Ok(Backend::Postgres));
        let err = Backend::of_url("mysql://h/x").unwrap_err();
        assert!(err.contains("expected sqlite://"), "{err}");
    }
}
