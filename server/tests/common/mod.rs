//! Starts the real `swarmcontrol` binary on a free port with a fresh database, and stops it
//! when the test ends, even when the test panics. The database is a temporary SQLite file,
//! or, with `SWARM_TEST_POSTGRES_URL` set (scripts/test's second pass, on a throwaway
//! cluster of scripts/lib/postgres.sh), a fresh PostgreSQL database per test server with
//! byte-wise collation, so every server test program holds the same assertions on both
//! stores. `Server::assign` is the test-only assignment path: it writes an assignment into
//! the test's database as the server does, so genuine wins come from the won fixtures on
//! the levels they were played at.

#![allow(dead_code)] // each test binary uses a different part of this module

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdout, Command, Stdio};
use std::sync::mpsc;
use std::sync::Arc;
use std::time::Duration;

use reqwest::cookie::{CookieStore, Jar};
use reqwest::redirect::Policy;
use sqlx::any::AnyPoolOptions;
use sqlx::AnyPool;

/// Set (by scripts/test, after starting a throwaway cluster) to run every server of the
/// tests on PostgreSQL: `postgres://USER@127.0.0.1:PORT/postgres`, from which each test
/// server gets a fresh database of its own. Unset: a fresh SQLite file per server.
pub const POSTGRES_ENV: &str = "SWARM_TEST_POSTGRES_URL";

/// Which store the tests run on ("sqlite" or "postgres"), for messages.
pub fn store_name() -> &'static str {
    if postgres_admin_url().is_some() {
        "postgres"
    } else {
        "sqlite"
    }
}

/// A database URL for a test of its own: a fresh PostgreSQL database when the tests run on
/// PostgreSQL, else the SQLite file `file` (a path that may not exist yet) under `dir`.
pub fn fresh_database_url(dir: &Path, file: &str) -> String {
    match postgres_admin_url() {
        Some(admin) => fresh_postgres_database(&admin),
        None => format!("sqlite://{}/{file}", dir.display()),
    }
}

/// A pool on `database_url` for checking what was stored (read-only on SQLite).
pub async fn open_database(database_url: &str) -> AnyPool {
    sqlx::any::install_default_drivers();
    let url = if database_url.starts_with("sqlite:") {
        format!("{database_url}?mode=ro")
    } else {
        database_url.to_owned()
    };
    AnyPoolOptions::new()
        .max_connections(1)
        .connect(&url)
        .await
        .expect("open the test database")
}

pub fn postgres_admin_url() -> Option<String> {
    std::env::var(POSTGRES_ENV).ok().filter(|u| !u.is_empty())
}

/// A fresh database on the test cluster (byte-wise collation, as the deploy guide says),
/// created on a thread of its own so that this works inside and outside a runtime.
pub fn fresh_postgres_database(admin: &str) -> String {
    let name = format!("swarm_test_{}", uuid::Uuid::new_v4().simple());
    let base = admin.rsplit_once('/').map_or(admin, |(base, _)| base).to_owned();
    let admin = admin.to_owned();
    let create = format!("CREATE DATABASE {name} TEMPLATE template0 ENCODING 'UTF8' LC_COLLATE 'C' LC_CTYPE 'C'");
    std::thread::spawn(move || {
        tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .unwrap()
            .block_on(async {
                sqlx::any::install_default_drivers();
                let pool = AnyPoolOptions::new()
                    .max_connections(1)
                    .connect(&admin)
                    .await
                    .expect("connect to the test cluster");
                sqlx::query(sqlx::AssertSqlSafe(create))
                    .execute(&pool)
                    .await
                    .expect("create a test database");
                pool.close().await;
            })
    })
    .join()
    .expect("create the test database");
    format!("{base}/{name}")
}

/// The original site's 2013 export, kept in the repository (datasets/swarmcontrol-2013/).
pub fn legacy_file() -> PathBuf {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../datasets/swarmcontrol-2013/show_results1014.csv");
    assert!(path.is_file(), "the legacy export is missing: {}", path.display());
    path
}

