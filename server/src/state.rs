//! The state every handler and middleware shares: the store, the configuration they need
//! and the long-lived services (verification, the trial writer, rate limits, caches).
//! Built once at start from the command line; no route is imported here, so the route
//! modules can depend on it without depending on the router (`app.rs`) that mounts them.

use std::sync::Arc;
use std::time::Duration;

use crate::config::ServeConfig;
use crate::participant::ParticipantState;
use crate::rate_limit::RateLimits;

/// What the handlers share, cloned into each request (every field is a handle or small).
#[derive(Clone)]
pub struct AppState {
    /// The database and which kind it is.
    pub store: crate::db::Store,
    /// Contact for questions about the study, shown on the consent page.
    pub contact: Option<Arc<str>>,
    /// Games assigned balanced rather than uniformly (`--balanced`).
    pub balanced: Arc<[&'static str]>,
    /// Each game's completion-time counts for the results pages (derived, rebuilt at will).
    pub results_cache: Arc<crate::analysis::cache::ResultsCache>,
    /// Cookies carry `Secure` (the site is served over TLS, behind a proxy or not).
    pub secure_cookies: bool,
    /// `--participant-cookie-days` and `--retention-days`, which the consent page states.
    pub cookie_days: u32,
    pub retention_days: Option<u32>,
    /// Wakes the replay verification of submitted trials.
    pub verifier: Arc<crate::verification::Verifier>,
    pub rate_limits: Arc<RateLimits>,
    /// Participants known to have consented (their requests skip the database read).
    pub consented: Arc<crate::consented::ConsentedParticipants>,
    /// Commits submitted trials in groups (one fsync for all waiting at once).
    pub trial_writer: crate::trials::writer::TrialWriter,
    /// How long a request may take (`--request-timeout-seconds`).
    pub request_timeout: Duration,
    /// The end of a crowdsourced study (`--completion-code`, `--completion-url`), if set.
    pub completion: Option<Arc<crate::recruitment::completion::Completion>>,
    /// `--plausibility-slack-seconds`: see `crate::trials::submit`'s real-time rule.
    pub plausibility_slack: Duration,
    /// Opens the recruiting services' ids in downloads (`--researcher-key`).
    pub researcher_key: Option<Arc<str>>,
    /// Downloads streamed at once and how long each waits for its client.
    pub downloads: Arc<crate::analysis::download_limit::DownloadLimit>,
    /// The licence and citation of the datasets (`--dataset-license`, `--dataset-citation`).
    pub dataset_terms: Arc<crate::analysis::dataset_description::Terms>,
    /// The planner's reference times per game (`--references`), read once at start.
    pub references: Arc<crate::analysis::reference::References>,
}

impl AppState {
    /// Fails on a `--balanced` name that is no game, so a typo cannot silently leave an
    /// experiment on uniform assignment, and on completion settings or a researcher key
    /// that cannot be right.
    /// Only then reads the store (the deployment's address key, made at the first start).
    pub async fn new(store: crate::db::Store, config: &ServeConfig) -> Result<Self, String> {
        let balanced = config
            .balanced
            .iter()
            .map(|name| {
                swarm_core::games::find(name)
                    .map(|g| g.name)
                    .ok_or_else(|| format!("--balanced: unknown game {name:?}"))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let completion = crate::recruitment::completion::Completion::from_config(config)?.map(Arc::new);
        let references = crate::analysis::reference::References::from_config(config.references.as_deref())?;
        let researcher_key = crate::researcher::check_key(config.researcher_key.as_deref())?.map(Arc::from);
        let addresses = crate::address_hash::AddressHasher::load(&store.pool)
            .await
            .map_err(|e| format!("the address key cannot be read or stored: {e}"))?;
        // Servers sharing a PostgreSQL share their rate limits through it.
        let shared_buckets = match store.backend {
            crate::db::Backend::Postgres => {
                Some(crate::shared_buckets::SharedBuckets::new(&config.store.database_url)?)
            }
            crate::db::Backend::Sqlite => None,
        };
        Ok(Self {
            trial_writer: crate::trials::writer::TrialWriter::spawn(store.clone()),
            store,
            contact: config.contact.as_deref().map(Arc::from),
            balanced: balanced.into(),
            results_cache: Arc::default(),
            consented: Arc::default(),
            secure_cookies: config.secure_cookies,
            cookie_days: config.participant_cookie_days.max(1),
            retention_days: config.retention_days,
            verifier: Arc::default(),
            rate_limits: Arc::new(RateLimits::from_config(config, shared_buckets, addresses)),
            request_timeout: Duration::from_secs(config.request_timeout_seconds.max(1)),
            completion,
            plausibility_slack: Duration::from_secs(config.plausibility_slack_seconds),
            researcher_key,
            downloads: Arc::new(crate::analysis::download_limit::DownloadLimit::new(
                config.download_streams,
                Duration::from_secs(config.download_send_timeout_seconds.max(1)),
            )),
            dataset_terms: Arc::new(crate::analysis::dataset_description::Terms {
                license: config.dataset_license.clone(),
                citation: config.dataset_citation.clone(),
            }),
            references: Arc::new(references),
        })
    }

    /// The part the participant middleware needs.
    pub fn participants(&self) -> ParticipantState {
        ParticipantState {
            pool: self.store.pool.clone(),
            consented: self.consented.clone(),
            rate_limits: self.rate_limits.clone(),
            secure_cookies: self.secure_cookies,
            cookie_lifetime: crate::participant::cookie_lifetime(self.cookie_days),
        }
    }
}
