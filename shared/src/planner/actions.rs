//! What the planner may do at a decision, as the game's input kind allows: hold a
//! direction key (one or a diagonal pair; never none, so no idle pause opens) or press the
//! pointer at a point of a half-unit grid around the swarm (the mouse laws: the attractive
//! and repulsive ones act around the pointer, the global one by its direction from the
//! field's centre).

use crate::game::InputModel;
use crate::input::ControlInput;
use crate::mouse::{MouseController, FIELD_CENTRE};
use crate::sim::Simulation;
use crate::Vec2;

/// One choice, held for a decision's ticks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    Keys(u8),
    /// The pointer at the swarm's mean plus this offset (in half units), or for the global
    /// law at the field's centre plus it.
    Pointer(i8, i8),
}

/// The keys held: the keyboard autopilot's choices but none (a planner never idles, so its
/// logs never open the idle pause), in its order.
fn keys() -> &'static [u8] {
    &crate::controller::keyboard::CHOICES[1..]
}

/// Eight directions, in half units (a unit step, a diagonal about as long).
const DIRECTIONS: [(i8, i8); 8] = [(2, 0), (-2, 0), (0, 2), (0, -2), (1, 1), (1, -1), (-1, 1), (-1, -1)];

/// Every action of an input kind, in a fixed order.
pub fn all(input: InputModel) -> Vec<Action> {
    match input {
        InputModel::Keyboard { .. } => keys().iter().map(|&k| Action::Keys(k)).collect(),
        InputModel::Mouse {
            controller: MouseController::Global,
        } => DIRECTIONS.iter().map(|&(x, y)| Action::Pointer(4 * x, 4 * y)).collect(),
        InputModel::Mouse { .. } => [2, 4]
            .iter()
            .flat_map(|&r| DIRECTIONS.iter().map(move |&(x, y)| Action::Pointer(r * x, r * y)))
            .collect(),
    }
}

/// The input an action gives in `sim`'s present state: the pointer's point is fixed at the
/// decision and held (rounded to the half-unit grid, inside the field).
pub fn input(action: Action, sim: &Simulation) -> ControlInput {
    match action {
        Action::Keys(k) => ControlInput::keys(k),
        Action::Pointer(x, y) => {
            let origin = match sim.scene().input {
                InputModel::Mouse {
                    controller: MouseController::Global,
                } => FIELD_CENTRE,
                _ => sim.swarm_moments().map_or(FIELD_CENTRE, |m| m.mean),
            };
            let at = origin + Vec2::new(f32::from(x), f32::from(y)) * 0.5;
            let grid = |v: f32| ((v * 2.0).round() * 0.5).clamp(0.0, 20.0);
            ControlInput::pointer(Vec2::new(grid(at.x), grid(at.y)))
        }
    }
}
