//! "Varying control" (docs/original.md P2.3): with the mouse or a finger, sixteen robots push
//! blocks onto a pyramid of three goals on the short wall. The parameter is the controller:
//! attractive (robots are pulled toward the pointer), repulsive (pushed away from it) or global
//! (all pushed the same way, toward the pointer as seen from the centre). See [`crate::mouse`] for
//! the force laws.

use crate::game::GameDefinition;

/// The game; its one source of truth is `shared/experiments/varying-control.json`.
pub static GAME: std::sync::LazyLock<GameDefinition> =
    std::sync::LazyLock::new(|| crate::games::builtin(include_str!("../../experiments/varying-control.json")));
