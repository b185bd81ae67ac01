//! Settings of `swarmcontrol serve`, each a flag with an environment variable behind it.

use std::path::PathBuf;

use clap::Args;

/// The journal paper of the original site's experiments (docs/original.md, [J]).
pub const DEFAULT_CITATION: &str = "S. Shahrokhi, L. Lin, C. Ertel, M. Wan and A. T. Becker, \"Steering a Swarm of Particles Using Global Inputs and Swarm Statistics\", IEEE Transactions on Robotics 34(1), 207-219, 2018.";

#[derive(Args, Debug, Clone)]
pub struct ServeConfig {
    /// A folder of experiment files (docs/experiments.md) served beside the built-in games;
    /// every file is checked at start, and a bad one stops the start with its message.
    #[arg(long, env = "SWARMCONTROL_EXPERIMENTS")]
    pub experiments: Option<PathBuf>,

    /// A folder of the planner's reference files (`swarmcontrol plan --reference`), drawn
    /// on the results pages; default `references` when that folder exists. A file computed
    /// for another definition version than the one served is ignored with a log line.
    #[arg(long, env = "SWARMCONTROL_REFERENCES")]
    pub references: Option<PathBuf>,

    /// Address to listen on; port 0 picks a free port (the real one is printed).
    #[arg(long, env = "SWARMCONTROL_ADDR", default_value = "127.0.0.1:8080")]
    pub addr: String,

    #[command(flatten)]
    pub store: StoreArg,

    /// Directory served under /static/ (css/, js/, the wasm client).
    #[arg(long, env = "SWARMCONTROL_STATIC_DIR", default_value = "static")]
    pub static_dir: PathBuf,

    /// Whom participants may contact about the study (shown on the consent page), e.g. an
    /// e-mail address. Without it the page names "the research team running this site".
    #[arg(long, env = "SWARMCONTROL_CONTACT")]
    pub contact: Option<String>,

    /// Games whose parameter is assigned balanced (the least-played level first, ties at
    /// random) instead of uniformly at random, e.g. `--balanced varying-visualization`.
    #[arg(long, env = "SWARMCONTROL_BALANCED", value_delimiter = ',')]
    pub balanced: Vec<String>,

    /// Imports the original site's CSV export (e.g. show_results1014.csv) into
    /// `imported_trials` before serving, as `swarmcontrol import-legacy FILE` does; rows
    /// already imported are skipped, so it is safe on every start. The report goes to stderr.
    #[arg(long, env = "SWARMCONTROL_IMPORT_LEGACY")]
    pub import_legacy: Option<PathBuf>,

    /// Marks the cookies `Secure`, so browsers send them over HTTPS only: set it when the
    /// site is served over TLS (directly or behind a reverse proxy). Off by default, since
    /// a plain-HTTP site (127.0.0.1 in development) would lose its cookies.
    #[arg(long, env = "SWARMCONTROL_SECURE_COOKIES")]
    pub secure_cookies: bool,

    /// Days the `participant` cookie (the browser's pseudonymous id) and the `consent`
    /// cookie last; a returning player within it keeps their id. At least 1.
    #[arg(long, env = "SWARMCONTROL_PARTICIPANT_COOKIE_DAYS", default_value_t = 365)]
    pub participant_cookie_days: u32,

    /// Days after which recruiting services' ids (by their last arrival) and trials' user
    /// agents are deleted, by a task that runs every few minutes on every server; off
    /// (kept until a withdrawal) when not set. The consent page says which.
    #[arg(long, env = "SWARMCONTROL_RETENTION_DAYS")]
    pub retention_days: Option<u32>,

    /// Replay verifications run at once (default: the number of cores). 0 verifies nothing:
    /// trials stay pending, durably, until a server with workers starts.
    #[arg(long, env = "SWARMCONTROL_VERIFY_WORKERS")]
    pub verify_workers: Option<usize>,

    /// How long a server's claim on pending trials holds (they are claimed a few per worker
    /// at a time and verified in seconds): the claims of a server that crashed are taken
    /// again by any server once this has passed.
    #[arg(long, env = "SWARMCONTROL_VERIFY_LEASE_SECONDS", default_value_t = 120)]
    pub verify_lease_seconds: u64,

