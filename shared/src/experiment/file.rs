//! An experiment file as the server's `--experiments` folder takes it: its text loaded and
//! checked, and its name the file's own. The server and the libraries (`python/`, `node/`)
//! read a file this one way, so a bad file gives everywhere the message the server gives.

use crate::game::GameDefinition;

/// Loads the text of a file whose name without `.json` is `stem`: the file's full checks
/// ([`super::load`]), then its name, which must be the experiment's. The message is the
/// server's, without the path it puts before it.
pub fn load_file(stem: &str, text: &str) -> Result<GameDefinition, String> {
    let game = super::load(text).map_err(|e| e.to_string())?;
    if stem != game.name {
        return Err(format!(
            "name: the file of experiment {:?} must be called {}.json",
            game.name, game.name
        ));
    }
    Ok(game)
}
