//! Keyboard events → the `Keys` bit set of swarm-core.
//!
//! Listeners on `window` call [`direction_bit`] and update a [`KeyState`]; every simulation
//! tick takes one [`KeyState::sample`]. Kept free of web-sys so it is tested natively.

use std::cell::Cell;

use swarm_core::input::Keys;

/// The direction bit of a key event, from its `code` (the physical key) and, when that is not
/// a direction, its `key` (the produced value).
///
/// `code` first: WASD are found by position, so the same hand position works on AZERTY or
/// Dvorak keyboards. `key` second: it catches arrows that report another `code` (numpad
/// arrows with NumLock off), old browsers that send `"Left"`, and virtual keyboards that send
/// an empty `code`.
pub fn direction_bit(code: &str, key: &str) -> Option<u8> {
    let by_code = match code {
        "ArrowLeft" | "KeyA" => Some(Keys::LEFT),
        "ArrowRight" | "KeyD" => Some(Keys::RIGHT),
        "ArrowUp" | "KeyW" => Some(Keys::UP),
        "ArrowDown" | "KeyS" => Some(Keys::DOWN),
        _ => None,
    };
    by_code.or(match key {
        "ArrowLeft" | "Left" | "a" | "A" => Some(Keys::LEFT),
        "ArrowRight" | "Right" | "d" | "D" => Some(Keys::RIGHT),
        "ArrowUp" | "Up" | "w" | "W" => Some(Keys::UP),
        "ArrowDown" | "Down" | "s" | "S" => Some(Keys::DOWN),
        _ => None,
    })
}

/// Whether a key event is the player's and not a browser shortcut (Ctrl+D, Cmd+W, Alt+←):
/// those are left alone, neither steering nor prevented.
pub fn is_plain(ctrl: bool, meta: bool, alt: bool) -> bool {
    !(ctrl || meta || alt)
}

/// The keys held now, plus the keys pressed since the last sample.
///
/// The latch makes a tap shorter than one tick (press and release between two frames) still
/// count for one tick instead of vanishing. Cells, not a RefCell: event listeners and the
/// frame loop touch it from separate callbacks and none of them can fail to borrow.
#[derive(Debug, Default)]
pub struct KeyState {
    held: Cell<u8>,
    latched: Cell<u8>,
}

impl KeyState {
    pub fn press(&self, bit: u8) {
        self.held.set(self.held.get() | bit);
        self.latched.set(self.latched.get() | bit);
    }

    pub fn release(&self, bit: u8) {
        self.held.set(self.held.get() & !bit);
    }

    /// Forgets everything, e.g. on window blur: the keyup of a key held while the window lost
    /// focus never arrives, and the swarm would otherwise keep running.
    pub fn clear(&self) {
        self.held.set(0);
        self.latched.set(0);
    }

    /// The keys of one tick; clears the latch.
    pub fn sample(&self) -> Keys {
        let keys = Keys((self.held.get() | self.latched.get()) & Keys::ALL);
        self.latched.set(0);
        keys
    }

    /// Keys held right now, without touching the latch (for the test hook).
    pub fn held(&self) -> Keys {
        Keys(self.held.get())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arrows_and_wasd_map_to_the_same_bits() {
        for (code, key, bit) in [
            ("ArrowLeft", "ArrowLeft", Keys::LEFT),
            ("ArrowRight", "ArrowRight", Keys::RIGHT),
            ("ArrowUp", "ArrowUp", Keys::UP),
            ("ArrowDown", "ArrowDown", Keys::DOWN),
            ("KeyA", "a", Keys::LEFT),
            ("KeyD", "d", Keys::RIGHT),
            ("KeyW", "w", Keys::UP),
            ("KeyS", "s", Keys::DOWN),
            ("KeyW", "W", Keys::UP),
        ] {
            assert_eq!(direction_bit(code, key), Some(bit), "{code}/{key}");
        }
    }

    #[test]
    fn wasd_goes_by_position_then_by_letter() {
        // AZERTY: the key at W's position types "z" and is up.
        assert_eq!(direction_bit("KeyW", "z"), Some(Keys::UP));
        // No code at all (some virtual keyboards), or an old browser's names.
        assert_eq!(direction_bit("", "s"), Some(Keys::DOWN));
        assert_eq!(direction_bit("", "Left"), Some(Keys::LEFT));
        // Numpad 8 with NumLock off.
        assert_eq!(direction_bit("Numpad8", "ArrowUp"), Some(Keys::UP));
    }

    #[test]
    fn other_keys_are_not_directions() {
        for (code, key) in [
            ("Space", " "),
            ("Enter", "Enter"),
            ("KeyQ", "q"),
            ("Tab", "Tab"),
            ("Digit8", "8"),
            ("", ""),
        ] {
            assert_eq!(direction_bit(code, key), None, "{code}/{key}");
        }
    }

    #[test]
    fn shortcuts_are_not_plain() {
        assert!(is_plain(false, false, false));
        assert!(!is_plain(true, false, false));
        assert!(!is_plain(false, true, false));
        assert!(!is_plain(false, false, true));
    }

    #[test]
    fn held_keys_combine_and_release() {
        let s = KeyState::default();
        s.press(Keys::UP);
        s.press(Keys::RIGHT);
        assert_eq!(s.sample(), Keys(Keys::UP | Keys::RIGHT));
        assert_eq!(s.sample(), Keys(Keys::UP | Keys::RIGHT), "held keys stay");
        s.release(Keys::UP);
        assert_eq!(s.sample(), Keys(Keys::RIGHT));
        s.press(Keys::RIGHT); // auto-repeat
        assert_eq!(s.sample(), Keys(Keys::RIGHT));
    }

    #[test]
    fn a_tap_between_two_ticks_counts_for_one_tick() {
        let s = KeyState::default();
        s.press(Keys::LEFT);
        s.release(Keys::LEFT);
        assert_eq!(s.sample(), Keys(Keys::LEFT));
        assert_eq!(s.sample(), Keys::none());
    }

    #[test]
    fn clear_drops_held_and_latched_keys() {
        let s = KeyState::default();
        s.press(Keys::DOWN);
        s.clear();
        assert_eq!(s.sample(), Keys::none());
        assert_eq!(s.held(), Keys::none());
    }
}
