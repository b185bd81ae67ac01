//! Foraging's measure (`items-home`): what is still to do for the items the win needs. A
//! carried item costs less than one still lying (picking it up is progress), and the swarm,
//! moving as one under one input, has a tour still to go: out to the farthest item the win
//! needs (the cheapest as many as are still to be picked up, each by its nearest free
//! robot's way to it plus its own way home) and home, or only home once enough robots carry
//! food. Every way is geodesic around the walls. A sum of the items' ways, weighted low,
//! breaks the tour's ties. The fields to the items are cached by the half-unit cell an item
//! lies in ([`FieldCache`]).

use std::sync::Arc;

use crate::game::Scene;
use crate::sim::Simulation;
use crate::Vec2;

use super::field_cache::{half_cell, FieldCache};
use super::grid::{DistanceField, Free};

/// What an item still needed costs beyond the tour: carried, and still lying.
const CARRIED: f32 = 10.0;
const LYING: f32 = 20.0;
/// A unit of the items' ways summed, against a unit of the tour (a tie-break: 0 or 0.2
/// won the global law's seeds 1 and 2 in about as many candidates).
const WAYS_WEIGHT: f32 = 0.05;
#[derive(Clone, Debug)]
pub struct Food {
    needed: u32,
    home_radius: f32,
    home: DistanceField,
    robot_free: Free,
    to_item: FieldCache<(i32, i32)>,
}

impl Food {
    pub fn new(scene: &Scene, needed: u32, robot_free: &Free) -> Self {
        let (home, home_radius) = scene
            .carriers
            .map_or((Vec2::new(10.0, 10.0), 1.0), |c| (c.home_center, c.home_radius));
        Self {
            needed,
            home_radius,
            home: DistanceField::to(home, robot_free),
            robot_free: robot_free.clone(),
            to_item: FieldCache::default(),
        }
    }

    pub fn cost(&self, sim: &Simulation) -> f32 {
        let left = self.needed.saturating_sub(sim.food_collected()) as usize;
        if left == 0 {
            return 0.0;
        }
        let home_way = |p: Vec2| (self.home.at(p) - self.home_radius).max(0.0);
        let robots = sim.robot_positions();
        let (carriers, free): (Vec<usize>, Vec<usize>) = (0..robots.len()).partition(|&i| sim.is_carrying(i));
        let mut carried: Vec<f32> = carriers.iter().map(|&i| home_way(robots[i])).collect();
        carried.sort_by(f32::total_cmp);
        carried.truncate(left);
        let to_pick = left - carried.len();
        // The tour still to go: out to the farthest item the win needs and home, the swarm
        // moving together (a carrier's way home is part of it).
        let mut tour = carried.iter().copied().fold(0.0f32, f32::max);
        let mut ways = 0.0;
        if to_pick > 0 {
            let mut items: Vec<f32> = (0..sim.scene().workpieces.len())
                .filter(|&i| sim.workpiece_present(i))
                .map(|item| {
                    let at = sim.workpiece_pose(item).0;
                    let field = self.field_to(at);
                    let reach = free.iter().map(|&r| field.at(robots[r])).fold(f32::INFINITY, f32::min);
                    let reach = if reach.is_finite() { reach } else { 0.0 };
                    reach + home_way(at)
                })
                .collect();
            items.sort_by(f32::total_cmp);
            items.truncate(to_pick);
            if let Some(&far) = items.last() {
                tour = tour.max(far);
            }
            ways = items.iter().sum::<f32>();
        }
        ways += carried.iter().sum::<f32>();
        CARRIED * carried.len() as f32 + LYING * to_pick as f32 + tour + WAYS_WEIGHT * ways
    }

    fn field_to(&self, at: Vec2) -> Arc<DistanceField> {
        let (key, centre) = half_cell(at);
        self.to_item.get(key, || DistanceField::to(centre, &self.robot_free))
    }
}
