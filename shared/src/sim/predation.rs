//! The predator game's mechanics (docs/experiments.md "Predation"): a pursuer piece chases
//! the nearest robot still in the field; robots it touches are caught, robots that reach
//! home are saved, and both leave the field. The trial's result is the share saved.

use crate::game::Predation;
use crate::hash::StateHasher;
use crate::Vec2;

use super::Simulation;

/// Which robots have left the field, and how (empty in games without predation).
#[derive(Clone, Debug, Default)]
pub(super) struct PreyState {
    /// Left the field, saved or caught (bodies are disabled, not removed, so indices stay).
    gone: Vec<bool>,
    saved: u32,
    caught: u32,
}

impl PreyState {
    pub(super) fn new(predation: bool, robots: usize) -> Self {
        Self {
            gone: if predation { vec![false; robots] } else { Vec::new() },
            saved: 0,
            caught: 0,
        }
    }

    pub(super) fn present(&self, i: usize) -> bool {
        !self.gone.get(i).copied().unwrap_or(false)
    }

    pub(super) fn resolved(&self) -> usize {
        (self.saved + self.caught) as usize
    }

    pub(super) fn hash_into(&self, h: &mut StateHasher) {
        if self.gone.is_empty() {
            return;
        }
        h.u32(self.saved);
        h.u32(self.caught);
        for gone in &self.gone {
            h.u32(u32::from(*gone));
        }
    }
}

impl Simulation {
    /// The pursuer's force for this tick: `force` toward the nearest robot in the field
    /// within `reach`, none when no robot is left (the game is then over).
    pub(super) fn chase(&mut self, p: Predation) {
        let pursuer = self.workpieces[p.pursuer];
        let at = self.world.bodies[pursuer].translation();
        let mut nearest: Option<(f32, Vec2)> = None;
        for i in (0..self.robots.len()).filter(|&i| self.prey.present(i)) {
            let d = self.robot_position(i) - at;
            let d2 = d.length_squared();
            if d2 < p.reach * p.reach && nearest.is_none_or(|(best, _)| d2 < best) {
                nearest = Some((d2, d));
            }
        }
        let body = &mut self.world.bodies[pursuer];
        body.reset_forces(false);
        if let Some((d2, d)) = nearest.filter(|(d2, _)| *d2 > 0.0) {
            body.add_force(d * (p.force / libm::sqrtf(d2)), false);
        }
    }

    /// After the step: robots touching the pursuer are caught, then robots whose centre is
    /// strictly inside home are saved (the original's order); both leave the field.
    pub(super) fn catch_and_save(&mut self, p: Predation) {
        let home_r2 = p.home_radius * p.home_radius;
        for i in 0..self.robots.len() {
            if !self.prey.present(i) {
                continue;
            }
            let caught = self.workpieces_touching(i).any(|w| w == p.pursuer);
            let saved = !caught && (self.robot_position(i) - p.home_center).length_squared() < home_r2;
            if caught || saved {
                self.prey.gone[i] = true;
                if caught {
                    self.prey.caught += 1;
                } else {
                    self.prey.saved += 1;
                }
                self.world.bodies[self.robots[i]].set_enabled(false);
            }
        }
    }

    /// Whether robot `i` is still in the field (always, in games without predation).
    pub fn robot_present(&self, i: usize) -> bool {
        self.prey.present(i)
    }

    /// Robots brought home so far (predation).
    pub fn robots_saved(&self) -> u32 {
        self.prey.saved
    }

    /// Robots the pursuer has caught so far (predation).
    pub fn robots_caught(&self) -> u32 {
        self.prey.caught
    }

    /// The share of robots saved, in percent.
    pub fn percent_saved(&self) -> f64 {
        100.0 * f64::from(self.prey.saved) / self.robots.len().max(1) as f64
    }
}
