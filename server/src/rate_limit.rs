//! Rate limits: token buckets per client address and per participant, so one script cannot
//! flood the store with trials or participants, while a classroom behind one address still
//! plays. A bucket holds a quarter minute's worth of requests (bursts: a browser flushing
//! its queue of unsent trials) and refills at the configured rate per minute.
//!
//! With a SQLite store (one server) the buckets live in this process's memory; with
//! PostgreSQL, where several servers share the store behind a load balancer, they live in
//! the database (`shared_buckets.rs`), so the limits hold for the site, not per server.

use std::collections::HashMap;
use std::hash::Hash;
use std::net::{IpAddr, SocketAddr};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use axum::extract::{ConnectInfo, Request};
use axum::http::{Extensions, HeaderMap, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use uuid::Uuid;

use crate::address_hash::{AddressHash, AddressHasher};
use crate::error::ApiError;
use crate::shared_buckets::SharedBuckets;
use crate::trials::pending_addresses::PendingByAddress;

/// Buckets kept before full ones (idle clients) are dropped.
const PRUNE_AT: usize = 10_000;

/// One limit: `per_minute` requests (or units of cost) of a key, in bursts of up to a
/// quarter of that (or of a chosen size: [`RateLimiter::with_burst`]).
pub struct RateLimiter<K> {
    per_minute: u32,
    capacity: f64,
    buckets: Mutex<HashMap<K, Bucket>>,
}

#[derive(Clone, Copy)]
struct Bucket {
    tokens: f64,
    at: Instant,
}

impl<K: Hash + Eq + Copy> RateLimiter<K> {
    /// `None` for 0: no limit.
    pub fn new(per_minute: u32) -> Option<Self> {
        (per_minute > 0).then(|| Self {
            per_minute,
            capacity: (f64::from(per_minute) / 4.0).max(1.0),
            buckets: Mutex::new(HashMap::new()),
        })
    }

    /// `per_minute` units in bursts of up to `burst` (at least one unit); `None` for 0.
    pub fn with_burst(per_minute: u32, burst: u32) -> Option<Self> {
        Self::new(per_minute).map(|limit| Self {
            capacity: f64::from(burst.max(1)),
            ..limit
        })
    }

    fn refill_per_second(&self) -> f64 {
        f64::from(self.per_minute) / 60.0
    }

    /// Takes one request of `key` at `now`; `Err` with the wait until the next one is
    /// allowed when the bucket is empty.
    pub fn take(&self, key: K, now: Instant) -> Result<(), Duration> {
        self.take_cost(key, 1.0, now)
    }

    /// Takes `cost` units of `key` at `now` (a cost above the burst size takes a whole
    /// burst: the bucket must be full); `Err` with the wait until they are there.
    pub fn take_cost(&self, key: K, cost: f64, now: Instant) -> Result<(), Duration> {
        let cost = cost.clamp(0.0, self.capacity);
        let rate = self.refill_per_second();
        let mut buckets = self.buckets.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        if buckets.len() >= PRUNE_AT {
            let capacity = self.capacity;
            buckets.retain(|_, b| b.tokens + now.duration_since(b.at).as_secs_f64() * rate < capacity);
        }
        let bucket = buckets.entry(key).or_insert(Bucket {
            tokens: self.capacity,
            at: now,
        });
        let tokens = (bucket.tokens + now.duration_since(bucket.at).as_secs_f64() * rate).min(self.capacity);
        bucket.at = now;
        if tokens >= cost {
            bucket.tokens = tokens - cost;
            Ok(())
        } else {
            bucket.tokens = tokens;
            Err(Duration::from_secs_f64((cost - tokens) / rate))
        }
    }

    /// Drops the buckets that have refilled by `now` (as a new one would be): run every few
    /// seconds by `crate::forgetting`, so no bucket outlives its window by long.
    pub fn forget_full(&self, now: Instant) {
        let (capacity, rate) = (self.capacity, self.refill_per_second());
        let mut buckets = self.buckets.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        buckets.retain(|_, b| b.tokens + now.duration_since(b.at).as_secs_f64() * rate < capacity);
    }

    pub fn per_minute(&self) -> u32 {
        self.per_minute
    }

    /// Takes one request of `key` from the database's bucket of the same size and rate.
    /// The database failing lets the request through (it would fail at its own query).
    async fn take_shared(&self, shared: &SharedBuckets, key: &str, cost: f64) -> Result<(), Duration> {
        let cost = cost.clamp(0.0, self.capacity);
        match shared.take(key, cost, self.capacity, self.refill_per_second()).await {
            Ok(taken) => taken,
            Err(e) => {
                tracing::warn!("shared rate limit unavailable, request let through: {e}");
                Ok(())
            }
        }
    }
}

/// The limits of one server.
pub struct RateLimits {
    /// Keyed by the address's hash (`crate::address_hash`), as every limit on addresses is.
    pub per_address: Option<RateLimiter<AddressHash>>,
    pub per_participant: Option<RateLimiter<Uuid>>,
    /// The header a trusted reverse proxy puts the client's address in (its last entry
    /// counts, the one the proxy appended); without it, the connection's peer address.
    pub forwarded_header: Option<String>,
    /// The buckets in the database when servers share it (PostgreSQL); `None`: in memory.
    pub shared: Option<SharedBuckets>,
    /// The replay verification's share of an address: ticks of submitted trials a minute
    /// (`--replay-ticks-per-address`), in bursts of up to a minute's worth.
    pub replay_ticks_per_address: Option<RateLimiter<AddressHash>>,
    /// Trials a participant may have pending verification (`--pending-per-participant`).
    pub pending_per_participant: Option<u32>,
    /// Trials an address may have pending verification (`--pending-per-address`).
    pub pending_per_address: Option<PendingByAddress>,
    /// What every limit on addresses counts an address by: its keyed hash.
    pub addresses: AddressHasher,
}

impl RateLimits {
    /// The limits `config` sets, counted in `shared` when servers share the store.
    pub fn from_config(
        config: &crate::config::ServeConfig,
        shared: Option<SharedBuckets>,
        addresses: AddressHasher,
    ) -> Self {
        Self {
            per_address: RateLimiter::new(config.rate_limit_address),
            per_participant: RateLimiter::new(config.rate_limit_participant),
            forwarded_header: config.forwarded_header.clone(),
            shared,
            replay_ticks_per_address: RateLimiter::with_burst(
                config.replay_ticks_per_address,
                config.replay_ticks_per_address,
            ),
            pending_per_participant: (config.pending_per_participant > 0).then_some(config.pending_per_participant),
            pending_per_address: PendingByAddress::new(config.pending_per_address),
            addresses,
        }
    }

    /// The client's address of a request, as far as this server can know it.
    pub fn client_address(&self, headers: &HeaderMap, peer: Option<SocketAddr>) -> Option<IpAddr> {
        if let Some(name) = &self.forwarded_header {
            let forwarded = headers
                .get_all(name.as_str())
                .iter()
                .filter_map(|v| v.to_str().ok())
                .flat_map(|v| v.split(','))
                .filter_map(|part| part.trim().parse::<IpAddr>().ok())
                .next_back();
            if forwarded.is_some() {
                return forwarded;
            }
        }
        peer.map(|p| p.ip())
    }

    /// Counts a request from `address`; the 429 to answer when it is over the limit.
    pub async fn check_address(&self, address: Option<IpAddr>) -> Result<(), TooMany> {
        let (Some(limit), Some(address)) = (&self.per_address, address) else {
            return Ok(());
        };
        let address = self.addresses.hash(address);
        let taken = match &self.shared {
            Some(shared) => limit.take_shared(shared, &format!("address:{address}"), 1.0).await,
            None => limit.take(address, Instant::now()),
        };
        taken.map_err(|wait| TooMany {
            wait,
            what: format!("from this address (at most {} a minute)", limit.per_minute()),
        })
    }

    /// Counts a submitted trial's `ticks` against its address's replay budget; the 429 to
    /// answer when the address has sent more replay work than its budget allows.
    pub async fn check_replay_ticks(&self, address: Option<IpAddr>, ticks: u64) -> Result<(), TooMany> {
        let (Some(limit), Some(address)) = (&self.replay_ticks_per_address, address) else {
            return Ok(());
        };
        let address = self.addresses.hash(address);
        let cost = ticks as f64;
        let taken = match &self.shared {
            Some(shared) => {
                limit
                    .take_shared(shared, &format!("replay-ticks:{address}"), cost)
                    .await
            }
            None => limit.take_cost(address, cost, Instant::now()),
        };
        taken.map_err(|wait| TooMany {
            wait,
            what: format!(
                "to verify from this address (at most {} simulated ticks of trials a minute)",
                limit.per_minute()
            ),
        })
    }

    pub async fn check_participant(&self, participant: Uuid) -> Result<(), TooMany> {
        let Some(limit) = &self.per_participant else {
            return Ok(());
        };
        let taken = match &self.shared {
            Some(shared) => {
                limit
                    .take_shared(shared, &format!("participant:{participant}"), 1.0)
                    .await
            }
            None => limit.take(participant, Instant::now()),
        };
        taken.map_err(|wait| TooMany {
            wait,
            what: format!("from this participant (at most {} a minute)", limit.per_minute()),
        })
    }
}

/// A request over a limit: 429 with `Retry-After` and a JSON message.
#[derive(Debug)]
pub struct TooMany {
    wait: Duration,
    what: String,
}

impl TooMany {
    /// Over a limit `what` names ("pending verification from this participant ..."),
    /// with the wait until a retry may pass.
    pub fn new(wait: Duration, what: String) -> Self {
        Self { wait, what }
    }

    fn retry_after_seconds(&self) -> u64 {
        self.wait.as_secs() + u64::from(self.wait.subsec_nanos() > 0)
    }
}

impl IntoResponse for TooMany {
    fn into_response(self) -> Response {
        let seconds = self.retry_after_seconds();
        let message = format!("too many requests {}; try again in {seconds} s", self.what);
        let mut response = ApiError::new(StatusCode::TOO_MANY_REQUESTS, message).into_response();
        response.headers_mut().insert("retry-after", HeaderValue::from(seconds));
        response
    }
}

/// The peer address axum recorded for the connection, if it was served with connect info.
pub fn peer(req: &Request) -> Option<SocketAddr> {
    peer_in(req.extensions())
}

/// [`peer`] from a request's extensions (a handler's `Extensions` extractor).
pub fn peer_in(extensions: &Extensions) -> Option<SocketAddr> {
    extensions.get::<ConnectInfo<SocketAddr>>().map(|c| c.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bucket_allows_its_burst_then_refills_at_the_rate() {
        let limit = RateLimiter::new(60).unwrap(); // one a second, bursts of 15
        let t0 = Instant::now();
        for i in 0..15 {
            assert!(limit.take(1u8, t0).is_ok(), "request {i} of the burst");
        }
        let wait = limit.take(1u8, t0).unwrap_err();
        assert!((wait.as_secs_f64() - 1.0).abs() < 1e-9, "{wait:?}");
        assert!(limit.take(2u8, t0).is_ok(), "another key has its own bucket");
        assert!(limit.take(1u8, t0 + Duration::from_millis(500)).is_err());
        assert!(limit.take(1u8, t0 + Duration::from_millis(1001)).is_ok());
        // A long pause refills to the burst size, not beyond.
        let later = t0 + Duration::from_secs(3600);
        assert_eq!((0..20).filter(|_| limit.take(1u8, later).is_ok()).count(), 15);
    }

    #[test]
    fn a_refilled_bucket_is_forgotten_and_a_spent_one_kept() {
        let limit = RateLimiter::new(60).unwrap();
        let t0 = Instant::now();
        limit.take(1u8, t0).unwrap();
        limit.forget_full(t0);
        assert_eq!(limit.buckets.lock().unwrap().len(), 1, "not refilled yet");
        limit.forget_full(t0 + Duration::from_secs(2));
        assert_eq!(limit.buckets.lock().unwrap().len(), 0);
    }

    #[test]
    fn zero_means_no_limit() {
        assert!(RateLimiter::<u8>::new(0).is_none());
    }

    #[test]
    fn the_forwarded_address_counts_only_when_configured() {
        let mut headers = HeaderMap::new();
        headers.insert("x-forwarded-for", HeaderValue::from_static("203.0.113.9, 198.51.100.7"));
        let peer: SocketAddr = "127.0.0.1:4000".parse().unwrap();
        let mut limits = RateLimits {
            per_address: None,
            per_participant: None,
            forwarded_header: None,
            shared: None,
            replay_ticks_per_address: None,
            pending_per_participant: None,
            pending_per_address: None,
            addresses: AddressHasher::with_key(b"test"),
        };
        assert_eq!(limits.client_address(&headers, Some(peer)), Some(peer.ip()));
        limits.forwarded_header = Some("x-forwarded-for".into());
        assert_eq!(
            limits.client_address(&headers, Some(peer)),
            Some("198.51.100.7".parse().unwrap()),
            "the entry the proxy appended"
        );
        assert_eq!(limits.client_address(&HeaderMap::new(), Some(peer)), Some(peer.ip()));
    }

    #[test]
    fn a_cost_takes_that_many_units_and_one_above_the_burst_takes_a_full_bucket() {
        let limit = RateLimiter::with_burst(60_000, 60_000).unwrap(); // 1000 a second
        let t0 = Instant::now();
        assert!(limit.take_cost(1u8, 54_000.0, t0).is_ok());
        let wait = limit.take_cost(1u8, 54_000.0, t0).unwrap_err();
        assert!((wait.as_secs_f64() - 48.0).abs() < 1e-6, "{wait:?}");
        assert!(limit.take_cost(1u8, 6_000.0, t0).is_ok(), "what is left");
        assert!(
            limit.take_cost(2u8, 1e9, t0).is_ok(),
            "a full bucket pays for any one cost"
        );
        assert!(limit.take_cost(2u8, 1.0, t0).is_err());
    }

    #[test]
    fn retry_after_rounds_up() {
        let t = TooMany {
            wait: Duration::from_millis(1200),
            what: String::new(),
        };
        assert_eq!(t.retry_after_seconds(), 2);
    }
}
