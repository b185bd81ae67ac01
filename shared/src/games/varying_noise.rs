//! "Varying noise" (the original's "pyramid building", docs/original.md P2.4): eight robots, pushed
//! with the arrow keys at force 50 with no ramp, build a pyramid of six blocks on the short wall
//! while Brownian noise of 0–200 % of the control force shakes every robot.
//!
//! Noise: per robot per tick a force of magnitude U[0, level·50/100] in a uniform direction,
//! added to the control force (the paper's ẋ = u + m·(cos ψ, sin ψ), m ~ U[0, M]).
//!
//! Departures: the parameter is the noise level in percent of the control force, 0..=200 in
//! steps of 2 (the original stored `level` = percent/20 as the string "0.0"…"10.0"), and the
//! draw is uniform over those 101 levels (the original's `toFixed(1)` rounding gave the two
//! end levels half the probability of the others).

use crate::game::GameDefinition;

/// The game; its one source of truth is `shared/experiments/varying-noise.json`.
pub static GAME: std::sync::LazyLock<GameDefinition> =
    std::sync::LazyLock::new(|| crate::games::builtin(include_str!("../../experiments/varying-noise.json")));

#[cfg(test)]
mod tests {
    use super::*;
    use crate::game::ParameterValue;

    #[test]
    fn noise_scales_with_the_level_up_to_twice_the_control_force() {
        let noise = |p: u32| {
            GAME.scene(&ParameterValue::Integer(p), None, 1)
                .unwrap()
                .noise_max_force
        };
        assert_eq!(noise(0), 0.0);
        assert_eq!(noise(200), 100.0);
        let scene = GAME.scene(&ParameterValue::Integer(100), None, 1).unwrap();
        assert_eq!(scene.noise_max_force, 50.0);
        assert_eq!(scene.robots.len(), 8);
        assert_eq!((scene.workpieces.len(), scene.goals.len()), (6, 6));
        assert!(GAME.scene(&ParameterValue::Integer(201), None, 1).is_err());
        assert!(GAME.scene(&ParameterValue::Integer(7), None, 1).is_err());
    }
}
