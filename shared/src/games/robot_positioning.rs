//! "Robot positioning" (docs/original.md P2.5): move N robots (N uniform on 1..=10) onto N goal
//! circles around a single 1 × 1 obstacle. The first N goals of a list that, complete, spells a
//! block letter "A". Radius 0.5, force 50 per robot, a 1 s ramp, no noise.
//!
//! Departure: the original's start layout had a precedence bug (`floor(i/3) − 1.05 + 8`),
//! which put its rows 1.0 apart, exactly touching; we space the rows 1.05 apart like the
//! columns, from the same first row y = 6.95.

use crate::game::{
    robots_at, GameDefinition, Goal, InputModel, Materials, ParameterDomain, ParameterValue, Scene, Shape, Wall,
    WinTest,
};
use crate::games::maze;
use crate::rng::SimRng;
use crate::time::TICK_HZ;
use crate::visualization::Visualization;
use crate::Vec2;

pub const RADIUS: f32 = 0.5;
pub const ROBOT_FORCE: f32 = 50.0;
/// A robot is on a goal when its centre is closer than this to the goal's centre.
pub const CAPTURE_RADIUS: f32 = 0.5;

/// The goal centres in the original's order; all ten make the letter "A".
pub const GOALS: [(f32, f32); 10] = [
    (8., 6.),
    (7., 7.),
    (9., 7.),
    (7., 8.),
    (8., 8.),
    (9., 8.),
    (7., 9.),
    (9., 9.),
    (7., 6.),
    (9., 6.),
];

pub static GAME: GameDefinition = GameDefinition {
    name: "robot-positioning",
    title: "Robot positioning",
    parameter_label: "Number of robots",
    how_to_play: &[
        "The arrow keys or W, A, S, D move every robot at once, in the same direction.",
        "Put one robot on each green goal circle; a goal turns light green when a robot is on it.",
        "Use the obstacle in the middle to hold some robots back while others move.",
        "The timer starts at your first key press.",
    ],
    science: &[
        "Can identical robots that all receive the same command be put into any pattern? With one obstacle to push against, yes: the obstacle breaks the symmetry, holding some robots back while others move.",
        "Each trial here asks for a different number of robots. The number of moves needed grows with the number of robots, and some patterns (hollow ones) are much harder than others.",
        "In the original site's 2013 data, the median time jumped from 12 s with 4 robots to 60 s with 5, the first goal pattern with a hole; the original team's 2018 paper suggests the hole caused the jump.",
    ],
    domain: ParameterDomain::Integer { min: 1, max: 10, step: 1 },
    variants: &["original"],
    max_ticks: 15 * 60 * TICK_HZ,
    build,
};

/// Start grid right of the obstacle: three columns 1.05 apart from x = 12, rows 1.05 apart
/// from y = 6.95.
pub fn start_positions(n: u32) -> Vec<Vec2> {
    (0..n)
        .map(|i| Vec2::new(12.0 + 1.05 * (i % 3) as f32, 6.95 + 1.05 * (i / 3) as f32))
        .collect()
}

fn build(value: &ParameterValue, _variant: &str, _layout: &mut SimRng) -> Scene {
    let ParameterValue::Integer(n) = *value else {
        unreachable!("the domain check admits only integers")
    };
    let mut walls = maze::outer_frame();
    walls.push(Wall {
        center: Vec2::new(10.0, 10.0),
        half: Vec2::new(0.5, 0.5),
    });
    Scene {
        walls,
        robots: robots_at(start_positions(n), RADIUS, ROBOT_FORCE),
        workpieces: vec![],
        goals: GOALS[..n as usize]
            .iter()
            .map(|&(x, y)| Goal {
                shape: Shape::Circle { radius: CAPTURE_RADIUS },
                position: Vec2::new(x, y),
            })
            .collect(),
        input: InputModel::Keyboard { ramp_ticks: TICK_HZ },
        noise_max_force: 0.0,
        carriers: None,
        win: WinTest::RobotsOnGoals {
            capture_radius: CAPTURE_RADIUS,
        },
        visualization: Visualization::FullState,
        materials: Materials::SWARMCONTROL,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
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
