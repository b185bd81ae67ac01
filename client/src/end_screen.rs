//! The end screen after a saved trial: the server renders it (the player's time, the plot
//! of everyone's results with the player's own marked, the stars, "Play again" and "Next
//! experiment", and for a participant sent by a recruiting service the study's progress or
//! its completion code and link) as an HTML fragment at `/trials/{id}/end`; this puts it
//! into the page's `#end-screen` and shows it. On the maze games it adds "Watch the AI play
//! this maze", a link to `/watch` with the same level.

use swarm_core::game::ParameterValue;

use crate::api;
use crate::watch::world::{watchable, World};

/// Where the fragment of a trial's end screen is.
pub fn url(trial_id: &str) -> String {
    format!("/trials/{trial_id}/end")
}

/// `/watch` on the world and level of a finished trial, if the controller can drive it.
pub fn watch_url(game: &str, parameter: &ParameterValue) -> Option<String> {
    if !watchable(game) {
        return None;
    }
    let level = match (World::from_name(game)?, parameter) {
        (World::VaryingNumber, ParameterValue::Integer(n)) => format!("&robots={n}"),
        (World::VaryingVisualization, ParameterValue::Choice(view)) => format!("&view={view}"),
        (World::JournalMaze, ParameterValue::Integer(w)) => format!("&noise={w}"),
        _ => String::new(),
    };
    Some(format!("/watch?world={game}{level}"))
}

/// The button under the server's end screen.
fn watch_button(url: &str) -> String {
    format!("<p class=\"end-actions\"><a class=\"button\" href=\"{url}\">Watch the AI play this maze</a></p>")
}

pub async fn show(trial_id: &str, game: &str, parameter: &ParameterValue) {
    let Some(document) = web_sys::window().and_then(|w| w.document()) else {
        return;
    };
    let Some(section) = document.get_element_by_id("end-screen") else {
        return;
    };
    match api::get_text(&url(trial_id), "text/html").await {
        Ok((200, mut html)) => {
            if let Some(url) = watch_url(game, parameter) {
                html.push_str(&watch_button(&url));
            }
            section.set_inner_html(&html);
            let _ = section.remove_attribute("hidden");
            section.scroll_into_view();
        }
        Ok((status, body)) => {
            let message = api::error_text(status, &body);
            web_sys::console::error_1(&format!("SwarmControl: no end screen: {message}").into());
        }
        Err(message) => web_sys::console::error_1(&format!("SwarmControl: no end screen: {message}").into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_maze_games_link_to_the_ai_on_their_level() {
        assert_eq!(
            watch_url("varying-number", &ParameterValue::Integer(137)).as_deref(),
            Some("/watch?world=varying-number&robots=137")
        );
        assert_eq!(
            watch_url("varying-visualization", &ParameterValue::Choice("mean".into())).as_deref(),
            Some("/watch?world=varying-visualization&view=mean")
        );
        assert_eq!(
            watch_url("varying-noise", &ParameterValue::Integer(20)),
            None,
            "the pyramid"
        );
        assert_eq!(watch_url("foraging", &ParameterValue::Choice("global".into())), None);
        assert!(watch_button("/watch?world=varying-number").contains("Watch the AI play this maze"));
    }
}
