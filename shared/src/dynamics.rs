//! Translating the original's Box2DWeb damping into rapier's, so robots reach the same
//! terminal speeds as on SwarmControl.net.
//!
//! Box2DWeb, per step: `v = (v + dt·F/m) · (1 − dt·c)`; at steady state `v* = F/m · (1 − dt·c)/c`
//! (for c = 10 at 60 Hz, `v* = F/(12m)`).
//! Rapier 0.36, per step: `v = (v + dt·F/m) / (1 + dt·c')`; at steady state `v* = F/(m·c')`.
//! Equal terminal speeds therefore need `c' = c / (1 − dt·c)`: 12 for the robots' 10,
//! 60/11 for the objects' 5. The tests in `sim` check the resulting speeds against the
//! original's formula.

use crate::time::DT;

/// Robot linear and angular damping of the original (Box2DWeb units).
pub const ROBOT_DAMPING_BOX2D: f32 = 10.0;
/// Workpiece (hexagon, blocks, food) damping of the original (Box2DWeb units).
pub const OBJECT_DAMPING_BOX2D: f32 = 5.0;

/// Rapier damping coefficient that gives the same terminal speed as Box2DWeb's `c` at our DT.
pub fn rapier_damping(box2d_damping: f32) -> f32 {
    box2d_damping / (1.0 - DT * box2d_damping)
}

/// Terminal speed the original reached under a constant force on a body of mass `mass`.
pub fn box2d_terminal_speed(force: f32, mass: f32, box2d_damping: f32) -> f32 {
    force / mass * (1.0 - DT * box2d_damping) / box2d_damping
}

/// Material of every body in the original: friction 0.5, restitution 0.2.
pub const FRICTION: f32 = 0.5;
pub const RESTITUTION: f32 = 0.2;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn robot_damping_maps_ten_to_twelve() {
        assert!((rapier_damping(10.0) - 12.0).abs() < 1e-4);
        assert!((rapier_damping(5.0) - 60.0 / 11.0).abs() < 1e-4);
    }

    #[test]
    fn the_spec_example_terminal_speed() {
        // r = 0.5, F = 50: v* ≈ 5.3 units/s (docs/original.md P1.1).
        let m = std::f32::consts::PI * 0.25;
        assert!((box2d_terminal_speed(50.0, m, 10.0) - 5.305).abs() < 0.01);
    }
}