/// `html` with every hashed static name (`/static/h/<16 hex digits>/…`, the server's
/// content-hashed names) written as the unhashed one (`/static/…`), for tests that check
/// which file a page names rather than its hash (server/tests/static_names.rs checks those).
#[allow(dead_code)]
pub fn unhashed(html: &str) -> String {
    let mut out = String::with_capacity(html.len());
    let mut rest = html;
    while let Some(at) = rest.find("/static/h/") {
        let (before, from) = rest.split_at(at);
        out.push_str(before);
        let after = &from["/static/h/".len()..];
        let hash = after
            .get(..17)
            .filter(|h| h.ends_with('/') && h[..16].bytes().all(|b| b.is_ascii_hexdigit()));
        if hash.is_some() {
            out.push_str("/static/");
            rest = &after[17..];
        } else {
            out.push_str("/static/h/");
            rest = after;
        }
    }
    out.push_str(rest);
    out
}

pub fn repo_static_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../static")
}

/// Tests fire hundreds of requests from one address and participant: the rate limits and
/// the verification queue's bounds are off, and downloads may use the whole pool, unless a
/// test sets them (tests/abuse_limits.rs, tests/fair_verifier.rs do). They also submit each
/// trial at once after its start, faster than it could be played, and earn completion
/// codes with a few ticks of input: the real-time rule's slack is a century and the
/// completion's minimum of control 0 s (some input is still needed) unless a test sets
/// them (tests/played_for_real.rs does).
fn unlimited_unless_asked(extra: &[&str]) -> Vec<&'static str> {
    let mut args = Vec::new();
    for (flag, off) in [
        ("--rate-limit-address", "0"),
        ("--rate-limit-participant", "0"),
        ("--pending-per-participant", "0"),
        ("--pending-per-address", "0"),
        ("--replay-ticks-per-address", "0"),
        ("--download-streams", "8"),
        ("--plausibility-slack-seconds", "3155760000"),
        ("--completion-min-control-seconds", "0"),
    ] {
        if !extra.iter().any(|a| a.starts_with(flag)) {
            args.extend([flag, off]);
        }
    }
    args
}

pub struct Server {
    child: Child,
    /// `http://127.0.0.1:PORT` (no trailing slash).
    pub base: String,
    pub database_url: String,
    // Kept so the directory outlives the server (and a restart) and the pipe stays open.
    dir: Option<tempfile::TempDir>,
    static_dir: PathBuf,
    _stdout: BufReader<ChildStdout>,
}

impl Server {
    pub fn start() -> Self {
        Self::start_with_static(&repo_static_dir())
    }

    /// The server with extra `serve` flags.
    pub fn start_with_args(extra: &[&str]) -> Self {
        Self::start_full(&repo_static_dir(), extra)
    }

    /// The server with extra `serve` flags and environment variables (the test builds'
    /// failpoints, docs/testing.md).
    pub fn start_with_env(extra: &[&str], env: &[(&str, &str)]) -> Self {
        let dir = tempfile::tempdir().expect("temp dir");
        let database_url = fresh_database_url(dir.path(), "data/t.db");
        Self::start_on_env(dir, &database_url, &repo_static_dir(), extra, env)
    }

    pub fn start_with_static(static_dir: &Path) -> Self {
        Self::start_full(static_dir, &[])
    }

    fn start_full(static_dir: &Path, extra: &[&str]) -> Self {
        Self::start_in(tempfile::tempdir().expect("temp dir"), static_dir, extra)
    }

    /// Kills this server (SIGKILL: no graceful anything) and starts a new one on the same
    /// database with `extra` flags.
    pub fn restart_with_args(mut self, extra: &[&str]) -> Self {
        let _ = self.child.kill();
        let _ = self.child.wait();
        let dir = self.dir.take().expect("a running server owns its directory");
        let static_dir = std::mem::take(&mut self.static_dir);
        let database_url = self.database_url.clone();
        Self::start_on(dir, &database_url, &static_dir, extra)
    }

