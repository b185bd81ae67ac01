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

use crate::game::{robots_at, GameDefinition, InputModel, Materials, ParameterDomain, ParameterValue, Scene, WinTest};
use crate::games::pyramid;
use crate::rng::SimRng;
use crate::time::TICK_HZ;
use crate::visualization::Visualization;

pub const ROBOTS: u32 = 8;
pub const RADIUS: f32 = 0.5;
pub const ROBOT_FORCE: f32 = 50.0;

/// Noise force at `percent` of the control force.
pub fn noise_max_force(percent: u32) -> f32 {
    ROBOT_FORCE * percent as f32 / 100.0
}

pub static GAME: GameDefinition = GameDefinition {
    name: "varying-noise",
    title: "Varying noise",
    parameter_label: "Noise (% of control force)",
    how_to_play: &[
        "The arrow keys or W, A, S, D move every robot at once, in the same direction.",
        "Push the six blocks onto the six goal squares on top of the wall, building a pyramid.",
        "A block turns light green when it covers a goal.",
        "The robots are shaken by random noise, up to twice the force you control.",
        "The timer starts at your first key press.",
    ],
    science: &[
        "Tiny robots, such as bacteria or microscopic particles, are always jostled by Brownian motion: random kicks from the molecules around them.",
        "Each trial here adds a different amount of such noise, from none to twice the force you control, drawn anew for every robot on every tick.",
        "Surprisingly, noise hurts less than you might think: in the original site's 2013 data the median time at 180–200 % noise was only 14 % longer than at 0–19 % (the original team's 2018 paper reports about 40 %).",
    ],
    domain: ParameterDomain::Integer {
        min: 0,
        max: 200,
        step: 2,
    },
    variants: &["original"],
    max_ticks: 15 * 60 * TICK_HZ,
    build,
};

fn build(value: &ParameterValue, _variant: &str, _layout: &mut SimRng) -> Scene {
    let ParameterValue::Integer(percent) = *value else {
        unreachable!("the domain check admits only integers")
    };
    Scene {
        walls: pyramid::walls(),
        robots: robots_at(pyramid::robot_grid(ROBOTS), RADIUS, ROBOT_FORCE),
        workpieces: pyramid::blocks(),
        goals: pyramid::goals(&pyramid::SIX_GOALS),
        input: InputModel::Keyboard { ramp_ticks: 0 },
        noise_max_force: noise_max_force(percent),
        carriers: None,
        win: WinTest::BlocksCoverGoals,
        visualization: Visualization::FullState,
        materials: Materials::SWARMCONTROL,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_scales_with_the_level_up_to_twice_the_control_force() {
        assert_eq!(noise_max_force(0), 0.0);
        assert_eq!(noise_max_force(200), 100.0);
        let scene = GAME.scene(&ParameterValue::Integer(100), None, 1).unwrap();
        assert_eq!(scene.noise_max_force, 50.0);
        assert_eq!(scene.robots.len(), 8);
        assert_eq!((scene.workpieces.len(), scene.goals.len()), (6, 6));
        assert!(GAME.scene(&ParameterValue::Integer(201), None, 1).is_err());
        assert!(GAME.scene(&ParameterValue::Integer(7), None, 1).is_err());
    }
}
