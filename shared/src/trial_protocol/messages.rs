//! The trial API's messages. Field order is the order on the wire; optional fields are left
//! out when absent, except where the API has always sent `null` (a trial's `user_agent`).
//! A client ignores fields it does not know (the server may add some without breaking
//! deployed pages); the server refuses unknown fields in what it is sent, naming them.

use serde::{Deserialize, Serialize};

use crate::game::ParameterValue;
use crate::input::InputLog;
use crate::outcome::{EndReason, Outcome};
use crate::record::{TrialRecord, MAX_REPORTED_RATE};

/// `POST /api/trials/start`. A person's start names the game alone; an automatic
/// controller's (`/watch`) names its preset and may choose the world's parameter and seed.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartRequest {
    pub game: String,
    /// An automatic controller's trial: its preset.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<String>,
    /// Absent means the game's default variant.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub variant: Option<String>,
    /// AI trials only: the world's parameter and seed (drawn when absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parameter: Option<ParameterValue>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
}

impl StartRequest {
    /// A person's start of `game`: the server assigns everything else.
    pub fn person(game: &str) -> Self {
        StartRequest {
            game: game.to_owned(),
            ..Default::default()
        }
    }
}

/// The answer to a start: the trial handed out.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Started {
    pub trial_id: String,
    pub game: String,
    /// The server always names it; absent or null is read as the game's default variant.
    #[serde(default)]
    pub variant: Option<String>,
    pub parameter: ParameterValue,
    pub seed: u64,
    /// An AI trial's preset; absent for a person's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<String>,
}

/// The browser's report of how smoothly a trial ran, outside the replayed record: simulated
/// ticks and frames per wall second over its running phase. Never verified; each rate
/// optional (a page may measure neither).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameReport {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ticks_per_second: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frames_per_second: Option<f64>,
}

impl FrameReport {
    /// Refuses a rate outside 0..=[`MAX_REPORTED_RATE`] (the client caps what it measures
    /// there, so such a rate was not sent by our page), naming it.
    pub fn validate(&self) -> Result<(), String> {
        for (name, value) in [
            ("ticks_per_second", self.ticks_per_second),
            ("frames_per_second", self.frames_per_second),
        ] {
            if let Some(v) = value {
                if !(0.0..=MAX_REPORTED_RATE).contains(&v) {
                    return Err(format!(
                        "diagnostics.{name} must be between 0 and {MAX_REPORTED_RATE}, not {v}"
                    ));
                }
            }
        }
        Ok(())
    }
}

/// `POST /api/trials`: a finished trial's record and the page's frame report. The trial id
/// is text on the wire; a reader may take it as a stricter type (the server reads a UUID,
/// so a malformed id is refused where the body is read, naming the field).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Submission<Id = String> {
    pub trial_id: Id,
    pub record: TrialRecord,
    /// Absent when none was measured (and in submissions from before it existed); `null` is
    /// not a report, and is refused like any other malformed one.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "present")]
    pub diagnostics: Option<FrameReport>,
}

/// An optional field that, when present, must be a value (not `null`).
fn present<'de, T: Deserialize<'de>, D: serde::Deserializer<'de>>(deserializer: D) -> Result<Option<T>, D::Error> {
    T::deserialize(deserializer).map(Some)
}

/// Where a trial is in replay verification, as the API shows it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TrialStatus {
    /// Stored, awaiting its replay.
    Pending,
    /// The replay confirmed the record.
    Verified,
    /// The replay contradicted it (the view's `rejection_reason` says how).
    Rejected,
}

impl TrialStatus {
    pub const ALL: [TrialStatus; 3] = [TrialStatus::Pending, TrialStatus::Verified, TrialStatus::Rejected];

    pub fn as_str(self) -> &'static str {
        match self {
            TrialStatus::Pending => "pending",
            TrialStatus::Verified => "verified",
            TrialStatus::Rejected => "rejected",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.as_str() == name)
    }
}

/// The server's receipt for a submission: `pending` for a new trial, a resubmission's status
/// so far.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Receipt {
    pub id: String,
    pub status: TrialStatus,
}

/// `GET /api/trials/{id}/status`: where a trial's verification is (the end screen asks
/// again while it is pending).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StatusView {
    pub id: String,
    pub status: TrialStatus,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rejection_reason: Option<String>,
}

/// `GET /api/trials/{id}`: one trial as its participant may see it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialView {
    pub id: String,
    pub participant_id: String,
    pub game: String,
    pub variant: String,
    pub parameter: ParameterValue,
    pub seed: u64,
    pub outcome: Outcome,
    /// Why an abandoned trial ended, once stated or replayed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_reason: Option<EndReason>,
    pub completion_ticks: u32,
    pub completion_seconds: f64,
    /// Where the game's measure is not a time: the share saved, once the replay found it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub score: Option<f64>,
    /// Its runs' keys in alphabetical order (`{"k":4,"n":3}`), as this view has always
    /// sent them; a reader takes them in any order.
    #[serde(serialize_with = "keys_sorted")]
    pub input: InputLog,
    /// Sent as `null` when the browser named none.
    pub user_agent: Option<String>,
    /// `live` or `ai`.
    pub source: String,
    /// The automatic controller's preset (source `ai`); absent for a person's trial.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<String>,
    pub status: TrialStatus,
    /// Why a rejected trial was rejected; absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rejection_reason: Option<String>,
    pub created_at: String,
    /// The trial's replay page ([`super::paths::replay`]): always given, since this view is
    /// its sender's, who may watch it in every status (pending and rejected included); to
    /// anyone else the page shows it once verified.
    pub replay_url: String,
}

/// Every error answer of the API: `{"error": "what is wrong"}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ErrorBody {
    pub error: String,
}

/// Writes `value` as a `serde_json::Value` does: object keys in alphabetical order.
fn keys_sorted<T: Serialize, S: serde::Serializer>(value: &T, serializer: S) -> Result<S::Ok, S::Error> {
    serde_json::to_value(value)
        .map_err(serde::ser::Error::custom)?
        .serialize(serializer)
}
