//! The end screen after a saved trial: the server renders it (the player's time, the plot
//! of everyone's results with the player's own marked, the stars, "Play again" and "Next
//! experiment", and for a participant sent by a recruiting service the study's progress or
//! its completion code and link) as an HTML fragment at `/trials/{id}/end`; this puts it
//! into the page's `#end-screen` and shows it. On the maze games it adds "Watch the AI play
//! this maze", a link to `/watch` with the same level. A trial the server has not verified
//! yet comes back "being checked" (`data-status="pending"`): the fragment is fetched again a
//! little later, until the verdict is in (its star, its place among everyone's).

use swarm_core::game::ParameterValue;

use crate::api;
use crate::watch::world::World;

/// Where the fragment of a trial's end screen is.
pub fn url(trial_id: &str) -> String {
    format!("/trials/{trial_id}/end")
}

/// `/watch` on the world and level of a finished trial, if the controller can drive it.
pub fn watch_url(game: &str, parameter: &ParameterValue) -> Option<String> {
    // The world's level is one of /watch's settings (its definition says which).
    let level = match World::from_name(game)?.level() {
        Some(setting) => format!("&{}={parameter}", setting.query_key()),
        None => String::new(),
    };
    Some(format!("/watch?world={game}{level}"))
}

/// Waits before asking again for the end screen of a trial awaiting its verdict: soon at
/// first (verification takes well under a second), then less often, about a minute in all.
const RECHECK_MS: [i32; 8] = [500, 1000, 1500, 2000, 4000, 8000, 15_000, 30_000];

/// Whether the fragment is of a trial awaiting its verdict.
fn awaits_verdict(html: &str) -> bool {
    html.contains("data-status=\"pending\"")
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
    let waits = std::iter::once(0).chain(RECHECK_MS);
    for (round, wait) in waits.enumerate() {
        if wait > 0 && api::sleep_ms(wait).await.is_err() {
            return;
        }
        match api::get_text(&url(trial_id), "text/html").await {
            Ok((200, mut html)) => {
                let pending = awaits_verdict(&html);
                if let Some(url) = watch_url(game, parameter) {
                    html.push_str(&watch_button(&url));
                }
                section.set_inner_html(&html);
                if round == 0 {
                    let _ = section.remove_attribute("hidden");
                    section.scroll_into_view();
                }
                if !pending {
                    return;
                }
            }
            Ok((status, body)) => {
                let message = api::error_text(status, &body);
                web_sys::console::error_1(&format!("SwarmControl: no end screen: {message}").into());
                return;
            }
            Err(message) => {
                web_sys::console::error_1(&format!("SwarmControl: no end screen: {message}").into());
                return;
            }
        }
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

    #[test]
    fn only_a_trial_awaiting_its_verdict_is_asked_for_again() {
        assert!(awaits_verdict(
            "<div class=\"end-screen-body\" data-status=\"pending\">"
        ));
        assert!(!awaits_verdict(
            "<div class=\"end-screen-body\" data-status=\"verified\">"
        ));
        assert!(!awaits_verdict(
            "<div class=\"end-screen-body\" data-status=\"rejected\">"
        ));
        assert!(RECHECK_MS.iter().map(|ms| i64::from(*ms)).sum::<i64>() >= 60_000);
    }
}
