//! The registry of games. The six experiments are files of the experiment format
//! (`shared/experiments/*.json`, compiled in; [`crate::experiment`]), and so is the journal
//! maze, a `scene` (not listed for players; the scenes of the controller's other
//! configurations are [`crate::controller::world::scene_for`]'s, in Rust). A server adds the
//! experiments it loads from a folder with [`register`] before it serves.

pub mod foraging;
pub mod journal_maze;
pub mod maze;
pub mod pyramid;
pub mod robot_positioning;
pub mod varying_control;
pub mod varying_noise;
pub mod varying_number;
pub mod varying_visualization;

use std::sync::RwLock;

use crate::game::GameDefinition;

/// A built-in experiment file as a definition. Its full checks run in the tests
/// (`shared/tests/experiment_files.rs`), not on every start of every page.
pub fn builtin(text: &str) -> GameDefinition {
    crate::experiment::load_checked_source(text).unwrap_or_else(|e| panic!("a built-in experiment does not load: {e}"))
}

/// The built-in experiments, in the order the landing page lists them.
pub fn builtins() -> [&'static GameDefinition; 6] {
    [
        &varying_number::GAME,
        &varying_visualization::GAME,
        &varying_noise::GAME,
        &varying_control::GAME,
        &robot_positioning::GAME,
        &foraging::GAME,
    ]
}

/// Whether `name` is a built-in game's or controller world's: every client knows its
/// definition, so no page hands it over.
pub fn is_built_in(name: &str) -> bool {
    builtins().iter().chain(controller_worlds()).any(|b| b.name == name)
}

/// Definitions added at run time (a server's `--experiments` folder, a page's definition).
static REGISTERED: RwLock<Vec<&'static GameDefinition>> = RwLock::new(Vec::new());

/// Why a definition cannot be registered: its name is taken.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NameTaken {
    pub name: String,
    pub built_in: bool,
}

impl std::fmt::Display for NameTaken {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.built_in {
            write!(f, "{:?} is the name of a built-in game; choose another", self.name)
        } else {
            write!(f, "two experiments are named {:?}", self.name)
        }
    }
}

/// Adds definitions, all or none: a name may not repeat a built-in's or, with other
/// content, one registered before (the same content again is accepted and kept once).
pub fn register(defs: Vec<GameDefinition>) -> Result<Vec<&'static GameDefinition>, NameTaken> {
    let mut registered = REGISTERED.write().expect("the registry lock is never poisoned");
    for (i, d) in defs.iter().enumerate() {
        let built_in = is_built_in(d.name);
        let clash = registered.iter().any(|r| r.name == d.name && r.version != d.version)
            || defs[..i].iter().any(|o| o.name == d.name);
        if built_in || clash {
            return Err(NameTaken {
                name: d.name.to_owned(),
                built_in,
            });
        }
    }
    let mut out = Vec::new();
    for d in defs {
        match registered.iter().find(|r| r.name == d.name) {
            Some(existing) => out.push(*existing),
            None => {
                let d: &'static GameDefinition = Box::leak(Box::new(d));
                registered.push(d);
                out.push(d);
            }
        }
    }
    Ok(out)
}

/// The definitions added at run time (what a page must hand its client: the client knows
/// only the built-in ones).
pub fn registered() -> Vec<&'static GameDefinition> {
    REGISTERED.read().expect("the registry lock is never poisoned").clone()
}

/// Every experiment offered to players, built-ins first, in the order the landing page lists
/// them.
pub fn all() -> Vec<&'static GameDefinition> {
    let registered = REGISTERED.read().expect("the registry lock is never poisoned");
    builtins()
        .into_iter()
        .chain(registered.iter().copied().filter(|d| d.listed))
        .collect()
}

/// Worlds that are not player experiments but whose trials are stored and replayed: the
/// journal paper's maze, where the automatic controller runs, and registered scenes.
pub fn controller_worlds() -> &'static [&'static GameDefinition] {
    static WORLDS: std::sync::LazyLock<[&GameDefinition; 1]> = std::sync::LazyLock::new(|| [&*journal_maze::GAME]);
    &*WORLDS
}

/// The game (or controller world) with this URL name.
pub fn find(name: &str) -> Option<&'static GameDefinition> {
    if let Some(g) = builtins()
        .into_iter()
        .chain(controller_worlds().iter().copied())
        .find(|g| g.name == name)
    {
        return Some(g);
    }
    let registered = REGISTERED.read().expect("the registry lock is never poisoned");
    registered.iter().copied().find(|g| g.name == name)
}
