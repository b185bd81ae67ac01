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

/// Worlds that are not player experiments but whose trials are stored and replayed: the
/// journal paper's maze, where the automatic controller runs.
pub fn controller_worlds() -> &'static [&'static GameDefinition] {
    static WORLDS: [&GameDefinition; 1] = [&journal_maze::GAME];
    &WORLDS
}

/// The game (or controller world) with this URL name.
pub fn find(name: &str) -> Option<&'static GameDefinition> {
    all()
        .iter()
        .chain(controller_worlds())
        .copied()
        .find(|g| g.name == name)
}
