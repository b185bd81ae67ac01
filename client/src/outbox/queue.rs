//! The outbox's pure part: a queued trial ([`Entry`]), its storage key, the backoff, what a
//! server's answer means for it ([`classify`]) and which trial is due when ([`Pacer`]).

use std::collections::BTreeSet;

use serde::{Deserialize, Serialize};

use swarm_core::trial_protocol::Receipt;

use crate::api::{self, Reply};

/// The start of every outbox key in `localStorage`; the trial id follows. The version is for
/// a future change of the entry's shape.
pub const KEY_PREFIX: &str = "swarmcontrol.outbox.v1.";
/// The wait after the first failed attempt; it doubles with each failure.
pub const FIRST_RETRY_MS: f64 = 2_000.0;
/// The longest wait between two attempts of one trial.
pub const MAX_RETRY_MS: f64 = 300_000.0;
/// The longest `Retry-After` obeyed (a broken header must not park a trial for days).
pub const MAX_RETRY_AFTER_MS: f64 = 3_600_000.0;
/// The shortest timer: a trial that cannot be taken off the queue never makes a busy loop.
const MIN_TIMER_MS: f64 = 1_000.0;

/// One trial waiting for the server's acknowledgement.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Entry {
    pub trial_id: String,
    /// The exact body of `POST /api/trials` ([`api::submit_body`]).
    pub body: String,
    /// Failed attempts so far.
    #[serde(default)]
    pub attempts: u32,
    /// Wall-clock time (ms since the epoch, `Date.now()`, which survives page loads) of the
    /// next attempt.
    #[serde(default)]
    pub next_attempt_ms: f64,
    /// When the trial was queued, for the console.
    #[serde(default)]
    pub queued_at_ms: f64,
}

impl Entry {
    pub fn new(trial_id: &str, body: String, now_ms: f64) -> Self {
        Self {
            trial_id: trial_id.to_owned(),
            body,
            attempts: 0,
            next_attempt_ms: now_ms,
            queued_at_ms: now_ms,
        }
    }

    pub fn key(&self) -> String {
        key_for(&self.trial_id)
    }

    /// When it is due: its schedule, or now if the schedule is further away than any wait
    /// this module sets (the computer's clock was turned back).
    pub fn due_at(&self, now_ms: f64) -> f64 {
        let t = self.next_attempt_ms;
        if !t.is_finite() || t > now_ms + MAX_RETRY_AFTER_MS {
            now_ms
        } else {
            t
        }
    }

    /// The entry after a failed attempt at `now_ms`: one more failure, the next attempt after
    /// the backoff or the server's `Retry-After`, whichever is later.
    pub fn failed(&self, now_ms: f64, retry_after_ms: Option<f64>) -> Self {
        let attempts = self.attempts.saturating_add(1);
        let wait = backoff_ms(attempts, &self.trial_id).max(retry_after_ms.unwrap_or(0.0));
        Self {
            attempts,
            next_attempt_ms: now_ms + wait,
            ..self.clone()
        }
    }

    pub fn encode(&self) -> String {
        serde_json::to_string(self).expect("an entry of strings and numbers serialises")
    }

    /// Reads the entry stored under `key`; an error says what is wrong with it.
    pub fn decode(key: &str, text: &str) -> Result<Self, String> {
        let entry: Self = serde_json::from_str(text).map_err(|e| format!("not an outbox entry ({e})"))?;
        if Some(entry.trial_id.as_str()) != trial_id_of(key) {
            return Err(format!("the entry is for trial {:?}, not for its key", entry.trial_id));
        }
        if entry.body.is_empty() {
            return Err("the entry has no body".to_owned());
        }
        Ok(entry)
    }
}

pub fn key_for(trial_id: &str) -> String {
    format!("{KEY_PREFIX}{trial_id}")
}

/// The trial id of an outbox key; `None` for any other key of the site.
pub fn trial_id_of(key: &str) -> Option<&str> {
    key.strip_prefix(KEY_PREFIX).filter(|id| !id.is_empty())
}

/// The wait after the `failures`-th failed attempt: 2 s, 4 s, 8 s … at most 5 minutes, each
/// shortened by up to a quarter by an amount drawn from the trial id and the attempt, so that
/// the trials of many players who lost the server together do not all come back together.
pub fn backoff_ms(failures: u32, trial_id: &str) -> f64 {
    let failures = failures.max(1);
    let doublings = failures.min(30) - 1;
    let full = (FIRST_RETRY_MS * 2f64.powi(doublings as i32)).min(MAX_RETRY_MS);
    full * (1.0 - 0.25 * jitter(trial_id, failures))
}

