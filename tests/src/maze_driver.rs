//! A scripted player for the S-maze games. It reads what a person sees (where the hexagon
//! and the swarm are) and holds arrow keys: it walks the hexagon along waypoints through the
//! maze, steering the swarm's mean to a point behind the hexagon and then pushing. It is not
//! the paper's controller (that is the automatic controller); it exists so tests can win the
//! maze through the real input path.

use swarm_core::input::Keys;
use swarm_core::Vec2;

/// Where the hexagon's centre should go, in order: along the bottom corridor, up the right
/// opening, along the middle corridor, up the left opening, along the top into the goal.
const WAYPOINTS: [Vec2; 5] = [
    Vec2::new(17.2, 16.6),
    Vec2::new(17.2, 9.9),
    Vec2::new(2.8, 9.9),
    Vec2::new(2.8, 3.4),
    Vec2::new(17.6, 3.4),
];

/// A waypoint counts as reached within this distance.
const REACHED: f32 = 0.8;
/// How far behind the hexagon's centre the swarm should gather before it pushes.
const BEHIND: f32 = 2.6;
/// The swarm is "behind" when its mean is this close to the gathering point.
const GATHERED: f32 = 1.2;

#[derive(Clone, Debug, Default)]
pub struct MazeDriver {
    pub waypoint: usize,
}

impl MazeDriver {
    /// Keys to hold this tick, given the hexagon centre and the swarm's mean.
    pub fn keys(&mut self, object: Vec2, swarm_mean: Vec2) -> Keys {
        while self.waypoint + 1 < WAYPOINTS.len() && (WAYPOINTS[self.waypoint] - object).length() < REACHED {
            self.waypoint += 1;
        }
        let direction = (WAYPOINTS[self.waypoint] - object).normalize_or_zero();
        // Clamped into the field: behind a hexagon at a wall is as close to the wall as a robot gets.
        let behind = (object - direction * BEHIND).clamp(Vec2::splat(0.9), Vec2::splat(19.1));
        let u = if (swarm_mean - behind).length() > GATHERED { behind - swarm_mean } else { direction };
        to_keys(u)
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
