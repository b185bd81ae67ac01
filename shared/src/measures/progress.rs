//! The games' own progress where winning is not all-or-nothing: robot positioning's goals
//! held, foraging's food brought home. `None` in every other game.

use super::TickState;

/// Robot positioning: the largest share of goals held by robots at once (1 when won).
pub fn goals_held_best(states: &[TickState]) -> Option<f64> {
    states
        .iter()
        .filter_map(|s| s.goals_held.map(f64::from))
        .reduce(f64::max)
}

/// Foraging: the food brought home by the trial's end.
pub fn food_collected(states: &[TickState]) -> Option<f64> {
    states.last()?.food_collected.map(f64::from)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn best_share_held_and_food_at_the_end() {
        let at = |held: f32, food: u32| TickState {
            goals_held: Some(held),
            food_collected: Some(food),
            ..TickState::default()
        };
        let states = [at(0.0, 0), at(0.5, 1), at(0.25, 3)];
        assert_eq!(goals_held_best(&states), Some(0.5));
        assert_eq!(food_collected(&states), Some(3.0));
        assert_eq!(goals_held_best(&[TickState::default()]), None);
    }
}
