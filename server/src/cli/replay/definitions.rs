//! The definitions a download's trials are replayed under: the built-in games (and the
//! automatic controller's worlds), the experiment files given with `--experiments` and those
//! a dataset carries (`definitions/`), found
//! as the server finds a trial's (`crate::experiments::definition_for`): by version, or by
//! name for trials from before versions.

use std::path::Path;

use swarm_core::game::GameDefinition;
use swarm_core::games;

pub struct Definitions {
    files: Vec<GameDefinition>,
}

impl Definitions {
    /// The built-in games, the files of `experiments` and the definitions `carried` by the
    /// datasets read.
    pub fn load(experiments: Option<&Path>, carried: Vec<GameDefinition>) -> Result<Self, String> {
        let mut files = match experiments {
            Some(dir) => crate::experiments::load_dir(dir)?,
            None => Vec::new(),
        };
        files.extend(carried);
        Ok(Self { files })
    }

    fn all(&self) -> impl Iterator<Item = &GameDefinition> {
        games::builtins()
            .into_iter()
            .chain(games::controller_worlds().iter().copied())
            .chain(&self.files)
    }

    /// The definition of `game` at `version`; a version not at hand names the flag that
    /// brings it.
    pub fn find(&self, game: &str, version: Option<&str>) -> Result<&GameDefinition, String> {
        self.all()
            .find(|g| g.name == game && (version.is_none() || g.version == version))
            .ok_or_else(|| match version {
                Some(v) => format!(
                    "definition version {v} of {game:?} is not at hand: give its experiment file with --experiments DIR"
                ),
                None => format!("there is no game {game:?}: give its experiment file with --experiments DIR"),
            })
    }
}
