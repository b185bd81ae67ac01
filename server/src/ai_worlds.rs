//! The worlds the automatic controller can drive: an S-maze with one object, as its
//! autopilot requires. The API checks AI trials against them, /watch offers them and a
//! results page links to the AI's runs on them.

use swarm_core::controller::layout::MazeLayout;
use swarm_core::game::GameDefinition;
use swarm_core::games::{self, journal_maze};

/// Whether the automatic controller can drive `game` (`MazeLayout::for_scene`).
pub fn drivable(game: &GameDefinition) -> bool {
    game.scene(&game.domain.levels()[0], None, 1)
        .is_ok_and(|scene| scene.workpieces.len() == 1 && MazeLayout::for_scene(&scene).is_some())
}

/// Every such world: the journal maze and every S-maze experiment.
pub fn all() -> Vec<&'static GameDefinition> {
    std::iter::once(&journal_maze::GAME)
        .chain(games::all().iter().copied())
        .filter(|g| drivable(g))
        .collect()
}
