//! Participants known to have consented, kept in memory so their requests skip a database
//! read. Its own module: the shared state (`state.rs`) keeps it and the participant
//! middleware reads and fills it.

use std::time::{Duration, Instant};

use uuid::Uuid;

/// Participants known to have consented, so their requests need no database read. Each is
/// kept for a minute ([`KEPT_FOR`]), then read again: a withdrawal deletes the participant
/// in the store (`crate::withdrawal`), by the web page (which also forgets them here and
/// clears their cookies) or by `swarmcontrol withdraw` or another server, and a cookie
/// that still names them must find no participant within that minute on every server, not
/// a known one with no row behind it. Bounded: when full it starts again empty (a read
/// each for a while).
#[derive(Default)]
pub struct ConsentedParticipants {
    ids: std::sync::Mutex<std::collections::HashMap<Uuid, Instant>>,
}

/// About 10 MB of ids at most.
const CONSENTED_KEPT: usize = 250_000;

/// How long a participant read from the store is trusted without a read: one read a
/// minute per active participant, and a withdrawal elsewhere seen within a minute.
const KEPT_FOR: Duration = Duration::from_secs(60);

impl ConsentedParticipants {
    pub fn contains(&self, id: &Uuid) -> bool {
        self.ids
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .get(id)
            .is_some_and(|since| since.elapsed() < KEPT_FOR)
    }

    /// Forgets a withdrawn participant.
    pub fn remove(&self, id: &Uuid) {
        self.ids
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .remove(id);
    }

    pub fn insert(&self, id: Uuid) {
        let mut ids = self.ids.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        if ids.len() >= CONSENTED_KEPT {
            ids.clear();
        }
        ids.insert(id, Instant::now());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_participant_is_trusted_for_a_minute_then_read_again() {
        let kept = ConsentedParticipants::default();
        let id = Uuid::new_v4();
        assert!(!kept.contains(&id));
        kept.insert(id);
        assert!(kept.contains(&id));
        kept.ids.lock().unwrap().insert(id, Instant::now() - KEPT_FOR);
        assert!(!kept.contains(&id), "stale after a minute");
        kept.insert(id);
        kept.remove(&id);
        assert!(!kept.contains(&id));
    }
}
