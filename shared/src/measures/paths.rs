//! How far things went: the object's and the swarm mean's path lengths, and when the object
//! first moved.

use super::{ticks, TickState};
use crate::Vec2;

/// How far the object must be from its start to count as moved (world units): above the
/// solver's settling jitter, below any push a player means.
const MOTION_THRESHOLD: f32 = 0.01;

/// Length of the polyline through `points` (consecutive present points), world units.
fn path_length(points: impl Iterator<Item = Option<Vec2>>) -> Option<f64> {
    let mut last: Option<Vec2> = None;
    let mut total = None;
    for p in points.flatten() {
        let sum = total.get_or_insert(0.0);
        if let Some(l) = last {
            *sum += f64::from((p - l).length());
        }
        last = Some(p);
    }
    total
}

/// The object's path from the start to the end, in world units (the field is 20 wide).
pub fn object_path_length(states: &[TickState]) -> Option<f64> {
    path_length(states.iter().map(|s| s.object))
}

/// The swarm mean's path, in world units.
pub fn swarm_mean_path_length(states: &[TickState]) -> Option<f64> {
    path_length(states.iter().map(|s| s.swarm_mean))
}

/// The first tick (1 = the first input's) after which the object is more than
/// [`MOTION_THRESHOLD`] from where it started; `None` if it never moved or there is none.
pub fn ticks_to_object_motion(states: &[TickState]) -> Option<f64> {
    let start = states.first()?.object?;
    ticks(states)
        .iter()
        .position(|s| s.object.is_some_and(|p| (p - start).length() > MOTION_THRESHOLD))
        .map(|i| (i + 1) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An object pushed straight along x by `step` a tick for `n` ticks after a still start.
    fn straight_push(still: usize, n: usize, step: f32) -> Vec<TickState> {
        let at = |x: f32| TickState {
            object: Some(Vec2::new(x, 5.0)),
            swarm_mean: Some(Vec2::new(x - 1.0, 5.0)),
            ..TickState::default()
        };
        let mut states = vec![at(2.0); still + 1];
        states.extend((1..=n).map(|i| at(2.0 + step * i as f32)));
        states
    }

    #[test]
    fn a_straight_push_has_the_distance_pushed_as_its_path() {
        let states = straight_push(10, 50, 0.1);
        assert!((object_path_length(&states).unwrap() - 5.0).abs() < 1e-4);
        assert!((swarm_mean_path_length(&states).unwrap() - 5.0).abs() < 1e-4);
        assert_eq!(ticks_to_object_motion(&states), Some(11.0));
    }

    #[test]
    fn a_push_there_and_back_counts_both_ways() {
        let mut states = straight_push(0, 30, 0.1);
        let back: Vec<TickState> = states.iter().rev().skip(1).copied().collect();
        states.extend(back);
        assert!((object_path_length(&states).unwrap() - 6.0).abs() < 1e-4);
    }

    #[test]
    fn no_object_no_measure_and_a_still_one_never_moved() {
        let none = vec![TickState::default(); 5];
        assert_eq!(object_path_length(&none), None);
        assert_eq!(ticks_to_object_motion(&none), None);
        let still = straight_push(20, 0, 0.0);
        assert_eq!(object_path_length(&still), Some(0.0));
        assert_eq!(ticks_to_object_motion(&still), None);
    }
}
