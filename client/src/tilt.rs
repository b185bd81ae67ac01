//! Device tilt → direction keys, for phones and tablets in the keyboard games (docs/original.md P1.2):
//! tilting the device past a threshold holds the direction it is tilted toward, like a ball
//! rolling downhill. 5° during the game; 15° before it starts, so a phone lying slightly
//! askew does not start the trial by itself. The axes follow the screen's orientation.
//!
//! Departure: angles are measured from the device's attitude when the page first read it
//! (the original measured from flat), so a phone held at a comfortable angle is neutral.

use std::cell::Cell;

use swarm_core::input::Keys;

/// Degrees of tilt that hold a direction once the game runs.
pub const THRESHOLD_RUNNING: f64 = 5.0;
/// Degrees of tilt needed to start the game.
pub const THRESHOLD_BEFORE_START: f64 = 15.0;

/// The direction keys for a tilt of `beta` (front-back, positive when the top edge rises)
/// and `gamma` (left-right, positive when the right edge goes down), in degrees from
/// neutral, with the screen turned by `screen_angle` degrees (0, 90, 180, 270).
pub fn tilt_keys(beta: f64, gamma: f64, screen_angle: i32, threshold: f64) -> u8 {
    // Tilt toward screen-right and screen-down, whichever way the screen is turned.
    let (x, y) = match screen_angle.rem_euclid(360) {
        90 => (-beta, gamma),
        180 => (-gamma, -beta),
        270 => (beta, -gamma),
        _ => (gamma, beta),
    };
    let mut keys = 0;
    if x > threshold {
        keys |= Keys::RIGHT;
    } else if x < -threshold {
        keys |= Keys::LEFT;
    }
    if y > threshold {
        keys |= Keys::DOWN;
    } else if y < -threshold {
        keys |= Keys::UP;
    }
    keys
}

/// The tilt keys held now. Once a real key has been used, tilt is ignored for the rest of
/// the page (the original's rule: a laptop's accelerometer must not fight the keyboard).
/// Like a key tap, a tilt that holds a direction acts for at least the next tick even if
/// the device is level again before it (it may start the game, or end the idle pause, and
/// then that tick has input, as the rules the server replays by expect).
#[derive(Debug, Default)]
pub struct TiltState {
    neutral: Cell<Option<(f64, f64)>>,
    keys: Cell<u8>,
    latched: Cell<u8>,
    keyboard_used: Cell<bool>,
}

impl TiltState {
    /// A `deviceorientation` reading. Returns the keys it holds.
    pub fn reading(&self, beta: f64, gamma: f64, screen_angle: i32, running: bool) -> u8 {
        if self.keyboard_used.get() {
            return 0;
        }
        let (b0, g0) = *self.neutral.get().get_or_insert((beta, gamma));
        self.neutral.set(Some((b0, g0)));
        let threshold = if running {
            THRESHOLD_RUNNING
        } else {
            THRESHOLD_BEFORE_START
        };
        let keys = tilt_keys(beta - b0, gamma - g0, screen_angle, threshold);
        self.keys.set(keys);
        self.latched.set(self.latched.get() | keys);
        keys
    }

    pub fn keyboard_used(&self) {
        self.keyboard_used.set(true);
        self.keys.set(0);
        self.latched.set(0);
    }

    /// The keys held now (for the test hook and drawing).
    pub fn keys(&self) -> u8 {
        self.keys.get()
    }

    /// The keys of one tick: held now, or held since the last tick; clears the latch.
    pub fn sample(&self) -> u8 {
        let keys = self.keys.get() | self.latched.get();
        self.latched.set(0);
        keys
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn portrait_tilts_roll_toward_the_lower_edge() {
        assert_eq!(tilt_keys(0.0, 8.0, 0, 5.0), Keys::RIGHT);
        assert_eq!(tilt_keys(0.0, -8.0, 0, 5.0), Keys::LEFT);
        assert_eq!(tilt_keys(8.0, 0.0, 0, 5.0), Keys::DOWN);
        assert_eq!(tilt_keys(-8.0, 8.0, 0, 5.0), Keys::UP | Keys::RIGHT);
        assert_eq!(tilt_keys(4.0, -4.0, 0, 5.0), 0, "inside the threshold");
    }

    #[test]
    fn landscape_swaps_the_axes() {
        // Turned 90° counter-clockwise: screen-right is the device's top edge.
        assert_eq!(tilt_keys(-8.0, 0.0, 90, 5.0), Keys::RIGHT);
        assert_eq!(tilt_keys(0.0, 8.0, 90, 5.0), Keys::DOWN);
        assert_eq!(tilt_keys(8.0, 0.0, 270, 5.0), Keys::RIGHT);
        assert_eq!(tilt_keys(0.0, 8.0, 180, 5.0), Keys::LEFT);
        assert_eq!(tilt_keys(0.0, 8.0, -90, 5.0), Keys::UP);
    }

    #[test]
    fn the_first_reading_is_neutral_and_starting_needs_more_tilt() {
        let t = TiltState::default();
        assert_eq!(t.reading(40.0, 2.0, 0, false), 0, "held at 40°: neutral");
        assert_eq!(t.reading(50.0, 2.0, 0, false), 0, "10° is not enough to start");
        assert_eq!(t.reading(56.0, 2.0, 0, false), Keys::DOWN);
        assert_eq!(t.reading(46.0, 2.0, 0, true), Keys::DOWN, "6° while running");
    }

    #[test]
    fn the_keyboard_silences_tilt() {
        let t = TiltState::default();
        t.reading(0.0, 0.0, 0, true);
        assert_eq!(t.reading(0.0, 20.0, 0, true), Keys::RIGHT);
        t.keyboard_used();
        assert_eq!(t.keys(), 0);
        assert_eq!(t.reading(0.0, 20.0, 0, true), 0);
    }

    #[test]
    fn a_tilt_back_to_level_before_the_tick_still_acts_for_it() {
        let t = TiltState::default();
        t.reading(0.0, 0.0, 0, false);
        assert_ne!(t.reading(0.0, 20.0, 0, false), 0, "tilted right: starts the game");
        assert_eq!(t.reading(0.0, 0.0, 0, true), 0, "level again before the next tick");
        assert_eq!(t.sample(), Keys::RIGHT, "the tick after still has the tilt");
        assert_eq!(t.sample(), 0, "and only that one");
    }
}
