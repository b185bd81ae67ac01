//! Which trials each client address has in the verification queue, so that
//! `--pending-per-address` can bound them. Kept in this server's memory only: the store
//! never holds an address (the consent says so). Each address (by its keyed hash,
//! `crate::address_hash`, never the address itself) keeps
//! the ids this server admitted from it; those no longer pending (judged, or never stored)
//! are dropped when the address is at its bound, the only time the store is asked, and an
//! address quiet for an hour is forgotten. Servers sharing a store each bound their own
//! share (docs/deploy.md).

use std::collections::HashMap;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use crate::address_hash::AddressHash;

/// How long an address's list is kept after its last admission.
const FORGET_AFTER: Duration = Duration::from_secs(3600);
/// Admissions between two sweeps of forgotten addresses.
const SWEEP_EVERY: u32 = 1024;

pub struct PendingByAddress {
    pub bound: u32,
    inner: Mutex<Inner>,
}

#[derive(Default)]
struct Inner {
    lists: HashMap<AddressHash, Admitted>,
    since_sweep: u32,
}

struct Admitted {
    ids: Vec<String>,
    last: Instant,
}

impl PendingByAddress {
    /// `None` when `bound` is 0 (no bound).
    pub fn new(bound: u32) -> Option<Self> {
        (bound > 0).then(|| Self {
            bound,
            inner: Mutex::default(),
        })
    }

    /// The ids admitted from `key` and not yet dropped, if there are as many as the bound:
    /// only then must the store say which are still pending.
    pub fn at_bound(&self, key: AddressHash) -> Option<Vec<String>> {
        let inner = self.inner.lock().unwrap();
        let ids = &inner.lists.get(&key)?.ids;
        (ids.len() >= self.bound as usize).then(|| ids.clone())
    }

    /// Keeps, of `key`'s ids, only those in `pending` (the store's answer to [`Self::at_bound`];
    /// ids admitted meanwhile stay).
    pub fn keep_only(&self, key: AddressHash, asked: &[String], pending: &[String]) {
        let mut inner = self.inner.lock().unwrap();
        if let Some(list) = inner.lists.get_mut(&key) {
            list.ids.retain(|id| !asked.contains(id) || pending.contains(id));
        }
    }

    /// Notes trial `id` as admitted from `key` at `now`.
    pub fn admitted(&self, key: AddressHash, id: String, now: Instant) {
        let mut inner = self.inner.lock().unwrap();
        inner.since_sweep += 1;
        if inner.since_sweep >= SWEEP_EVERY {
            inner.since_sweep = 0;
            inner
                .lists
                .retain(|_, list| now.duration_since(list.last) < FORGET_AFTER);
        }
        let list = inner.lists.entry(key).or_insert_with(|| Admitted {
            ids: Vec::new(),
            last: now,
        });
        list.last = now;
        if !list.ids.contains(&id) {
            list.ids.push(id);
        }
    }

    #[cfg(test)]
    fn addresses(&self) -> usize {
        self.inner.lock().unwrap().lists.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn address(last: u8) -> AddressHash {
        crate::address_hash::AddressHasher::with_key(b"test").hash(std::net::IpAddr::from([192, 0, 2, last]))
    }

    #[test]
    fn the_store_is_asked_only_at_the_bound_and_judged_trials_make_room() {
        let queue = PendingByAddress::new(2).unwrap();
        let now = Instant::now();
        queue.admitted(address(1), "a".into(), now);
        assert_eq!(queue.at_bound(address(1)), None);
        queue.admitted(address(1), "b".into(), now);
        queue.admitted(address(1), "b".into(), now);
        assert_eq!(queue.at_bound(address(1)), Some(vec!["a".into(), "b".into()]));
        assert_eq!(queue.at_bound(address(2)), None, "another address has its own");
        // "a" was judged; "c" came in while the store was asked.
        let asked = queue.at_bound(address(1)).unwrap();
        queue.admitted(address(1), "c".into(), now);
        queue.keep_only(address(1), &asked, &["b".into()]);
        assert_eq!(queue.at_bound(address(1)), Some(vec!["b".into(), "c".into()]));
    }

    #[test]
    fn a_quiet_address_is_forgotten() {
        let queue = PendingByAddress::new(5).unwrap();
        let t0 = Instant::now();
        queue.admitted(address(1), "a".into(), t0);
        let later = t0 + FORGET_AFTER + Duration::from_secs(1);
        for n in 0..SWEEP_EVERY {
            queue.admitted(address(2), n.to_string(), later);
        }
        assert_eq!(queue.addresses(), 1);
    }

    #[test]
    fn zero_means_no_bound() {
        assert!(PendingByAddress::new(0).is_none());
    }
}
