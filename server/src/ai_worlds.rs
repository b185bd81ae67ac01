//! The worlds the automatic controller can drive: an S-maze with one object, as its
//! autopilot requires. The API checks AI trials against them, /watch offers them and a
//! results page links to the AI's runs on them.

use swarm_core::game::GameDefinition;
use swarm_core::games::{self, journal_maze};

/// Whether the automatic controller can drive `game`: a property of its definition (a file
/// says `automatic_controller`, and its load checks the scene is an S-maze with one piece).
pub fn drivable(game: &GameDefinition) -> bool {
    game.automatic_controller.is_some()
}

/// Every such world: the journal maze and every S-maze experiment.
pub fn all() -> Vec<&'static GameDefinition> {
    std::iter::once(&*journal_maze::GAME)
        .chain(games::all())
        .filter(|g| drivable(g))
        .collect()
}
