//! "Robot positioning" (docs/original.md P2.5): move N robots (N uniform on 1..=10) onto N goal
//! circles around a single 1 × 1 obstacle. The first N goals of a list that, complete, spells a
//! block letter "A". Radius 0.5, force 50 per robot, a 1 s ramp, no noise.
//!
//! Departure: the original's start layout had a precedence bug (`floor(i/3) − 1.05 + 8`),
//! which put its rows 1.0 apart, exactly touching; we space the rows 1.05 apart like the
//! columns, from the same first row y = 6.95.

use crate::game::GameDefinition;

/// The game; its one source of truth is `shared/experiments/robot-positioning.json`.
pub static GAME: std::sync::LazyLock<GameDefinition> =
    std::sync::LazyLock::new(|| crate::games::builtin(include_str!("../../experiments/robot-positioning.json")));

#[cfg(test)]
mod tests {
    use super::*;
    use crate::game::ParameterValue;
    use crate::Vec2;

    const RADIUS: f32 = 0.5;
    const CAPTURE_RADIUS: f32 = 0.5;

    fn start_positions(n: u32) -> Vec<Vec2> {
        let scene = GAME.scene(&ParameterValue::Integer(n), None, 1).unwrap();
        scene.robots.iter().map(|r| r.position).collect()
    }
    use crate::input::{ControlInput, Keys};
    use crate::sim::Simulation;
    use crate::swarm_stats::Moments;

    fn sim(n: u32) -> Simulation {
        Simulation::for_trial(&GAME, &ParameterValue::Integer(n), None, 3).unwrap()
    }

    #[test]
    fn start_grid_is_clear_of_the_obstacle_and_of_each_other() {
        for n in 1..=10 {
            let p = start_positions(n);
            for (i, a) in p.iter().enumerate() {
                assert!(a.x - RADIUS > 10.5, "right of the obstacle");
                for b in &p[i + 1..] {
                    assert!((*a - *b).length() > 2.0 * RADIUS, "robots start apart");
                }
            }
        }
    }

    /// Steers the swarm's mean onto the mean of the goals: enough for one robot.
    fn steer_mean_to_goals(sim: &mut Simulation, ticks: u32) -> bool {
        let goals: Vec<Vec2> = sim.scene().goals.iter().map(|g| g.position).collect();
        let target = Moments::of(&goals).unwrap().mean;
        for _ in 0..ticks {
            let d = target - sim.swarm_moments().unwrap().mean;
            let mut k = 0;
            if d.x > 0.05 {
                k |= Keys::RIGHT;
            } else if d.x < -0.05 {
                k |= Keys::LEFT;
            }
            if d.y > 0.05 {
                k |= Keys::DOWN;
            } else if d.y < -0.05 {
                k |= Keys::UP;
            }
            if sim.step(ControlInput::keys(k)) {
                return true;
            }
        }
        false
    }

    #[test]
    fn a_simple_controller_wins_with_one_robot() {
        // Around the obstacle: up first (the robot starts at y = 6.95, level with the goal
        // rows), then the mean controller.
        let mut s = sim(1);
        assert!(
            steer_mean_to_goals(&mut s, 1200),
            "one robot reaches the goal at (8, 6)"
        );
        assert!(s.tick() < 1200);
    }

    #[test]
    fn doing_nothing_does_not_win() {
        let mut s = sim(1);
        for _ in 0..600 {
            assert!(!s.step(ControlInput::default()));
        }
    }

    #[test]
    fn the_win_needs_every_goal_covered_by_its_own_robot() {
        let scene_with = |robots: &[(f32, f32)]| {
            let mut scene = GAME.scene(&ParameterValue::Integer(2), None, 1).unwrap();
            for (robot, &(x, y)) in scene.robots.iter_mut().zip(robots) {
                robot.position = Vec2::new(x, y);
            }
            Simulation::new(scene, 1)
        };
        // Goals (8, 6) and (7, 7). One robot on the first, the other off both: not won.
        let mut s = scene_with(&[(8.1, 6.0), (8.0, 7.5)]);
        assert_eq!(s.robots_on_goals(CAPTURE_RADIUS), 1);
        assert!(!s.step(ControlInput::default()));
        // Both on: won on the first tick.
        let mut s = scene_with(&[(8.1, 6.0), (7.1, 7.0)]);
        assert_eq!(s.robots_on_goals(CAPTURE_RADIUS), 2);
        assert!(s.step(ControlInput::default()));
    }
}
