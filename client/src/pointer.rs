//! Mouse and touch → the pointer of swarm-core's `ControlInput` (the mouse games).
//!
//! Pointer Events cover mouse, pen and touch alike; the listeners in `game_loop` turn each
//! event's position into world units with [`to_world`] and update a [`PointerState`];
//! every tick takes one [`PointerState::sample`]. Free of web-sys so it is tested natively.

use std::cell::Cell;

use swarm_core::input::Pointer;
use swarm_core::Vec2;

/// World position of a point `(x, y)` CSS pixels from the canvas's top-left corner, the
/// canvas being `width × height` CSS pixels on screen (it may be scaled by the page): the
/// field is 20 × 20 units whatever its size on screen.
pub fn to_world(x: f64, y: f64, width: f64, height: f64) -> Vec2 {
    let scale = |v: f64, size: f64| if size > 0.0 { (20.0 * v / size) as f32 } else { 0.0 };
    Vec2::new(scale(x, width), scale(y, height))
}

/// Where the pointer is held, plus a press that was released before the next tick.
///
/// The latch makes a tap shorter than one tick still act for one tick, as the keyboard's
/// does. Cells: the listeners and the frame loop use it from separate callbacks.
#[derive(Debug, Default)]
pub struct PointerState {
    held: Cell<Option<Pointer>>,
    latched: Cell<Option<Pointer>>,
}

impl PointerState {
    pub fn press(&self, at: Vec2) {
        let p = Pointer::at(at);
        self.held.set(Some(p));
        self.latched.set(Some(p));
    }

    /// A move: counts only while pressed (a hovering mouse exerts no force).
    pub fn moved(&self, at: Vec2) {
        if self.held.get().is_some() {
            self.held.set(Some(Pointer::at(at)));
        }
    }

    pub fn release(&self) {
        self.held.set(None);
    }

    /// Forgets everything (window blur, pointer cancelled).
    pub fn clear(&self) {
        self.held.set(None);
        self.latched.set(None);
    }

    /// The pointer of one tick; clears the latch.
    pub fn sample(&self) -> Option<Pointer> {
        let p = self.held.get().or(self.latched.get());
        self.latched.set(None);
        p
    }

    pub fn held(&self) -> Option<Pointer> {
        self.held.get()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn css_pixels_map_to_the_20_unit_field_at_any_size() {
        assert_eq!(to_world(300.0, 150.0, 600.0, 600.0), Vec2::new(10.0, 5.0));
        // The canvas shrunk to 300 px on a phone: the same spot of the field.
        assert_eq!(to_world(150.0, 75.0, 300.0, 300.0), Vec2::new(10.0, 5.0));
        assert_eq!(to_world(1.0, 1.0, 0.0, 0.0), Vec2::ZERO);
    }

    #[test]
    fn only_a_held_pointer_acts_and_moves_follow_it() {
        let p = PointerState::default();
        p.moved(Vec2::new(3.0, 3.0));
        assert_eq!(p.sample(), None, "hovering does nothing");
        p.press(Vec2::new(4.0, 5.0));
        assert_eq!(p.sample(), Some(Pointer(400, 500)));
        p.moved(Vec2::new(4.5, 5.0));
        assert_eq!(p.sample(), Some(Pointer(450, 500)));
        p.release();
        assert_eq!(p.sample(), None);
    }

    #[test]
    fn a_tap_between_two_ticks_still_acts_once() {
        let p = PointerState::default();
        p.press(Vec2::new(1.0, 2.0));
        p.release();
        assert_eq!(p.sample(), Some(Pointer(100, 200)));
        assert_eq!(p.sample(), None);
    }
}
