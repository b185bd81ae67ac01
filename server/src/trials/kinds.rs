//! What a stored trial is, typed: its verification status, its origin and its outcome, and
//! the few SQL conditions on them that must be literal text (SQLite uses a partial index
//! only when a query repeats the index's condition word for word). Each name is written
//! once, in the macros below, and both the enums and the SQL take it from there.

pub use swarm_core::record::{EndReason, Outcome};
use swarm_core::trial_protocol::TrialStatus;

/// The stored names of the statuses, origins and outcomes.
macro_rules! name {
    (pending) => {
        "pending"
    };
    (verified) => {
        "verified"
    };
    (rejected) => {
        "rejected"
    };
    (imported) => {
        "imported"
    };
    (live) => {
        "live"
    };
    (ai) => {
        "ai"
    };
    (won) => {
        "won"
    };
}

/// Where a trial is in replay verification. Live and AI trials are `Pending` until the
/// server has re-simulated their input log, then `Verified` or `Rejected`; imported trials
/// cannot be replayed and have the status `Imported` (in `analysis_trials`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Status {
    Pending,
    Verified,
    Rejected,
    Imported,
}

impl Status {
    pub const ALL: [Status; 4] = [Status::Pending, Status::Verified, Status::Rejected, Status::Imported];

    pub fn as_str(self) -> &'static str {
        match self {
            Status::Pending => name!(pending),
            Status::Verified => name!(verified),
            Status::Rejected => name!(rejected),
            Status::Imported => name!(imported),
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.as_str() == name)
    }

    /// A stored trial's status as the API shows it; `None` for an imported trial, which
    /// the API never shows (it is not in `trials`).
    pub fn shown(self) -> Option<TrialStatus> {
        TrialStatus::from_name(self.as_str())
    }
}

/// Who played a trial: a person on this site, the automatic controller on this site
/// (`/watch`), or a person on another platform whose export was imported. In `trials` the
/// `source` column holds the origin's name (live or ai); imported rows keep the import's
/// name as their source and have the origin imported.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Origin {
    Live,
    Ai,
    Imported,
}

impl Origin {
    pub const ALL: [Origin; 3] = [Origin::Live, Origin::Ai, Origin::Imported];

    pub fn as_str(self) -> &'static str {
        match self {
            Origin::Live => name!(live),
            Origin::Ai => name!(ai),
            Origin::Imported => name!(imported),
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|o| o.as_str() == name)
    }

    /// The origin of a row of `trials` from its `source` (the automatic controller's, or a
    /// person's).
    pub fn of_trials_source(source: &str) -> Self {
        if source == name!(ai) {
            Origin::Ai
        } else {
            Origin::Live
        }
    }
}

/// The analysable trials, over `analysis_trials`: verified by replay, or imported. The
/// results' rule, and what anyone but a trial's sender sees of it.
pub const ANALYSABLE: &str = concat!("status IN ('", name!(verified), "', '", name!(imported), "')");
/// Over `trials`: verified by replay (the analysable live and AI trials).
pub const VERIFIED: &str = concat!("status = '", name!(verified), "'");
/// Over `trials`: awaiting verification (the condition of the partial index `trials_pending`).
pub const PENDING: &str = concat!("status = '", name!(pending), "'");
/// Over `trials`: not analysed, awaiting a verdict or rejected (the condition of the partial
/// index `trials_unverified`).
pub const UNVERIFIED: &str = concat!("status IN ('", name!(pending), "', '", name!(rejected), "')");
/// Over `trials`: a won trial.
pub const WON: &str = concat!("outcome = '", name!(won), "'");
/// Over `trials`: the automatic controller's trials, and people's.
pub const AI_SOURCE: &str = concat!("source = '", name!(ai), "'");
pub const HUMAN_SOURCE: &str = concat!("source <> '", name!(ai), "'");
/// Over `trial_assignments`: people's starts (the automatic controller's have its preset).
pub const PEOPLES_START: &str = "controller IS NULL";
/// Over `trial_assignments`: people's starts whose record has not been stored (the
/// condition of the partial index `trial_assignments_unreported`).
pub const UNREPORTED_START: &str = "controller IS NULL AND reported_at IS NULL";
/// Over `trials`: not a trial whose page went away while it ran (its player's word): such
/// trials count toward neither a completion code nor the balanced assignment.
pub const NOT_LEFT: &str = "(end_reason IS NULL OR end_reason <> 'left')";
/// Over `trials`: the origin of a row, as `analysis_trials` gives it.
pub const ORIGIN_OF_SOURCE: &str = concat!(
    "CASE WHEN source = '",
    name!(ai),
    "' THEN '",
    name!(ai),
    "' ELSE '",
    name!(live),
    "' END"
);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for s in Status::ALL {
            assert_eq!(Status::from_name(s.as_str()), Some(s));
        }
        for o in Origin::ALL {
            assert_eq!(Origin::from_name(o.as_str()), Some(o));
        }
        assert_eq!(Status::from_name("unverified"), None);
        for s in TrialStatus::ALL {
            assert_eq!(Status::from_name(s.as_str()).and_then(Status::shown), Some(s));
        }
        assert_eq!(Status::Imported.shown(), None);
        assert_eq!(Origin::of_trials_source("ai"), Origin::Ai);
        assert_eq!(Origin::of_trials_source("live"), Origin::Live);
    }

    #[test]
    fn the_sql_conditions_are_the_partial_indexes_own() {
        // The migrations' partial indexes, word for word (see the module's comment).
        let migrations = [
            include_str!("../../../migrations/sqlite/20261214000004_unverified_index.sql"),
            include_str!("../../../migrations/sqlite/20261215000001_shared_store.sql"),
        ]
        .concat();
        assert!(migrations.contains(&format!("WHERE {UNVERIFIED};")), "{UNVERIFIED}");
        assert!(migrations.contains(&format!("WHERE {PENDING};")), "{PENDING}");
        for attrition in [
            include_str!("../../../migrations/sqlite/20261219000004_attrition.sql"),
            include_str!("../../../migrations/postgres/20261219000004_attrition.sql"),
        ] {
            assert!(
                attrition.contains(&format!("WHERE {UNREPORTED_START};")),
                "{UNREPORTED_START}"
            );
            assert!(
                attrition.contains(&format!("WHERE {PEOPLES_START};")),
                "{PEOPLES_START}"
            );
        }
        assert_eq!(
            NOT_LEFT,
            format!("(end_reason IS NULL OR end_reason <> '{}')", EndReason::Left.as_str())
        );
        assert_eq!(ANALYSABLE, "status IN ('verified', 'imported')");
        assert_eq!(WON, format!("outcome = '{}'", Outcome::Won.as_str()));
        assert_eq!(ORIGIN_OF_SOURCE, "CASE WHEN source = 'ai' THEN 'ai' ELSE 'live' END");
    }
}
