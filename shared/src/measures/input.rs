//! How the player used the controls: the share of ticks with input, how often the input
//! changed, and how often they went idle into the pause.

use super::{ticks, TickState};
use crate::input::ControlInput;
use crate::time::TICK_HZ;

/// The share of ticks played with some input (a key held, the pointer down, a force), 0–1.
pub fn input_share(states: &[TickState]) -> Option<f64> {
    let played = ticks(states);
    let with = played.iter().filter(|s| s.input != ControlInput::default()).count();
    (!played.is_empty()).then(|| with as f64 / played.len() as f64)
}

/// Changes of input per simulated minute: each tick whose input differs from the tick
/// before's (the first tick's from nothing held).
pub fn input_changes_per_minute(states: &[TickState]) -> Option<f64> {
    let played = ticks(states);
    if played.is_empty() {
        return None;
    }
    let changes = states.windows(2).filter(|w| w[0].input != w[1].input).count();
    let minutes = played.len() as f64 / f64::from(TICK_HZ * 60);
    Some(changes as f64 / minutes)
}

/// How often the idle pause opened (ten seconds without input). How long each lasted is
/// wall time the log does not hold: the simulation stands still in it.
pub fn idle_pauses(states: &[TickState]) -> Option<f64> {
    Some(ticks(states).iter().filter(|s| s.paused).count() as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::{InputLog, InputRun};

    /// The states of a log as the replay gives them: the start, then a state per tick.
    fn states_of(runs: Vec<InputRun>) -> Vec<TickState> {
        let log = InputLog::from_runs(runs);
        std::iter::once(TickState::default())
            .chain(log.iter().map(|input| TickState {
                input,
                ..TickState::default()
            }))
            .collect()
    }

    #[test]
    fn a_known_log_s_share_and_changes() {
        // 10 ticks of right, 20 of nothing, 30 of up: 40 of 60 ticks with input, and three
        // changes (nothing → right → nothing → up) in one simulated second.
        let states = states_of(vec![
            InputRun::keys(10, 2),
            InputRun::keys(20, 0),
            InputRun::keys(30, 1),
        ]);
        assert!((input_share(&states).unwrap() - 40.0 / 60.0).abs() < 1e-12);
        assert!((input_changes_per_minute(&states).unwrap() - 180.0).abs() < 1e-9);
        assert_eq!(idle_pauses(&states), Some(0.0));
    }

    #[test]
    fn an_empty_replay_has_no_share() {
        assert_eq!(input_share(&states_of(vec![])), None);
        assert_eq!(input_changes_per_minute(&states_of(vec![])), None);
    }
}