/// A number in [0, 1), fixed for a trial id and attempt (FNV-1a).
fn jitter(trial_id: &str, failures: u32) -> f64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for byte in trial_id.bytes().chain(failures.to_le_bytes()) {
        hash ^= u64::from(byte);
        hash = hash.wrapping_mul(0x0100_0000_01b3);
    }
    (hash >> 11) as f64 / (1u64 << 53) as f64
}

/// `Retry-After` in milliseconds: delay-seconds (what this server sends), at most
/// [`MAX_RETRY_AFTER_MS`]. The HTTP-date form is ignored (the backoff still applies).
pub fn retry_after_ms(header: Option<&str>) -> Option<f64> {
    let seconds: u64 = header?.trim().parse().ok()?;
    Some((seconds as f64 * 1000.0).min(MAX_RETRY_AFTER_MS))
}

/// What an attempt's answer means for the trial.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// The server has it (201 stored now, 200 stored before): off the queue.
    Acknowledged(Receipt),
    /// Not now: kept for a later attempt.
    Retry {
        reason: String,
        retry_after_ms: Option<f64>,
    },
    /// Refused for good: off the queue.
    Refused(String),
}

/// Reads the answer to a submission of `trial_id` (`Err`: there was none).
pub fn classify(trial_id: &str, reply: &Result<Reply, String>) -> Verdict {
    let retry = |reason: String, retry_after: Option<&str>| Verdict::Retry {
        reason,
        retry_after_ms: retry_after_ms(retry_after),
    };
    let reply = match reply {
        Err(message) => return retry(message.clone(), None),
        Ok(reply) => reply,
    };
    let (status, body) = (reply.status, reply.body.as_str());
    let retry_after = reply.retry_after.as_deref();
    match status {
        // Only the server's receipt for this very trial counts: a 200 page of something in
        // between (a captive portal, a proxy) is no proof that the trial is stored.
        200..=299 => match api::parse_receipt(status, body) {
            Ok(receipt) if receipt.id.eq_ignore_ascii_case(trial_id) => Verdict::Acknowledged(receipt),
            Ok(receipt) => retry(format!("the server acknowledged trial {} instead", receipt.id), None),
            Err(reason) => retry(reason, None),
        },
        // A request timeout and a rate limit are about this moment, not this record.
        408 | 429 => retry(api::error_text(status, body), retry_after),
        // The same body is as large next time, whoever said it.
        413 => Verdict::Refused(api::error_text(status, body)),
        // The API's refusals of the record or the trial id (404 not this participant's
        // trial, 409 another record already stored under it, 422 invalid): the same body
        // gets the same answer on every attempt, so keeping it would only retry for ever.
        400..=499 if api::server_error(body).is_some() => Verdict::Refused(api::error_text(status, body)),
        // 5xx, and a 4xx page that is not the API's (a proxy or a maintenance page): later.
        _ => retry(api::error_text(status, body), retry_after),
    }
}

/// What the page waiting for a trial is told after each attempt.
#[derive(Clone, Debug, PartialEq)]
pub enum Delivery {
    Stored(Receipt),
    /// Not acknowledged yet; `on_device`: kept in `localStorage` (false: in this page only).
    Queued {
        reason: String,
        on_device: bool,
    },
    Refused(String),
}

impl Delivery {
    pub(super) fn from_verdict(verdict: Verdict, on_device: bool) -> Self {
        match verdict {
            Verdict::Acknowledged(receipt) => Self::Stored(receipt),
            Verdict::Retry { reason, .. } => Self::Queued { reason, on_device },
            Verdict::Refused(reason) => Self::Refused(reason),
        }
    }

    pub(super) fn is_final(&self) -> bool {
        !matches!(self, Self::Queued { .. })
    }
}

/// Which trial a page sends next, one at a time (pure: the plumbing asks it with the queue
/// as stored now, so trials queued by other tabs are seen too).
#[derive(Debug, Default)]
pub struct Pacer {
    /// This page's just-finished trials: sent first, at once.
    urgent: BTreeSet<String>,
    /// A page load: every queued trial is tried once now, whatever its schedule (the player
    /// is back; the backoff resumes from the attempts stored).
    sweep: bool,
    /// Sent in this round: a round ends, whatever the answers.
    sent: BTreeSet<String>,
}

impl Pacer {
    pub fn page_loaded(&mut self) {
        self.sweep = true;
    }

    pub fn submitted(&mut self, trial_id: &str) {
        self.urgent.insert(trial_id.to_owned());
    }

