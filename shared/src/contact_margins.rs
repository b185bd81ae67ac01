//! rapier's contact margins for swarms of small robots.
//!
//! rapier sizes its contact margins (the prediction distance 0.02 at which a pair starts
//! to carry contacts, the allowed penetration 0.005, the broad phase's loosening) in units
//! of `IntegrationParameters::length_unit`, 1 by default. Every game keeps its robots at
//! least as big as "Varying number" at its largest swarm (500 robots, radius 2/√500 ≈
//! 0.089), where those margins are a fifth of a radius or less, as Box2D's were for the
//! original. Below that size the absolute margins grow relative to the robots: at 10,000
//! robots (radius 0.02) every robot keeps pairs with neighbours a whole radius away, and
//! the step cost 188 ms natively instead of 23 ms (docs/performance.md, "Physics step").
//! So the length unit follows the smallest robot below that reference size and stays 1
//! for every game scene: every game's physics, and so every recorded trial's replay, is
//! unchanged (the fixtures' hashes check it).

/// The smallest robot radius of any game, "Varying number" with 500 robots (2/√500 =
/// 0.08944…), rounded down so that the game's own f32 radius is never below it.
pub const REFERENCE_ROBOT_RADIUS: f32 = 0.0894;

/// rapier's `length_unit` for a scene whose smallest robot has radius `smallest_radius`:
/// 1 down to the reference radius, then proportional to the radius.
pub fn length_unit(smallest_radius: f32) -> f32 {
    (smallest_radius / REFERENCE_ROBOT_RADIUS).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::games::varying_number;

    #[test]
    fn every_game_size_keeps_rapiers_default_unit() {
        for n in 1..=500 {
            assert_eq!(length_unit(varying_number::radius(n)), 1.0, "n = {n}");
        }
        assert_eq!(length_unit(0.15), 1.0, "the journal maze's robots");
    }

    #[test]
    fn smaller_robots_scale_the_margins_with_their_size() {
        let at_10k = length_unit(varying_number::radius(10_000));
        assert!((at_10k - 0.02 / REFERENCE_ROBOT_RADIUS).abs() < 1e-6, "{at_10k}");
        assert!(length_unit(varying_number::radius(2000)) < length_unit(varying_number::radius(1000)));
    }
}
