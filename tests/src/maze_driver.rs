//! A scripted player for the S-maze games. It reads what a person sees (where the hexagon
//! and the swarm are) and holds arrow keys. The hexagon's way through the maze is a list of
//! legs; on each leg the swarm gathers on the far side of the hexagon from the push
//! direction and then pushes. Where the hexagon must turn a corner against a wall the push is
//! diagonal (the swarm lifts it along the wall from below, as people do). It is not the
//! paper's controller (that is the automatic controller); it exists so tests can win the maze
//! through the real input path.

use swarm_core::input::Keys;
use swarm_core::sim::Simulation;
use swarm_core::Vec2;

/// One leg: the hexagon's centre should reach `target`; the swarm pushes along `push`
/// (`None`: straight toward the target).
struct Leg {
    target: Vec2,
    push: Option<Vec2>,
}

const UP_RIGHT: Vec2 = Vec2::new(core::f32::consts::FRAC_1_SQRT_2, -core::f32::consts::FRAC_1_SQRT_2);
const UP_LEFT: Vec2 = Vec2::new(-core::f32::consts::FRAC_1_SQRT_2, -core::f32::consts::FRAC_1_SQRT_2);

const LEGS: [Leg; 7] = [
    // Bottom corridor, to the right-hand opening.
    Leg {
        target: Vec2::new(16.8, 16.5),
        push: None,
    },
    // Up the opening: lifted along the right wall from the lower left.
    Leg {
        target: Vec2::new(17.3, 11.0),
        push: Some(UP_RIGHT),
    },
    // Into the middle corridor, pushed from the lower right (out of the opening).
    Leg {
        target: Vec2::new(14.5, 9.0),
        push: Some(UP_LEFT),
    },
    // Middle corridor, to the left-hand opening.
    Leg {
        target: Vec2::new(2.8, 9.6),
        push: None,
    },
    // Up the left opening, along the left wall.
    Leg {
        target: Vec2::new(2.7, 4.2),
        push: Some(UP_LEFT),
    },
    // Out of the opening into the top corridor, pushed from the lower left.
    Leg {
        target: Vec2::new(6.5, 3.2),
        push: Some(UP_RIGHT),
    },
    // Top corridor into the goal.
    Leg {
        target: Vec2::new(17.6, 3.4),
        push: None,
    },
];

/// The hexagon's start.
const START: Vec2 = Vec2::new(10.0, 16.5);
/// A target counts as reached within this distance.
const REACHED: f32 = 0.8;
/// How far behind the hexagon's centre the swarm gathers before it pushes.
const BEHIND: f32 = 2.6;
/// The swarm pushes when its mean is at least this far behind the hexagon's centre…
const MIN_BEHIND: f32 = 0.8;
/// …and at most this far off the line of the push.
const SIDEWAYS: f32 = 1.4;

#[derive(Clone, Debug, Default)]
pub struct MazeDriver {
    pub leg: usize,
}

impl MazeDriver {
    /// Keys to hold this tick, given the hexagon centre and the swarm's mean.
    pub fn keys(&mut self, object: Vec2, swarm_mean: Vec2) -> Keys {
        while self.leg + 1 < LEGS.len() && self.reached(object) {
            self.leg += 1;
        }
        let leg = &LEGS[self.leg];
        let push = leg.push.unwrap_or_else(|| (leg.target - object).normalize_or_zero());
        // Clamped into the field: "behind" a hexagon at a wall is as close to the wall as a
        // robot gets.
        let gather = (object - push * BEHIND).clamp(Vec2::splat(0.9), Vec2::splat(19.1));
        let offset = swarm_mean - object;
        let behind_by = -offset.dot(push);
        let sideways = offset.perp_dot(push).abs();
        let u = if behind_by > MIN_BEHIND && sideways < SIDEWAYS {
            push
        } else {
            gather - swarm_mean
        };
        to_keys(u)
    }

    /// Within reach of the current target, or already past it along the leg.
    fn reached(&self, object: Vec2) -> bool {
        let target = LEGS[self.leg].target;
        let from = if self.leg == 0 {
            START
        } else {
            LEGS[self.leg - 1].target
        };
        (target - object).length() < REACHED || (object - target).dot(target - from) > 0.0
    }
}

/// The 8-way key combination closest in direction to `u`.
pub fn to_keys(u: Vec2) -> Keys {
    let mut k = 0;
    let threshold = 0.38 * u.length(); // ~sin(22.5°): an axis counts when it is within 67.5°
    if u.x > threshold {
        k |= Keys::RIGHT;
    } else if u.x < -threshold {
        k |= Keys::LEFT;
    }
    if u.y > threshold {
        k |= Keys::DOWN;
    } else if u.y < -threshold {
        k |= Keys::UP;
    }
    Keys(k)
}

/// The mean of the robots' centres.
pub fn swarm_mean(sim: &Simulation) -> Vec2 {
    let n = sim.robot_count();
    (0..n).fold(Vec2::ZERO, |sum, i| sum + sim.robot_position(i)) / n as f32
}
