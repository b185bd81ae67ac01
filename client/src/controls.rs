//! Everything the player steers with, gathered into one `ControlInput` per tick: keys
//! (keyboard and the on-screen arrows), tilt, and the pointer (mouse games).

use swarm_core::input::{ControlInput, Keys};

use crate::keyboard::KeyState;
use crate::pointer::PointerState;
use crate::tilt::TiltState;

#[derive(Debug, Default)]
pub struct Controls {
    pub keys: KeyState,
    pub pointer: PointerState,
    pub tilt: TiltState,
}

impl Controls {
    /// The input of one tick (clears the tap latches).
    pub fn sample(&self) -> ControlInput {
        ControlInput {
            keys: Keys(self.keys.sample().0 | self.tilt.sample()),
            pointer: self.pointer.sample(),
            force: None,
        }
    }

    pub fn clear(&self) {
        self.keys.clear();
        self.pointer.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarm_core::input::Pointer;
    use swarm_core::Vec2;

    #[test]
    fn keys_tilt_and_pointer_merge_into_one_input() {
        let c = Controls::default();
        assert_eq!(c.sample(), ControlInput::default());
        c.keys.press(Keys::LEFT);
        c.tilt.reading(0.0, 0.0, 0, true);
        c.tilt.reading(-10.0, 0.0, 0, true);
        c.pointer.press(Vec2::new(2.0, 3.0));
        let input = c.sample();
        assert_eq!(input.keys, Keys(Keys::LEFT | Keys::UP));
        assert_eq!(input.pointer, Some(Pointer(200, 300)));
        c.clear();
        assert_eq!(c.sample().pointer, None);
    }
}
