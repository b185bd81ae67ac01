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

/// What the element a key event is aimed at does with keys of its own
/// ([`crate::key_target`] reads it from the event).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// The page, the canvas, or any element without keys of its own.
    Page,
    /// A button, link or `<summary>`: Space and Enter activate it, arrows do nothing.
    Control,
    /// A text field, a select, any `<input>` (radios and sliders take the arrows) or an
    /// editable element: every key is the user's.
    TextEntry,
}

/// Whether a direction key goes to the game, which then steers with it and keeps it from
/// scrolling the page; otherwise the browser does what it always does (scrolls, moves the
/// caret, changes a select).
///
/// The game takes arrows and WASD only while it can use them (`wants`: a keyboard game
/// before or during play, /watch until the run ends), while its field is at least partly on
/// screen (a player who scrolled away to read cannot see what they would steer), and never
/// from a form field.
pub fn game_takes_direction(wants: bool, target: Target, field_on_screen: bool) -> bool {
    wants && field_on_screen && target != Target::TextEntry
}

/// Whether a key that activates a focused control (Space, Enter) goes to the game: only
/// when nothing that takes it has the focus, so a keyboard user can still press a focused
/// button or follow a focused link, and Space still scrolls the page when the field is off
/// screen.
pub fn game_takes_activation(wants: bool, target: Target, field_on_screen: bool) -> bool {
    wants && field_on_screen && target == Target::Page
}

/// Whether a letter shortcut (/watch's H, N, R, 1–3) goes to the game: anywhere but in a
/// form field, while the field is on screen.
pub fn game_takes_shortcut(target: Target, field_on_screen: bool) -> bool {
    field_on_screen && target != Target::TextEntry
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
    fn the_game_takes_direction_keys_only_when_it_can_use_them() {
        use Target::*;
        assert!(game_takes_direction(true, Page, true));
        assert!(
            game_takes_direction(true, Control, true),
            "arrows on a focused button steer"
        );
        assert!(
            !game_takes_direction(true, TextEntry, true),
            "a form field keeps its keys"
        );
        assert!(
            !game_takes_direction(true, Page, false),
            "the field is scrolled away: the page scrolls"
        );
        assert!(
            !game_takes_direction(false, Page, true),
            "the game is over: the page scrolls"
        );
    }

    #[test]
    fn space_and_enter_stay_with_a_focused_control() {
        use Target::*;
        assert!(game_takes_activation(true, Page, true));
        assert!(
            !game_takes_activation(true, Control, true),
            "Space presses the focused button"
        );
        assert!(!game_takes_activation(true, TextEntry, true));
        assert!(
            !game_takes_activation(true, Page, false),
            "Space scrolls when the field is away"
        );
        assert!(!game_takes_activation(false, Page, true));
        assert!(game_takes_shortcut(Control, true));
        assert!(!game_takes_shortcut(TextEntry, true), "typing a seed is not a shortcut");
        assert!(!game_takes_shortcut(Page, false));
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