    /// Stops the server with SIGTERM (its graceful shutdown) and waits for it to exit, 60 s
    /// at most; the database stays for [`Server::db`] and a restart.
    pub fn terminate(&mut self) -> std::process::ExitStatus {
        let sent = Command::new("kill")
            .args(["-TERM", &self.child.id().to_string()])
            .status()
            .expect("run kill");
        assert!(sent.success(), "kill -TERM failed");
        let started = std::time::Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().expect("wait") {
                return status;
            }
            assert!(
                started.elapsed() < Duration::from_secs(60),
                "no exit 60 s after SIGTERM"
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    fn start_in(dir: tempfile::TempDir, static_dir: &Path, extra: &[&str]) -> Self {
        // On SQLite a subdirectory that does not exist yet: the server must create it.
        let database_url = fresh_database_url(dir.path(), "data/t.db");
        Self::start_on(dir, &database_url, static_dir, extra)
    }

    /// A server on an existing database (a second server on one PostgreSQL, or a restart).
    pub fn start_on_database(database_url: &str, extra: &[&str]) -> Self {
        Self::start_on(
            tempfile::tempdir().expect("temp dir"),
            database_url,
            &repo_static_dir(),
            extra,
        )
    }

    fn start_on(dir: tempfile::TempDir, database_url: &str, static_dir: &Path, extra: &[&str]) -> Self {
        Self::start_on_env(dir, database_url, static_dir, extra, &[])
    }

    fn start_on_env(
        dir: tempfile::TempDir,
        database_url: &str,
        static_dir: &Path,
        extra: &[&str],
        env: &[(&str, &str)],
    ) -> Self {
        let database_url = database_url.to_owned();
        let mut child = Command::new(env!("CARGO_BIN_EXE_swarmcontrol"))
            .args([
                "serve",
                "--addr",
                "127.0.0.1:0",
                "--database-url",
                &database_url,
                "--static-dir",
            ])
            .arg(static_dir)
            .args(unlimited_unless_asked(extra))
            .args(extra)
            .env("RUST_LOG", "warn")
            .env_remove("SWARMCONTROL_ADDR")
            .env_remove("DATABASE_URL")
            .env_remove("SWARMCONTROL_STATIC_DIR")
            .env_remove("SWARMCONTROL_BALANCED")
            .env_remove("SWARMCONTROL_TEST_PANIC_ON_SEED")
            .envs(env.iter().copied())
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("start swarmcontrol");
        let stdout = child.stdout.take().expect("stdout is piped");

        // Read the first line on a thread, so a server that never prints fails the test
        // instead of hanging it.
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            let mut reader = BufReader::new(stdout);
            let mut line = String::new();
            let n = reader.read_line(&mut line).unwrap_or(0);
            let _ = tx.send((n, line, reader));
        });
        let received = rx.recv_timeout(Duration::from_secs(60));
        let Ok((n, line, reader)) = received else {
            let _ = child.kill();
            panic!("swarmcontrol printed no line within 60 s");
        };
        if n == 0 {
            let status = child.wait().expect("wait");
            panic!("swarmcontrol exited ({status}) before printing its address");
        }
        let addr = line
            .trim_end()
            .strip_prefix("SwarmControl listening on http://")
            .and_then(|rest| rest.strip_suffix('/'))
            .unwrap_or_else(|| panic!("unexpected first line {line:?}"))
            .to_owned();
        assert!(
            !addr.ends_with(":0"),
            "the printed address must be the bound one: {addr}"
        );
        Server {
            child,
            base: format!("http://{addr}"),
            database_url,
            dir: Some(dir),
            static_dir: static_dir.to_owned(),
            _stdout: reader,
        }
    }

