//! Participants known to have consented, kept in memory so their requests skip a database
//! read. Its own module: the shared state (`state.rs`) keeps it and the participant
//! middleware reads and fills it.

use uuid::Uuid;

/// Participants known to have consented, so their requests need no database read. Safe to
/// keep in memory, and with several servers on one database: consent is withdrawn only
/// with the participant (`crate::withdrawal`), whose cookie the withdrawal clears, so no
/// request names them again; everyone else is read from the database. Bounded: when full it starts again empty (a read each for a while).
#[derive(Default)]
pub struct ConsentedParticipants {
    ids: std::sync::Mutex<std::collections::HashSet<Uuid>>,
}

/// About 10 MB of ids at most.
const CONSENTED_KEPT: usize = 250_000;

impl ConsentedParticipants {
    pub fn contains(&self, id: &Uuid) -> bool {
        self.ids
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .contains(id)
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
        ids.insert(id);
    }
}