    /// Requests (pages, downloads, API; never health checks or static files) a client
    /// address may make per minute (in bursts of up to a quarter of that), counting new
    /// participants too; 0: no limit. Generous, for classrooms and
    /// offices behind one address.
    #[arg(long, env = "SWARMCONTROL_RATE_LIMIT_ADDRESS", default_value_t = 600)]
    pub rate_limit_address: u32,

    /// Requests (pages, downloads, API) a participant may make per minute (in bursts of up
    /// to a quarter of that); 0: no limit. A trial takes two (start and submit).
    #[arg(long, env = "SWARMCONTROL_RATE_LIMIT_PARTICIPANT", default_value_t = 120)]
    pub rate_limit_participant: u32,

    /// Trials a participant may have pending verification at once; a submission beyond it
    /// is answered 429 and not stored (0: no bound). A person's trials are verified in
    /// seconds, so only a flood fills it.
    #[arg(long, env = "SWARMCONTROL_PENDING_PER_PARTICIPANT", default_value_t = 10)]
    pub pending_per_participant: u32,

    /// Trials a client address (an IPv6 one by its /64) may have pending verification at
    /// once, counted by each server in its memory; beyond it a submission is answered 429
    /// and not stored (0: no bound). The default leaves room for a classroom behind one
    /// address, each person's trial verified in seconds.
    #[arg(long, env = "SWARMCONTROL_PENDING_PER_ADDRESS", default_value_t = 50)]
    pub pending_per_address: u32,

    /// Simulated ticks of submitted trials a client address may give the replay
    /// verification per minute (60 a simulated second; a trial at its time limit counts
    /// whole even above the budget), in bursts of up to a minute's worth; beyond it a
    /// submission is answered 429 and not stored (0: no budget). The default is 60 people
    /// playing without pause behind one address.
    #[arg(long, env = "SWARMCONTROL_REPLAY_TICKS_PER_ADDRESS", default_value_t = 216_000)]
    pub replay_ticks_per_address: u32,

    /// Behind a reverse proxy: the header it puts the client's address in (e.g.
    /// X-Forwarded-For; its last entry counts). Set it only when the proxy overwrites or
    /// appends to the header, or clients could choose their own address.
    #[arg(long, env = "SWARMCONTROL_FORWARDED_HEADER")]
    pub forwarded_header: Option<String>,

    /// Longest time a request may take before it is answered 408 (a slow upload, a stuck
    /// query); also the longest a shutdown waits for requests in flight.
    #[arg(long, env = "SWARMCONTROL_REQUEST_TIMEOUT_SECONDS", default_value_t = 30)]
    pub request_timeout_seconds: u64,

    /// Longest time a connection may take to send a request's headers before it is closed
    /// (a client that sends them a byte at a time would otherwise hold it for ever).
    #[arg(long, env = "SWARMCONTROL_HEADER_READ_TIMEOUT_SECONDS", default_value_t = 10)]
    pub header_read_timeout_seconds: u64,

    /// Trial downloads streamed at once (each holds one of the database pool's 8
    /// connections while it runs); one more is answered 429 with Retry-After. At least 1.
    #[arg(long, env = "SWARMCONTROL_DOWNLOAD_STREAMS", default_value_t = 2)]
    pub download_streams: usize,

    /// A download whose client has not taken its next piece within this many seconds is
    /// ended, and its database connection goes back to the pool.
    #[arg(long, env = "SWARMCONTROL_DOWNLOAD_SEND_TIMEOUT_SECONDS", default_value_t = 15)]
    pub download_send_timeout_seconds: u64,

    /// Crowdsourcing: the completion code the recruiting service expects (Prolific's, or one
    /// an MTurk HIT asks for), shown on the end screen of participants who arrived with a
    /// service's id (`?PROLIFIC_PID=`, `?workerId=`) once they have played
    /// `--completion-trials` trials. Letters, digits, '-' and '_'. With
    /// `--completion-secret` the page shows the participant's own code instead, and this one
    /// goes only into the URL's `{code}`.
    #[arg(long, env = "SWARMCONTROL_COMPLETION_CODE")]
    pub completion_code: Option<String>,

