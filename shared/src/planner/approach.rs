//! The swarm's way to where it should push from: every robot's geodesic distance to a point
//! behind a body, around the walls and the body itself (a robot on the far side of a wall,
//! or in front of the block, is far from behind it, however near the swarm's mean is). The
//! fields are cached by the half-unit cells of the point and the body ([`FieldCache`]).

use std::sync::Arc;

use crate::sim::Simulation;
use crate::Vec2;

use super::field_cache::{half_cell, FieldCache};
use super::grid::{DistanceField, Free};

type Key = (i32, i32, i32, i32);

#[derive(Clone, Debug)]
pub struct Approach {
    robot_free: Free,
    /// A robot's radius plus the body's reach: how near a robot's centre comes to the body's.
    body_radius: f32,
    cache: FieldCache<Key>,
}

impl Approach {
    pub fn new(robot_free: Free, body_radius: f32) -> Self {
        Self {
            robot_free,
            body_radius,
            cache: FieldCache::default(),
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
        self.cache.get((bx, by, ox, oy), || {
            DistanceField::to(target, &self.robot_free.without_disc(body, self.body_radius))
        })
    }
}