    /// The server's process id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    pub fn url(&self, path: &str) -> String {
        format!("{}{path}", self.base)
    }

    /// A connection to the server's database, to check what was really stored (read-only
    /// on SQLite; tests only read).
    pub async fn db(&self) -> AnyPool {
        open_database(&self.database_url).await
    }

    /// A connection that may write behind the server's back: the test-only paths below
    /// (SQLite: waits for the server's write lock, as the server's own connections do).
    pub async fn db_writer(&self) -> AnyPool {
        sqlx::any::install_default_drivers();
        let sqlite = self.database_url.starts_with("sqlite:");
        AnyPoolOptions::new()
            .max_connections(1)
            .after_connect(move |conn, _| {
                Box::pin(async move {
                    if sqlite {
                        sqlx::Executor::execute(conn, "PRAGMA busy_timeout = 5000").await?;
                    }
                    Ok(())
                })
            })
            .connect(&self.database_url)
            .await
            .expect("open the test database for writing")
    }

    /// Test-only path to a chosen level: hands `browser`'s participant a trial of `game`
    /// (default variant) at `parameter` with `seed`, by writing the assignment as the server
    /// does, since the public API draws both itself (and must: that is the random
    /// assignment). The participant's current recruitment comes with it, as with a start.
    /// Returns the assignment as `POST /api/trials/start` answers it.
    pub async fn assign(
        &self,
        browser: &Browser,
        game: &str,
        parameter: &serde_json::Value,
        seed: u64,
    ) -> serde_json::Value {
        let trial_id = uuid::Uuid::new_v4().hyphenated().to_string();
        self.assign_with_id(browser, game, parameter, seed, &trial_id).await
    }

    /// [`Server::assign`] under the trial id `trial_id` (a UUID), for a test that needs to
    /// know how its trials' ids sort.
    pub async fn assign_with_id(
        &self,
        browser: &Browser,
        game: &str,
        parameter: &serde_json::Value,
        seed: u64,
        trial_id: &str,
    ) -> serde_json::Value {
        let participant = browser
            .cookie("participant")
            .expect("the browser has a participant (visit a page first)");
        let definition = swarm_core::games::find(game).expect("a game");
        let variant = definition.default_variant();
        let pool = self.db_writer().await;
        sqlx::query(
            "INSERT INTO trial_assignments (trial_id, participant_id, game, variant, parameter, seed, controller, created_at, \
             definition_version, recruitment_id) \
             VALUES ($1, $2, $3, $4, $5, $6, NULL, $7, $8, \
             (SELECT id FROM recruitments WHERE participant_id = $2 ORDER BY last_seen_at DESC, id DESC LIMIT 1))",
        )
        .bind(trial_id)
        .bind(&participant)
        .bind(game)
        .bind(variant)
        .bind(parameter.to_string())
        .bind(i64::try_from(seed).unwrap())
        .bind("2026-12-18T00:00:00.000Z")
        .bind(definition.version)
        .execute(&pool)
        .await
        .expect("store the assignment");
        pool.close().await;
        serde_json::json!({
            "trial_id": trial_id,
            "game": game,
            "variant": variant,
            "parameter": parameter,
            "seed": seed,
        })
    }

    /// [`Server::assign`] on a seed of its own (from [`fresh_seed`]), for games whose layout
    /// does not depend on the seed (the mazes).
    pub async fn assign_level(
        &self,
        browser: &Browser,
        game: &str,
        parameter: &serde_json::Value,
    ) -> serde_json::Value {
        self.assign(browser, game, parameter, fresh_seed()).await
    }

    /// A genuine win by `browser`: the won fixture `name` (tests/fixtures/won-NAME.json)
    /// assigned by [`Server::assign`] (on `seed`, or the fixture's own), submitted through
    /// the public API and verified by the server's replay. Returns the trial id.
    pub async fn genuine_win(&self, browser: &Browser, name: &str, seed: Option<u64>) -> String {
        let mut record = won_fixture(name);
        if let Some(seed) = seed {
            record["seed"] = serde_json::json!(seed);
        }
        let a = self
            .assign(
                browser,
                record["game"].as_str().unwrap(),
                &record["parameter"],
                record["seed"].as_u64().unwrap(),
            )
            .await;
        let id = submit_record(browser, self, &a, &record).await;
        let verdict = browser.await_verdict(self, &id).await;
        assert_eq!(
            verdict["status"], "verified",
            "the fixture {name} must verify: {verdict}"
        );
        id
    }

    pub async fn count(&self, table: &str) -> i64 {
        let pool = self.db().await;
        let sql = match table {
            "participants" => "SELECT COUNT(*) FROM participants",
            "trial_assignments" => "SELECT COUNT(*) FROM trial_assignments",
            "trials" => "SELECT COUNT(*) FROM trials",
            other => panic!("unknown table {other}"),
        };
        let (n,): (i64,) = sqlx::query_as(sql).fetch_one(&pool).await.unwrap();
        pool.close().await;
        n
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A browser-like client: keeps cookies, does not follow redirects (tests look at them).
pub struct Browser {
    pub http: reqwest::Client,
    jar: Arc<Jar>,
    base: reqwest::Url,
}

impl Browser {
    pub fn new(server: &Server) -> Self {
        let jar = Arc::new(Jar::default());
        let http = reqwest::Client::builder()
            .cookie_provider(jar.clone())
            .redirect(Policy::none())
            .user_agent("swarm-server-tests/1.0")
            // Below the server's header-read timeout (10 s), which closes a connection idle
            // that long: a connection the server may be closing is never reused (a request
            // on it fails with "incomplete message"; browsers retry, reqwest does not).
            .pool_idle_timeout(Duration::from_secs(5))
            .build()
            .unwrap();
        Browser {
            http,
            jar,
            base: server.base.parse().unwrap(),
        }
    }

    /// A browser whose participant has accepted the consent form.
    pub async fn consented(server: &Server) -> Self {
        let browser = Self::new(server);
        browser.accept_consent(server).await;
        browser
    }

    /// Accepts the consent form as the browser's current participant; the answer (a 303).
    pub async fn accept_consent(&self, server: &Server) -> reqwest::Response {
        let accepted = self
            .http
            .post(server.url("/consent"))
            .header(reqwest::header::CONTENT_TYPE, "application/x-www-form-urlencoded")
            .body("next=%2F")
            .send()
            .await
            .unwrap();
        assert_eq!(accepted.status(), reqwest::StatusCode::SEE_OTHER);
        accepted
    }

    /// POSTs JSON to a path and reads the answer as JSON, whatever its status.
    pub async fn post_json(&self, server: &Server, path: &str, body: &serde_json::Value) -> serde_json::Value {
        let response = self.http.post(server.url(path)).json(body).send().await.unwrap();
        response.json().await.unwrap()
    }

    /// GETs a path and reads the answer as JSON, whatever its status.
    pub async fn get_json(&self, server: &Server, path: &str) -> serde_json::Value {
        self.http
            .get(server.url(path))
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap()
    }

    /// Polls `GET /api/trials/{id}` until replay verification has given its verdict (30 s at
    /// most), and returns the trial's view.
    pub async fn await_verdict(&self, server: &Server, id: &str) -> serde_json::Value {
        let started = std::time::Instant::now();
        loop {
            let v = self.get_json(server, &format!("/api/trials/{id}")).await;
            if v["status"] != "pending" {
                return v;
            }
            assert!(started.elapsed() < Duration::from_secs(30), "still pending: {v}");
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    }

    /// GETs a path; the status and the body.
    pub async fn get(&self, server: &Server, path: &str) -> (reqwest::StatusCode, String) {
        let response = self.http.get(server.url(path)).send().await.unwrap();
        (response.status(), response.text().await.unwrap())
    }

    /// The value of a cookie this client holds for the server.
    pub fn cookie(&self, name: &str) -> Option<String> {
        let header = self.jar.cookies(&self.base)?;
        header
            .to_str()
            .unwrap()
            .split(';')
            .filter_map(|pair| pair.trim().split_once('='))
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v.to_owned())
    }
}

/// A seed no other call in this test program has had: seeds are given out once per store,
/// and the test-only assignment path must not collide with itself (nor with the fixtures'
/// own small seeds).
/// `browser`'s participant withdraws from the study (the confirmed form of /my-data).
pub async fn withdraw(browser: &Browser, server: &Server) -> reqwest::Response {
    browser
        .http
        .post(server.url("/my-data/withdraw"))
        .header(reqwest::header::CONTENT_TYPE, "application/x-www-form-urlencoded")
        .header("sec-fetch-site", "same-origin")
        .body("confirm=yes")
        .send()
        .await
        .unwrap()
}

pub fn fresh_seed() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1_000_000);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

