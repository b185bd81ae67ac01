//! The replay page's strings: the status line and the end's lines, pure so they are tested.

use swarm_core::controller::ai_trial::AiOutcome;
use swarm_core::record::Outcome;
use swarm_core::trial_run::End;

use super::session::Agreement;
use crate::text::seconds;

/// Where the replay stands: "Tick 120 of 3,600 (2.0 s of 60.0 s), playing at 1×".
pub fn position(tick: u32, last: u32, playing: bool, speed: &str) -> String {
    let pace = if playing {
        format!("playing at {speed}×")
    } else {
        "paused".to_owned()
    };
    format!(
        "Tick {tick} of {last} ({} s of {} s), {pace}.",
        seconds(tick),
        seconds(last)
    )
}

/// A seek under way: "Seeking to 51.9 s (at 12.0 s)…".
pub fn seeking(target: u32, tick: u32) -> String {
    format!("Seeking to {} s (at {} s)…", seconds(target), seconds(tick))
}

/// How the game ended, as the replay found it.
pub fn ending(end: End, tick: u32) -> String {
    match end {
        End::Won => format!("Won at tick {tick} ({} s).", seconds(tick)),
        End::TimeLimit => format!("The time limit ended it at tick {tick} ({} s).", seconds(tick)),
        End::Inactivity => format!("Ended in the idle pause at tick {tick} ({} s).", seconds(tick)),
        End::Stopped => format!("Stopped by its player at tick {tick} ({} s).", seconds(tick)),
        End::Left => format!("Its page was left at tick {tick} ({} s).", seconds(tick)),
    }
}

/// What the replay's end says of the stored record: the same outcome, tick and final state,
/// or where they part.
pub fn agreement(a: &Agreement, stored: Outcome, stored_ticks: u32) -> String {
    if !a.outcome_agrees || !a.ticks_agree {
        return format!(
            "This replay does not give the stored result ({} at tick {stored_ticks}).",
            stored.as_str()
        );
    }
    match a.hash_agrees {
        Some(true) => format!(
            "The same result as the server's replay, to the final state (hash {}).",
            a.final_hash
        ),
        Some(false) => format!(
            "The same result, but the final state differs from the server's (hash {}).",
            a.final_hash
        ),
        None => format!("The same result as stored (final-state hash {}).", a.final_hash),
    }
}

/// The race's line: how the controller's trial ends.
pub fn race(preset: &str, outcome: AiOutcome, ticks: u32) -> String {
    match outcome {
        AiOutcome::Delivered => format!(
            "The automatic controller ({preset}, in orange) delivers at {} s.",
            seconds(ticks)
        ),
        AiOutcome::Timeout => format!(
            "The automatic controller ({preset}, in orange) does not deliver within its {} s.",
            seconds(ticks)
        ),
        AiOutcome::Failed => format!(
            "The automatic controller ({preset}, in orange) loses the swarm at {} s.",
            seconds(ticks)
        ),
    }
}

pub const OVERVIEW: &str = "Overview: the player saw this before the first key";
pub const IDLE_PAUSE: &str = "Idle pause: 10 s without input";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lines_say_where_and_whether_it_agrees() {
        assert_eq!(
            position(120, 3600, true, "1"),
            "Tick 120 of 3600 (2.0 s of 60.0 s), playing at 1×."
        );
        assert_eq!(position(0, 60, false, "1"), "Tick 0 of 60 (0.0 s of 1.0 s), paused.");
        assert_eq!(ending(End::Won, 600), "Won at tick 600 (10.0 s).");
        let same = Agreement {
            outcome_agrees: true,
            ticks_agree: true,
            hash_agrees: Some(true),
            final_hash: "00ff".into(),
        };
        assert_eq!(
            agreement(&same, Outcome::Won, 600),
            "The same result as the server's replay, to the final state (hash 00ff)."
        );
        let other = Agreement {
            ticks_agree: false,
            ..same
        };
        assert_eq!(
            agreement(&other, Outcome::Won, 600),
            "This replay does not give the stored result (won at tick 600)."
        );
    }
}
