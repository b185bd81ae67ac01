//! How the server hands a game page its trial, and the client reads it back: the game
//! canvas's data attributes, and the settings of the start script (`static/js/trial-start.js`),
//! which asks for the play page's trial while the wasm module downloads. The server writes
//! the settings into the page as JSON in a `<script type="application/json">` element, so
//! the script spells no path or attribute of its own.

use serde::{Deserialize, Serialize};

use super::{paths, StartRequest};

/// The game canvas's attributes: `data-game` always; on the sandbox page also the others.
pub mod attribute {
    /// The game's name.
    pub const GAME: &str = "data-game";
    /// Present on the sandbox page: free play, nothing recorded.
    pub const SANDBOX: &str = "data-sandbox";
    /// The sandbox's parameter, as JSON.
    pub const PARAMETER: &str = "data-parameter";
    /// The sandbox's view (a visualisation name), or empty for the game's own.
    pub const VIEW: &str = "data-view";
    /// The sandbox's seed.
    pub const SEED: &str = "data-seed";
}

/// The id of the element that holds the start script's [`StartScript`] as JSON.
pub const START_SCRIPT_ID: &str = "trial-start-settings";

/// What the play page's start script needs: where to ask, what to send, and where the
/// server draws a start scene's still: `preview`, with the answer's fields named in
/// `preview_query` as its query (`/preview/GAME?parameter=&seed=&variant=`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StartScript {
    pub url: String,
    pub request: StartRequest,
    pub preview: String,
    pub preview_query: Vec<String>,
}

/// The fields of a [`super::Started`] that choose a start scene's still, which are also the
/// preview's query words.
pub const PREVIEW_QUERY: [&str; 3] = ["parameter", "seed", "variant"];

impl StartScript {
    /// The settings of `game`'s play page.
    pub fn for_game(game: &str) -> Self {
        StartScript {
            url: paths::START.to_owned(),
            request: StartRequest::person(game),
            preview: format!("/preview/{game}"),
            preview_query: PREVIEW_QUERY.map(str::to_owned).to_vec(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_start_scripts_settings_as_json() {
        assert_eq!(
            serde_json::to_string(&StartScript::for_game("foraging")).unwrap(),
            r#"{"url":"/api/trials/start","request":{"game":"foraging"},"preview":"/preview/foraging","preview_query":["parameter","seed","variant"]}"#
        );
    }
}
