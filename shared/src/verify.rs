//! Replay verification: a submitted record is believed only if re-simulating its seed and
//! input log gives exactly the outcome and completion ticks it claims. The original stored
//! whatever time a browser posted; here a forged time, a forged outcome or a log played on
//! another seed is caught by the same deterministic core that the browser ran.

use std::fmt;

use crate::record::{replay, Outcome, RecordError, TrialRecord};

/// Why a replay disagrees with its record.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mismatch {
    Outcome { claimed: Outcome, replayed: Outcome },
    CompletionTicks { claimed: u32, replayed: u32 },
}

impl fmt::Display for Mismatch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Outcome { claimed, replayed } => write!(
                f,
                "the record claims {} but its input log replays to {}",
                claimed.as_str(),
                replayed.as_str()
            ),
            Self::CompletionTicks { claimed, replayed } => write!(
                f,
                "the record claims completion after {claimed} ticks but its input log replays to {replayed}"
            ),
        }
    }
}

/// The verdict on a record that is well formed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    Verified,
    Rejected(Mismatch),
}

/// Replays `record` and compares; an invalid record is an error, not a verdict.
pub fn verify(record: &TrialRecord) -> Result<Verdict, RecordError> {
    let result = replay(record)?;
    Ok(if result.outcome != record.outcome {
        Verdict::Rejected(Mismatch::Outcome {
            claimed: record.outcome,
            replayed: result.outcome,
        })
    } else if result.ticks != record.completion_ticks {
        Verdict::Rejected(Mismatch::CompletionTicks {
            claimed: record.completion_ticks,
            replayed: result.ticks,
        })
    } else {
        Verdict::Verified
    })
}
