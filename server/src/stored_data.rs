//! What the server stores about a participant, in one list: every column of the tables
//! that hold participant data is either named here with the plain words the consent page
//! shows (`crate::views::consent`) and how long it is kept, or listed as not personal.
//! server/tests/consent_scope.rs reads the schema of the database a real server made and
//! fails on a column found in neither list, so a new column cannot be stored unannounced.
//! Self-contained (no crate imports): that test includes this file as it is.

/// How long a stored field is kept (the page words it with the server's settings).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kept {
    /// With the research data, for as long as the study's data are kept (until a withdrawal).
    WithTheData,
    /// Until `--retention-days` after it was stored or seen last (until a withdrawal when
    /// it is not set).
    RetentionDays,
    /// Minutes: deleted once its rate-limit window has passed (`crate::forgetting`).
    Minutes,
}

/// A thing stored, as the consent page names it.
pub struct StoredField {
    /// `table.column`s that hold it.
    pub columns: &'static [&'static str],
    /// Plain words for a participant.
    pub what: &'static str,
    pub kept: Kept,
}

/// Tables holding data about participants (or derived from their requests).
#[allow(dead_code)] // read by server/tests/consent_scope.rs
pub const PARTICIPANT_TABLES: &[&str] = &[
    "participants",
    "trial_assignments",
    "trials",
    "recruitments",
    "rate_limit_buckets",
];

pub const STORED: &[StoredField] = &[
    StoredField {
        columns: &[
            "participants.id",
            "trial_assignments.participant_id",
            "trials.participant_id",
            "recruitments.participant_id",
        ],
        what: "A random id for your browser (also kept in a cookie on your computer), so your games can be told \
               apart from other people's. It is not your name and says nothing about who you are.",
        kept: Kept::WithTheData,
    },
    StoredField {
        columns: &["participants.created_at", "participants.consented_at"],
        what: "When your browser first came to this site, and when you agreed to this page.",
        kept: Kept::WithTheData,
    },
    StoredField {
        columns: &[
            "trials.outcome",
            "trials.completion_ticks",
            "trials.input_log",
            "trials.end_reason",
            "trials.score",
            "trials.final_hash",
            "trials.started_at",
            "trials.created_at",
            "trial_assignments.created_at",
            "trial_assignments.reported_at",
        ],
        what: "For each game you play: which game and level, what you did in it (the commands you gave, tick by \
               tick), how it ended, how long it took, and when you started and finished it (or left it).",
        kept: Kept::WithTheData,
    },
    StoredField {
        columns: &["trials.client_ticks_per_second", "trials.client_frames_per_second"],
        what: "How fast the game ran in your browser (frames per second), to tell a slow computer from a slow player.",
        kept: Kept::WithTheData,
    },
    StoredField {
        columns: &["trials.user_agent"],
        what: "Your browser's user-agent string (which browser and operating system you use), with each game.",
        kept: Kept::RetentionDays,
    },
    StoredField {
        columns: &[
            "recruitments.service",
            "recruitments.external_id",
            "recruitments.study_id",
            "recruitments.session_id",
            "recruitments.first_seen_at",
            "recruitments.last_seen_at",
        ],
        what: "Only if a recruiting service (Prolific, Mechanical Turk) sent you, and only once you agree: the ids it \
               gave us for you, the study and your submission, and when you came with them, so the researchers can \
               confirm your participation and pay you. They are never published or shown on this site.",
        kept: Kept::RetentionDays,
    },
    StoredField {
        columns: &["rate_limit_buckets.bucket"],
        what: "To stop floods of requests, a count of requests per network address: the address only as a keyed \
               hash (never the address itself), and per browser id.",
        kept: Kept::Minutes,
    },
];

/// Columns that say nothing about a person: ids of rows, the game and level the site
/// assigned, the study's definitions, and the server's own bookkeeping.
#[allow(dead_code)] // read by server/tests/consent_scope.rs
pub const NOT_PERSONAL: &[&str] = &[
    "trial_assignments.trial_id",
    "trial_assignments.game",
    "trial_assignments.variant",
    "trial_assignments.parameter",
    "trial_assignments.seed",
    "trial_assignments.controller",
    "trial_assignments.recruitment_id",
    "trial_assignments.hold_id",
    "trial_assignments.held_since",
    "trial_assignments.definition_version",
    "trials.id",
    "trials.game",
    "trials.variant",
    "trials.parameter",
    "trials.seed",
    "trials.controller",
    "trials.definition_version",
    "trials.source",
    "trials.status",
    "trials.rejection_reason",
    "trials.verified_seq",
    "trials.claimed_by",
    "trials.claim_expires_at",
    "recruitments.id",
    "rate_limit_buckets.tokens",
    "rate_limit_buckets.at_ms",
    "rate_limit_buckets.allowed",
];

/// Who may watch a game's replay, in the words the consent page and `/my-data` both say (and
/// docs/deploy.md, "Participants' data"): the replay page (`/trials/{id}/replay`) shows a
/// verified trial to anyone with its link, and a withdrawal deletes it with the trial.
#[allow(dead_code)] // server/tests/consent_scope.rs includes this file and does not read it
pub const REPLAYS_ARE_PUBLIC: &str = "A verified game's replay (the game played back from your recorded \
     inputs) can be watched by anyone who has its link; withdrawing deletes your replays with your games.";
