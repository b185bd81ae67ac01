//! What the browser reports about how smoothly a trial ran, beside its record and outside
//! the replay: simulated ticks per wall second (below 60: the game ran in slow motion, the
//! frame's time budget cutting ticks) and frames per second, over the running phase. Stored
//! as sent and never verified; the data dictionary says so. A submission without it (an old
//! client's, an outbox entry from before) is accepted as before.

use serde::Deserialize;

/// The highest rate accepted: the client caps what it measures at this, so a larger or
/// negative one was not sent by our page.
pub use swarm_core::record::MAX_REPORTED_RATE as MAX_RATE;

/// The optional `diagnostics` object of `POST /api/trials`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClientDiagnostics {
    #[serde(default)]
    pub ticks_per_second: Option<f64>,
    #[serde(default)]
    pub frames_per_second: Option<f64>,
}

impl ClientDiagnostics {
    /// Refuses a rate outside 0..=[`MAX_RATE`], naming it.
    pub fn validate(&self) -> Result<(), String> {
        for (name, value) in [
            ("ticks_per_second", self.ticks_per_second),
            ("frames_per_second", self.frames_per_second),
        ] {
            if let Some(v) = value {
                if !(0.0..=MAX_RATE).contains(&v) {
                    return Err(format!("diagnostics.{name} must be between 0 and {MAX_RATE}, not {v}"));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rates_in_range_pass_and_others_are_named() {
        let ok = ClientDiagnostics {
            ticks_per_second: Some(59.9),
            frames_per_second: Some(0.0),
        };
        assert_eq!(ok.validate(), Ok(()));
        assert_eq!(ClientDiagnostics::default().validate(), Ok(()));
        let slow = ClientDiagnostics {
            frames_per_second: Some(-1.0),
            ..ok
        };
        assert_eq!(
            slow.validate(),
            Err("diagnostics.frames_per_second must be between 0 and 1000, not -1".into())
        );
        let fast = ClientDiagnostics {
            ticks_per_second: Some(1000.5),
            ..ok
        };
        assert!(fast.validate().unwrap_err().starts_with("diagnostics.ticks_per_second"));
    }
}
