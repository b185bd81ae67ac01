//! The swarm's way to where it should push from: every robot's geodesic distance to a point
//! behind a body, around the walls and the body itself (a robot on the far side of a wall,
//! or in front of the block, is far from behind it, however near the swarm's mean is). The
//! fields are cached by the half-unit cells of the point and the body, and each is computed
//! for those cells' centres: a pure function of its key, so which thread fills the cache
//! first does not change any result.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use crate::sim::Simulation;
use crate::Vec2;

use super::grid::{DistanceField, Free};

/// Fields kept at most; the cache is emptied when full (its contents never change a result).
const CAPACITY: usize = 512;

type Key = (i32, i32, i32, i32);

#[derive(Clone, Debug)]
pub struct Approach {
    robot_free: Free,
    /// A robot's radius plus the body's reach: how near a robot's centre comes to the body's.
    body_radius: f32,
    cache: Arc<Mutex<HashMap<Key, Arc<DistanceField>>>>,
}

/// The half-unit cell a point is in, and that cell's centre.
fn half_cell(p: Vec2) -> ((i32, i32), Vec2) {
    let (x, y) = ((p.x * 2.0).floor() as i32, (p.y * 2.0).floor() as i32);
    ((x, y), Vec2::new((x as f32 + 0.5) * 0.5, (y as f32 + 0.5) * 0.5))
}

impl Approach {
    pub fn new(robot_free: Free, body_radius: f32) -> Self {
        Self {
            robot_free,
            body_radius,
            cache: Arc::new(Mutex::new(HashMap::new())),
        }
    }

    /// The robots' mean way to `behind`, around the walls and the body at `body`.
    pub fn mean_way(&self, sim: &Simulation, behind: Vec2, body: Vec2) -> f32 {
        let field = self.field(behind, body);
        let robots = sim.robot_positions();
        if robots.is_empty() {
            return 0.0;
        }
        robots.iter().map(|r| field.at(*r)).sum::<f32>() / robots.len() as f32
    }

    fn field(&self, behind: Vec2, body: Vec2) -> Arc<DistanceField> {
        let ((bx, by), target) = half_cell(behind);
        let ((ox, oy), body) = half_cell(body);
        let key = (bx, by, ox, oy);
        if let Some(f) = self.cache.lock().expect("the cache lock is never poisoned").get(&key) {
            return f.clone();
        }
        let free = self.robot_free.without_disc(body, self.body_radius);
        let field = Arc::new(DistanceField::to(target, &free));
        let mut cache = self.cache.lock().expect("the cache lock is never poisoned");
        if cache.len() >= CAPACITY {
            cache.clear();
        }
        cache.insert(key, field.clone());
        field
    }
}
