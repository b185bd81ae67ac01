//! How spread out the player kept the swarm: √ of its covariance's trace (the RMS distance
//! of the robots from their mean, world units), over the ticks played.

use super::{ticks, TickState};

fn spreads(states: &[TickState]) -> impl Iterator<Item = f64> + '_ {
    ticks(states).iter().filter_map(|s| s.spread.map(f64::from))
}

/// The spread averaged over the ticks played.
pub fn mean_spread(states: &[TickState]) -> Option<f64> {
    let (sum, n) = spreads(states).fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// The largest spread at any tick played.
pub fn largest_spread(states: &[TickState]) -> Option<f64> {
    spreads(states).reduce(f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_largest_over_the_ticks_played_not_the_start() {
        let at = |spread: f32| TickState {
            spread: Some(spread),
            ..TickState::default()
        };
        let states = [at(100.0), at(1.0), at(2.0), at(6.0)];
        assert_eq!(mean_spread(&states), Some(3.0));
        assert_eq!(largest_spread(&states), Some(6.0));
        assert_eq!(mean_spread(&states[..1]), None);
    }
}