/// The end screen of trial `id` as `browser` sees it (200 expected).
pub async fn end_screen(browser: &Browser, server: &Server, id: &str) -> String {
    let (status, html) = browser.get(server, &format!("/trials/{id}/end")).await;
    assert_eq!(status, reqwest::StatusCode::OK, "{html}");
    html
}

/// The trials the results JSON of a game (`/api/results/GAME`) analyses, over its levels.
pub fn analysed_n(results: &serde_json::Value) -> u64 {
    results["levels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["n"].as_u64().unwrap())
        .sum()
}

/// The won fixture tests/fixtures/won-NAME.json (a record made by the planners of
/// tests/examples), as JSON.
pub fn won_fixture(name: &str) -> serde_json::Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../tests/fixtures/won-{name}.json"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

/// Submits `record` for the assignment `a` through the public API (201 expected); returns
/// the trial id.
pub async fn submit_record(
    browser: &Browser,
    server: &Server,
    a: &serde_json::Value,
    record: &serde_json::Value,
) -> String {
    let response = browser
        .http
        .post(server.url("/api/trials"))
        .json(&serde_json::json!({"trial_id": a["trial_id"], "record": record}))
        .send()
        .await
        .unwrap();
    let status = response.status();
    let body: serde_json::Value = response.json().await.unwrap();
    assert_eq!(status, reqwest::StatusCode::CREATED, "{body}");
    body["id"].as_str().unwrap().to_owned()
}

/// An honest abandoned record of the trial `assignment` (the JSON of `POST
/// /api/trials/start`) with these input runs, then idle until the pause opens: a player who
/// played them and left, ended as the page ends it (ten idle seconds, then the pause ran
/// out), so verification accepts it whatever the runs (none may idle that long).
pub fn abandoned_record(
    assignment: &serde_json::Value,
    mut runs: Vec<swarm_core::input::InputRun>,
) -> swarm_core::record::TrialRecord {
    use swarm_core::input::InputRun;
    use swarm_core::trial_run::IDLE_TICKS_BEFORE_PAUSE;
    let idle_at_end: u32 = runs
        .iter()
        .rev()
        .take_while(|r| r.input() == Default::default())
        .map(|r| r.n)
        .sum();
    assert!(
        idle_at_end < IDLE_TICKS_BEFORE_PAUSE,
        "the runs already idle into the pause"
    );
    runs.push(InputRun::keys(IDLE_TICKS_BEFORE_PAUSE - idle_at_end, 0));
    let input = swarm_core::input::InputLog::from_runs(runs);
    swarm_core::record::TrialRecord {
        game: assignment["game"].as_str().unwrap().to_owned(),
        variant: None,
        parameter: serde_json::from_value(assignment["parameter"].clone()).unwrap(),
        seed: assignment["seed"].as_u64().unwrap(),
        completion_ticks: input.ticks() as u32,
        input,
        outcome: swarm_core::record::Outcome::Abandoned,
        end_reason: None,
    }
}

/// A record of the trial `assignment` whose page went away after these input runs, while it
/// ran: abandoned, end reason `left` (the browser's word, which verification accepts where
/// the log does not contradict it).
pub fn left_record(
    assignment: &serde_json::Value,
    runs: Vec<swarm_core::input::InputRun>,
) -> swarm_core::record::TrialRecord {
    let input = swarm_core::input::InputLog::from_runs(runs);
    swarm_core::record::TrialRecord {
        game: assignment["game"].as_str().unwrap().to_owned(),
        variant: None,
        parameter: serde_json::from_value(assignment["parameter"].clone()).unwrap(),
        seed: assignment["seed"].as_u64().unwrap(),
        completion_ticks: input.ticks() as u32,
        input,
        outcome: swarm_core::record::Outcome::Abandoned,
        end_reason: Some(swarm_core::record::EndReason::Left),
    }
}

/// The `participant` column a download must show for a trial of `origin` by our
/// participant id `id` (or the imported value), computed here from the data dictionary's
/// formula rather than by the server's code: the first half of SHA-256 of the label, a zero
/// byte and the id, in hex, for live and ai trials; imported values verbatim.
pub fn published_participant(origin: &str, id: &str) -> String {
    use sha2::{Digest, Sha256};
    if origin == "imported" {
        // `id` is the import's pseudonym (table imported_participants), published as it is.
        return format!("imported:{id}");
    }
    let mut input = b"swarmcontrol participant pseudonym v1\0".to_vec();
    input.extend_from_slice(id.as_bytes());
    let hex: String = Sha256::digest(&input)[..16]
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    format!("{origin}:{hex}")
}

/// The Set-Cookie header of `response` for cookie `name`, whole (with attributes).
pub fn set_cookie(response: &reqwest::Response, name: &str) -> Option<String> {
    response
        .headers()
        .get_all(reqwest::header::SET_COOKIE)
        .iter()
        .map(|v| v.to_str().unwrap().to_owned())
        .find(|v| v.starts_with(&format!("{name}=")))
}

/// A CSV download's rows as maps from column name to value.
pub fn csv_rows(body: &str) -> Vec<std::collections::HashMap<String, String>> {
    let mut reader = csv::ReaderBuilder::new().from_reader(body.as_bytes());
    let header: Vec<String> = reader.headers().unwrap().iter().map(str::to_owned).collect();
    reader
        .records()
        .map(|r| {
            header
                .iter()
                .cloned()
                .zip(r.unwrap().iter().map(str::to_owned))
                .collect()
        })
        .collect()
}

/// A browser that came with a Prolific study link for `pid`, consented, and came again (so
/// its recruiter id is stored whether the server stores it on arrival or at consent).
pub async fn recruited(server: &Server, pid: &str) -> Browser {
    let browser = Browser::new(server);
    let link = format!("/?PROLIFIC_PID={pid}&STUDY_ID=study1&SESSION_ID=session1");
    assert_eq!(browser.get(server, &link).await.0, reqwest::StatusCode::OK);
    browser.accept_consent(server).await;
    assert_eq!(browser.get(server, &link).await.0, reqwest::StatusCode::OK);
    browser
}