    /// The next trial of this round to send, or `None`: the round is over.
    pub fn pick(&mut self, entries: &[Entry], now_ms: f64) -> Option<Entry> {
        let unsent = |e: &&Entry| !self.sent.contains(&e.trial_id);
        let chosen = entries
            .iter()
            .filter(unsent)
            .find(|e| self.urgent.contains(&e.trial_id))
            .or_else(|| {
                entries
                    .iter()
                    .filter(unsent)
                    .filter(|e| self.sweep || e.due_at(now_ms) <= now_ms)
                    .min_by(|a, b| a.due_at(now_ms).total_cmp(&b.due_at(now_ms)))
            })
            .cloned();
        match &chosen {
            Some(entry) => {
                self.urgent.remove(&entry.trial_id);
                self.sent.insert(entry.trial_id.clone());
            }
            None => {
                self.sweep = false;
                self.urgent.clear();
                self.sent.clear();
            }
        }
        chosen
    }

    /// When the next round is due: the earliest schedule of the queue; `None` when empty.
    pub fn wake_at(&self, entries: &[Entry], now_ms: f64) -> Option<f64> {
        entries
            .iter()
            .map(|e| e.due_at(now_ms))
            .min_by(f64::total_cmp)
            .map(|t| t.max(now_ms + MIN_TIMER_MS))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ID: &str = "0b9c5f3e-6d0e-4c3a-9a53-0c6c6c1d2e3f";

    fn reply(status: u16, body: &str) -> Result<Reply, String> {
        Ok(Reply {
            status,
            body: body.to_owned(),
            retry_after: None,
        })
    }

    fn receipt(id: &str, status: &str) -> String {
        format!(r#"{{"id":"{id}","status":"{status}"}}"#)
    }

    fn entry(id: &str, next_attempt_ms: f64) -> Entry {
        Entry {
            next_attempt_ms,
            ..Entry::new(id, format!(r#"{{"trial_id":"{id}"}}"#), 0.0)
        }
    }

    #[test]
    fn the_backoff_doubles_from_two_seconds_to_five_minutes_with_a_bounded_jitter() {
        let full = [2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 128.0, 256.0, 300.0, 300.0];
        for (i, seconds) in full.iter().enumerate() {
            let failures = i as u32 + 1;
            for id in [ID, "another-trial", "x"] {
                let wait = backoff_ms(failures, id);
                assert!(
                    wait <= seconds * 1000.0 && wait >= seconds * 750.0,
                    "failure {failures} of {id}: {wait} ms"
                );
                assert_eq!(wait, backoff_ms(failures, id), "the same trial and attempt wait alike");
            }
        }
        assert!(backoff_ms(u32::MAX, ID) <= MAX_RETRY_MS);
        assert_eq!(backoff_ms(0, ID), backoff_ms(1, ID), "never less than the first wait");
        let spread: BTreeSet<u64> = (0..50).map(|i| backoff_ms(3, &format!("trial-{i}")) as u64).collect();
        assert!(spread.len() > 40, "trials that failed together spread out: {spread:?}");
    }

    #[test]
    fn retry_after_takes_seconds_and_is_bounded() {
        assert_eq!(retry_after_ms(Some("7")), Some(7000.0));
        assert_eq!(retry_after_ms(Some(" 12 ")), Some(12_000.0));
        assert_eq!(retry_after_ms(Some("999999999")), Some(MAX_RETRY_AFTER_MS));
        assert_eq!(retry_after_ms(Some("Wed, 21 Oct 2015 07:28:00 GMT")), None);
        assert_eq!(retry_after_ms(Some("-3")), None);
        assert_eq!(retry_after_ms(None), None);
    }

    #[test]
    fn a_failure_schedules_the_next_attempt_after_the_backoff_or_the_retry_after() {
        let e = Entry::new(ID, "{}".into(), 1_000.0);
        assert_eq!((e.attempts, e.next_attempt_ms, e.queued_at_ms), (0, 1_000.0, 1_000.0));
        let once = e.failed(5_000.0, None);
        assert_eq!(once.attempts, 1);
        assert_eq!(once.next_attempt_ms, 5_000.0 + backoff_ms(1, ID));
        let twice = once.failed(10_000.0, None);
        assert_eq!(twice.next_attempt_ms, 10_000.0 + backoff_ms(2, ID));
        let told = twice.failed(20_000.0, Some(60_000.0));
        assert_eq!(told.next_attempt_ms, 80_000.0, "Retry-After is later than the backoff");
        let short = twice.failed(20_000.0, Some(1_000.0));
        assert_eq!(
            short.next_attempt_ms,
            20_000.0 + backoff_ms(3, ID),
            "the backoff is later"
        );
        assert_eq!((told.body.as_str(), told.queued_at_ms), ("{}", 1_000.0));
    }

    #[test]
    fn acknowledgements_take_the_trial_off_the_queue() {
        for status in [200, 201] {
            assert_eq!(
                classify(ID, &reply(status, &receipt(ID, "pending"))),
                Verdict::Acknowledged(Receipt {
                    id: ID.into(),
                    status: swarm_core::trial_protocol::TrialStatus::Pending
                })
            );
        }
        let upper = receipt(&ID.to_uppercase(), "verified");
        assert!(matches!(classify(ID, &reply(200, &upper)), Verdict::Acknowledged(_)));
    }

    #[test]
    fn a_2xx_that_is_not_this_trials_receipt_is_retried() {
        let portal = classify(ID, &reply(200, "<html>Sign in to the Wi-Fi</html>"));
        assert!(
            matches!(&portal, Verdict::Retry { reason, .. } if reason.starts_with("the server's answer was not understood")),
            "{portal:?}"
        );
        let other = classify(ID, &reply(201, &receipt("someone-else", "pending")));
        assert!(matches!(other, Verdict::Retry { reason, .. } if reason.contains("someone-else")));
    }

    #[test]
    fn no_answer_timeouts_rate_limits_and_server_errors_are_retried() {
        assert_eq!(
            classify(ID, &Err("could not reach the server (Failed to fetch)".into())),
            Verdict::Retry {
                reason: "could not reach the server (Failed to fetch)".into(),
                retry_after_ms: None
            }
        );
        let limited = Ok(Reply {
            status: 429,
            body: r#"{"error":"too many requests from this participant (at most 120 a minute); try again in 3 s"}"#
                .into(),
            retry_after: Some("3".into()),
        });
        assert_eq!(
            classify(ID, &limited),
            Verdict::Retry {
                reason: "too many requests from this participant (at most 120 a minute); try again in 3 s".into(),
                retry_after_ms: Some(3000.0)
            }
        );
        for status in [408, 500, 502, 503, 504] {
            assert!(
                matches!(
                    classify(ID, &reply(status, r#"{"error":"busy"}"#)),
                    Verdict::Retry { .. }
                ),
                "{status}"
            );
        }
        let unavailable = Ok(Reply {
            status: 503,
            body: "<html>maintenance</html>".into(),
            retry_after: Some("120".into()),
        });
        assert!(matches!(
            classify(ID, &unavailable),
            Verdict::Retry { retry_after_ms: Some(ms), .. } if ms == 120_000.0
        ));
    }

    #[test]
    fn the_apis_refusals_drop_the_trial_with_the_servers_message() {
        let refusals = [
            (404, "no trial x was started by this participant"),
            (409, "trial x was already submitted with a different record"),
            (422, "record.seed is 1 but trial was assigned seed 2"),
            (413, "the request body is larger than 1048576 bytes"),
            (400, "the body is not JSON"),
        ];
        for (status, message) in refusals {
            let body = format!(r#"{{"error":"{message}"}}"#);
            assert_eq!(
                classify(ID, &reply(status, &body)),
                Verdict::Refused(message.into()),
                "{status}"
            );
        }
        assert_eq!(
            classify(ID, &reply(413, "<html>Request Entity Too Large</html>")),
            Verdict::Refused("the server answered HTTP 413".into()),
            "too large is too large whoever says it"
        );
    }

    #[test]
    fn a_4xx_page_that_is_not_the_apis_answer_is_retried() {
        // A proxy's or a maintenance page's 404 or 403 says nothing about the trial.
        for status in [403, 404] {
            assert!(matches!(
                classify(ID, &reply(status, "<html>Not here</html>")),
                Verdict::Retry { .. }
            ));
        }
    }

    #[test]
    fn entries_round_trip_and_corrupt_ones_are_refused() {
        let e = Entry::new(
            ID,
            r#"{"trial_id":"x","record":{"input":[{"n":3,"k":4}]}}"#.into(),
            1.7e12,
        )
        .failed(1.7e12, None);
        assert_eq!(e.key(), format!("swarmcontrol.outbox.v1.{ID}"));
        assert_eq!(trial_id_of(&e.key()), Some(ID));
        assert_eq!(Entry::decode(&e.key(), &e.encode()).unwrap(), e);
        assert!(Entry::decode(&e.key(), "{not json").is_err());
        assert!(Entry::decode(&e.key(), "null").is_err());
        assert!(Entry::decode(&e.key(), r#"{"trial_id":"0b9c5f3e-6d0e-4c3a-9a53-0c6c6c1d2e3f"}"#).is_err());
        assert!(Entry::decode(
            &e.key(),
            r#"{"trial_id":"0b9c5f3e-6d0e-4c3a-9a53-0c6c6c1d2e3f","body":""}"#
        )
        .is_err());
        assert!(
            Entry::decode(&key_for("other"), &e.encode()).is_err(),
            "filed under another id"
        );
        // Only the id and the body are needed: the rest defaults to "due now".
        let minimal = Entry::decode(&e.key(), &format!(r#"{{"trial_id":"{ID}","body":"b","extra":1}}"#)).unwrap();
        assert_eq!((minimal.attempts, minimal.next_attempt_ms), (0, 0.0));
        assert_eq!(trial_id_of("swarmcontrol.outbox.v1."), None);
        assert_eq!(trial_id_of("consent"), None);
    }

    #[test]
    fn a_schedule_beyond_any_wait_is_due_now() {
        let now = 1_000_000.0;
        assert_eq!(entry(ID, now + 5_000.0).due_at(now), now + 5_000.0);
        assert_eq!(
            entry(ID, now + MAX_RETRY_AFTER_MS).due_at(now),
            now + MAX_RETRY_AFTER_MS
        );
        assert_eq!(
            entry(ID, now + MAX_RETRY_AFTER_MS + 1.0).due_at(now),
            now,
            "the clock went back"
        );
        assert_eq!(entry(ID, f64::NAN).due_at(now), now);
    }

    fn round(pacer: &mut Pacer, entries: &[Entry], now: f64) -> Vec<String> {
        let mut sent = Vec::new();
        while let Some(e) = pacer.pick(entries, now) {
            sent.push(e.trial_id);
            assert!(sent.len() <= entries.len(), "a round ends");
        }
        sent
    }

    #[test]
    fn a_page_load_sends_every_trial_once_then_the_schedule_rules() {
        let entries = [entry("a", 50_000.0), entry("b", 10_000.0), entry("c", 0.0)];
        let mut pacer = Pacer::default();
        assert_eq!(
            round(&mut pacer, &entries, 5_000.0),
            ["c"],
            "before the load: only what is due"
        );
        pacer.page_loaded();
        assert_eq!(round(&mut pacer, &entries, 5_000.0), ["c", "b", "a"], "earliest first");
        assert_eq!(round(&mut pacer, &entries, 5_000.0), ["c"], "the sweep was one round");
        assert_eq!(round(&mut pacer, &entries, 20_000.0), ["c", "b"]);
    }

    #[test]
    fn a_new_trial_goes_first_and_at_once() {
        let entries = [entry("old", 0.0), entry("later", 90_000.0), entry("new", 90_000.0)];
        let mut pacer = Pacer::default();
        pacer.submitted("new");
        assert_eq!(round(&mut pacer, &entries, 1_000.0), ["new", "old"]);
        pacer.submitted("gone");
        assert_eq!(
            round(&mut pacer, &entries[..1], 1_000.0),
            ["old"],
            "an id no longer queued is skipped"
        );
        assert_eq!(round(&mut pacer, &entries[1..], 1_000.0), Vec::<String>::new());
    }

    #[test]
    fn the_timer_wakes_for_the_earliest_trial_but_never_in_a_busy_loop() {
        let pacer = Pacer::default();
        assert_eq!(pacer.wake_at(&[], 0.0), None, "an empty queue sets no timer");
        let entries = [entry("a", 30_000.0), entry("b", 12_000.0)];
        assert_eq!(pacer.wake_at(&entries, 10_000.0), Some(12_000.0));
        assert_eq!(pacer.wake_at(&entries, 11_900.0), Some(11_900.0 + MIN_TIMER_MS));
        assert_eq!(pacer.wake_at(&entries, 40_000.0), Some(41_000.0));
    }

    #[test]
    fn deliveries_say_whether_the_trial_is_on_this_device() {
        let queued = Delivery::from_verdict(
            Verdict::Retry {
                reason: "down".into(),
                retry_after_ms: None,
            },
            false,
        );
        assert_eq!(
            queued,
            Delivery::Queued {
                reason: "down".into(),
                on_device: false
            }
        );
        assert!(!queued.is_final());
        assert!(Delivery::from_verdict(Verdict::Refused("no".into()), true).is_final());
    }
}
