//! "Varying visualization" (docs/original.md P2.2): the maze, hexagon, goal and win test of
//! "Varying number", with 100 robots of radius 0.2 placed uniformly at random in the bottom-left
//! corridor, Brownian noise always on, and the visualisation mode as the parameter.
//!
//! Forces as the original: control 40·r²/0.25 = 6.4 per robot (terminal ≈ 4.24 units/s),
//! a 2 s ramp, and per robot per tick a noise force of magnitude U[0, 5] (up to 78 % of the
//! control force) in a uniform direction.

use crate::game::GameDefinition;

/// The game; its one source of truth is `shared/experiments/varying-visualization.json`.
pub static GAME: std::sync::LazyLock<GameDefinition> =
    std::sync::LazyLock::new(|| crate::games::builtin(include_str!("../../experiments/varying-visualization.json")));

#[cfg(test)]
mod tests {
    use super::*;
    use crate::game::ParameterValue;
    use crate::sim::Simulation;
    use crate::visualization::Visualization;
    use crate::Vec2;

    #[test]
    fn each_mode_gives_the_same_physics_and_its_own_visualization() {
        let mut hashes = Vec::new();
        for name in Visualization::NAMES {
            let scene = GAME.scene(&ParameterValue::Choice(name.into()), None, 77).unwrap();
            assert_eq!(scene.visualization.name(), name);
            assert_eq!(scene.robots.len(), 100);
            let mut sim = Simulation::new(scene, 77);
            for _ in 0..120 {
                sim.step(Default::default());
            }
            hashes.push(sim.state_hash());
        }
        assert!(
            hashes.windows(2).all(|w| w[0] == w[1]),
            "the mode must not change the physics"
        );
    }

    #[test]
    fn robots_start_in_the_corridor_and_noise_moves_them_without_input() {
        let scene = GAME.scene(&ParameterValue::Choice("mean".into()), None, 5).unwrap();
        for r in &scene.robots {
            assert!((0.7..7.7).contains(&r.position.x) && (14.2..19.2).contains(&r.position.y));
        }
        let start: Vec<Vec2> = scene.robots.iter().map(|r| r.position).collect();
        let mut sim = Simulation::new(scene, 5);
        for _ in 0..60 {
            sim.step(Default::default());
        }
        let moved = (0..100)
            .filter(|&i| (sim.robot_position(i) - start[i]).length() > 0.01)
            .count();
        assert!(moved > 90, "Brownian noise is always on: {moved} of 100 moved");
    }

    #[test]
    fn different_seeds_lay_out_different_swarms() {
        let a = GAME.scene(&ParameterValue::Choice("mean".into()), None, 1).unwrap();
        let b = GAME.scene(&ParameterValue::Choice("mean".into()), None, 2).unwrap();
        assert_ne!(a.robots[0].position, b.robots[0].position);
    }
}
