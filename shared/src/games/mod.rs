//! The registry of games. Every game the platform knows is listed here, by its URL name.

pub mod foraging;
pub mod journal_maze;
pub mod maze;
pub mod pyramid;
pub mod robot_positioning;
pub mod varying_control;
pub mod varying_noise;
pub mod varying_number;
pub mod varying_visualization;

use crate::game::GameDefinition;

/// Every game, in the order the landing page lists them.
pub fn all() -> &'static [&'static GameDefinition] {
    static ALL: [&GameDefinition; 6] = [
        &varying_number::GAME,
        &varying_visualization::GAME,
        &varying_noise::GAME,
        &varying_control::GAME,
        &robot_positioning::GAME,
        &foraging::GAME,
    ];
    &ALL
}

/// The game with this URL name.
pub fn find(name: &str) -> Option<&'static GameDefinition> {
    all().iter().copied().find(|g| g.name == name)
}
