//! A participant's rights over their data (issue 31): what is stored about them
//! ([`stored`], for `/my-data` and its JSON download) and their withdrawal, which deletes
//! every row about them in one transaction on either store: their trials (their own and the
//! automatic controller's runs they started), their starts and held levels
//! (`crate::trials::withdrawn`), their recruiter ids ([`recruitments`]) and their
//! participant row. Their starts are first counted per level and day into
//! `withdrawn_starts`, which keeps no id, so a level's attrition figures stay honest.
//!
//! Asked for by the participant on `/my-data` (the id from their cookie) or by the
//! researcher (`swarmcontrol withdraw`, by our id or a recruiting service's).

pub mod recruitments;
pub mod stored;

use std::fmt;

use crate::db::Store;
use crate::trials::withdrawn::{self, ErasedTrials};

/// What one withdrawal deleted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Deleted {
    /// 1, or 0 when no participant had that id (nothing else is then deleted either).
    pub participants: u64,
    pub trials: ErasedTrials,
    pub recruitments: u64,
}

impl fmt::Display for Deleted {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let t = &self.trials;
        write!(
            f,
            "{} participant, {} trials, {} automatic controller runs, {} trial starts, {} held levels, {} recruiter ids \
             ({} starts kept as withdrawn counts)",
            self.participants, t.trials, t.ai_trials, t.starts, t.held_levels, self.recruitments, t.counted
        )
    }
}

/// Deletes everything stored about the participant `id` (our id, the cookie's value), in
/// one transaction. Every server's results tables drop the trials at their next read: the
/// deletes bump `results_epoch`.
pub async fn withdraw(store: &Store, id: &str) -> sqlx::Result<Deleted> {
    let mut tx = store.pool.begin().await?;
    let trials = withdrawn::erase(&mut tx, id).await?;
    let recruitments = recruitments::erase(&mut tx, id).await?;
    let participants = sqlx::query("DELETE FROM participants WHERE id = $1")
        .bind(id)
        .execute(&mut *tx)
        .await?
        .rows_affected();
    tx.commit().await?;
    Ok(Deleted {
        participants,
        trials,
        recruitments,
    })
}