    /// Crowdsourcing: where the end screen's "Return to …" button leads, e.g.
    /// `https://app.prolific.com/submissions/complete?cc={code}`; `{code}` stands for
    /// `--completion-code`.
    #[arg(long, env = "SWARMCONTROL_COMPLETION_URL")]
    pub completion_url: Option<String>,

    /// Crowdsourcing: trials (won or abandoned, in any game, verified, played with input:
    /// `--completion-min-control-seconds`) a recruited participant plays before the end
    /// screen shows the completion code and button; until then it shows how many are left.
    #[arg(long, env = "SWARMCONTROL_COMPLETION_TRIALS", default_value_t = 1)]
    pub completion_trials: u32,

    /// Crowdsourcing: a study secret (16 characters or more) from which each recruited
    /// participant's own completion code is derived (HMAC-SHA256 of the recruiter's
    /// participant id, 10 base32 characters); the end screen shows that code, and
    /// `swarmcontrol check-code` or the researcher's `/downloads/completions.csv` check it.
    /// Without it the end screen shows `--completion-code`. Prefer the environment variable.
    #[arg(long, env = "SWARMCONTROL_COMPLETION_SECRET", hide_env_values = true)]
    pub completion_secret: Option<String>,

    /// Crowdsourcing: a trial counts toward the completion only with input, and an
    /// abandoned one only with at least this many simulated seconds between its first and
    /// its last tick of input (a win is control enough). 0 keeps only "some input".
    #[arg(long, env = "SWARMCONTROL_COMPLETION_MIN_CONTROL_SECONDS", default_value_t = 3)]
    pub completion_min_control_seconds: u32,

    /// How much sooner than it could have been played a person's trial may arrive: its
    /// simulated time (ticks / 60) must fit between its start and its submission, give or
    /// take this (servers' clocks, the first frame's tick). A trial that arrives sooner is
    /// stored rejected. A huge value turns the rule off, for test and development servers
    /// whose scripted players run faster than real time; never on a study's server.
    #[arg(long, env = "SWARMCONTROL_PLAUSIBILITY_SLACK_SECONDS", default_value_t = 3)]
    pub plausibility_slack_seconds: u64,

    /// The licence under which `/results/<game>/dataset.zip` is published: its
    /// `dataset_description.json`'s `license` (a URL or an SPDX identifier) and its README.
    #[arg(
        long,
        env = "SWARMCONTROL_DATASET_LICENSE",
        default_value = "https://creativecommons.org/licenses/by/4.0/"
    )]
    pub dataset_license: String,

    /// How users of `/results/<game>/dataset.zip` are asked to cite it: its
    /// `dataset_description.json`'s `citation` and its README. The default is the paper of
    /// the original site's experiments (docs/original.md, [J]).
    #[arg(long, env = "SWARMCONTROL_DATASET_CITATION", default_value = DEFAULT_CITATION)]
    pub dataset_citation: String,

    /// A secret (16 characters or more) that opens the recruiting services' ids in the trial
    /// downloads: a request with `Authorization: Bearer KEY` gets them, every other download
    /// leaves those columns empty. Prefer the environment variable (flags show in `ps`).
    #[arg(long, env = "SWARMCONTROL_RESEARCHER_KEY", hide_env_values = true)]
    pub researcher_key: Option<String>,
}

/// `--database-url`, the store, as `serve` and the research tools that work on it
/// (import-legacy, withdraw) all take it: one flag, variable and default.
#[derive(clap::Args, Debug, Clone)]
pub struct StoreArg {
    /// The store: `sqlite://FILE` (the file and its directory are created if missing) or
    /// `postgres://USER@HOST:PORT/DATABASE`, shared by several servers (docs/deploy.md);
    /// migrated if behind.
    #[arg(
        long,
        env = "DATABASE_URL",
        default_value = "sqlite://data/swarmcontrol.db",
        hide_env_values = true
    )]
    pub database_url: String,
}
