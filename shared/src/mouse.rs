//! The mouse controllers of "Varying control" and "Foraging" (docs/original.md P1.3): while the
//! button or finger is held, every robot gets a force that depends on where the pointer is.
//! - global: the same force of 40 for every robot, in the direction from the field's centre
//!   to the pointer (a joystick drawn as an arrow at the centre);
//! - attractive: a pull toward the pointer whose magnitude follows a scanning-tunnelling
//!   microscope tip at height h = 2: 20 · 100·d² / (d² + h²)², peaking at d = h;
//! - repulsive: the same magnitude, pushing away.

use crate::Vec2;

/// Force of the global controller.
pub const GLOBAL_FORCE: f32 = 40.0;
/// Squared tip height h² of the attractive and repulsive force law.
pub const TIP_HEIGHT_SQUARED: f32 = 4.0;
/// Gain of the attractive and repulsive force law (the original's `20 · forceM`, where
/// forceM carries a factor 100).
pub const TIP_GAIN: f32 = 20.0 * 100.0;
/// The point the global controller's direction is measured from.
pub const FIELD_CENTRE: Vec2 = Vec2::new(10.0, 10.0);

/// The three mouse controllers, the parameter of "Varying control" and "Foraging".
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MouseController {
    Attractive,
    Repulsive,
    Global,
}

impl MouseController {
    /// Parameter names, in the original's order.
    pub const NAMES: &'static [&'static str] = &["attractive", "repulsive", "global"];

    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "attractive" => Some(Self::Attractive),
            "repulsive" => Some(Self::Repulsive),
            "global" => Some(Self::Global),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::Attractive => "attractive",
            Self::Repulsive => "repulsive",
            Self::Global => "global",
        }
    }

    /// The force on a robot at `robot` while the pointer is held at `pointer`.
    pub fn force(self, pointer: Vec2, robot: Vec2) -> Vec2 {
        match self {
            Self::Global => {
                // The original took atan2 then cos/sin; normalising is the same direction
                // without trigonometry. At the exact centre atan2(0, 0) = 0: straight right.
                let d = pointer - FIELD_CENTRE;
                let len = libm::sqrtf(d.length_squared());
                if len == 0.0 {
                    Vec2::new(GLOBAL_FORCE, 0.0)
                } else {
                    d * (GLOBAL_FORCE / len)
                }
            }
            Self::Attractive => tip_force(pointer - robot),
            Self::Repulsive => -tip_force(pointer - robot),
        }
    }
}

/// The attractive force for offset `d` from robot to pointer: 2000·|d|²/(|d|² + 4)² along d.
fn tip_force(d: Vec2) -> Vec2 {
    let d2 = d.length_squared();
    if d2 == 0.0 {
        return Vec2::ZERO;
    }
    let denom = d2 + TIP_HEIGHT_SQUARED;
    let magnitude = TIP_GAIN * d2 / (denom * denom);
    d * (magnitude / libm::sqrtf(d2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn attractive_peaks_at_the_tip_height_with_the_spec_figures() {
        let robot = Vec2::new(5.0, 5.0);
        let at = |d: f32| MouseController::Attractive.force(robot + Vec2::new(d, 0.0), robot);
        assert!((at(2.0).x - 125.0).abs() < 1e-3, "peak {}", at(2.0).x);
        assert!((at(10.0).x - 18.49).abs() < 0.01, "{}", at(10.0).x);
        assert!(at(1.9).x < at(2.0).x && at(2.1).x < at(2.0).x);
        assert_eq!(at(0.0), Vec2::ZERO);
        assert!(at(0.01).x > 0.0 && at(0.01).x < 0.1, "tends to 0 at the tip");
    }

    #[test]
    fn repulsive_is_attractive_reversed() {
        let (p, r) = (Vec2::new(3.0, 4.0), Vec2::new(6.0, 8.0));
        assert_eq!(
            MouseController::Repulsive.force(p, r),
            -MouseController::Attractive.force(p, r)
        );
        // Pushes away: the force points from the pointer to the robot.
        assert!(MouseController::Repulsive.force(p, r).dot(r - p) > 0.0);
    }

    #[test]
    fn global_is_40_toward_the_pointer_from_the_centre_whatever_the_robot() {
        let f = MouseController::Global.force(Vec2::new(13.0, 14.0), Vec2::new(1.0, 1.0));
        assert!((f - Vec2::new(24.0, 32.0)).length() < 1e-4, "{f:?}");
        assert_eq!(
            MouseController::Global.force(Vec2::new(13.0, 14.0), Vec2::new(18.0, 2.0)),
            f
        );
        assert_eq!(
            MouseController::Global.force(FIELD_CENTRE, Vec2::ZERO),
            Vec2::new(40.0, 0.0)
        );
    }

    #[test]
    fn names_round_trip() {
        for name in MouseController::NAMES {
            assert_eq!(MouseController::from_name(name).unwrap().name(), *name);
        }
        assert_eq!(MouseController::from_name("magnetic"), None);
    }
}
