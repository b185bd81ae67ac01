//! The registry of games. Every game the platform knows is listed here, by its URL name.

pub mod maze;
pub mod varying_number;

use crate::game::GameDefinition;

/// Every game, in the order the landing page lists them.
pub fn all() -> &'static [&'static GameDefinition] {
    static ALL: [&GameDefinition; 1] = [&varying_number::GAME];
    &ALL
}

/// The game with this URL name.
pub fn find(name: &str) -> Option<&'static GameDefinition> {
    all().iter().copied().find(|g| g.name == name)
}
