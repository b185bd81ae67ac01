//! The end screen after a saved trial: the server renders it (the player's time, the plot
//! of everyone's results with the player's own marked, the stars, "Play again" and "Next
//! experiment", and for a participant sent by a recruiting service the study's progress or
//! its completion code and link) as an HTML fragment at `/trials/{id}/end`; this puts it
//! into the page's `#end-screen` and shows it. On the maze games it adds "Watch the AI play
//! this maze", a link to `/watch` with the same level. A trial the server has not verified
//! yet is "being checked": its status (`GET /api/trials/{id}/status`) is asked again a
//! little later, until the verdict is in, and then the fragment is fetched anew (its star,
//! its place among everyone's).

use swarm_core::game::ParameterValue;
use swarm_core::trial_protocol::{paths, StatusView, TrialStatus};
use wasm_bindgen::JsValue;
use web_sys::{Document, Element};

use crate::api;
use crate::watch::world::World;

/// `/watch` on the world and level of a finished trial, if the controller can drive it.
pub fn watch_url(game: &str, parameter: &ParameterValue) -> Option<String> {
    // The world's level is one of /watch's settings (its definition says which).
    let level = match World::from_name(game)?.level() {
        Some(setting) => format!("&{}={parameter}", setting.query_key()),
        None => String::new(),
    };
    Some(format!("/watch?world={game}{level}"))
}

/// Waits before asking again for the status of a trial awaiting its verdict: soon at first
/// (verification takes well under a second), then less often, about a minute in all.
const RECHECK_MS: [i32; 8] = [500, 1000, 1500, 2000, 4000, 8000, 15_000, 30_000];

/// The button under the server's end screen on the maze games.
const WATCH_BUTTON: &str = "Watch the AI play this maze";

/// Whether the trial still awaits its verdict (so its end screen will change).
fn awaits_verdict(view: &StatusView) -> bool {
    view.status == TrialStatus::Pending
}

pub async fn show(trial_id: &str, game: &str, parameter: &ParameterValue) {
    let Some(document) = web_sys::window().and_then(|w| w.document()) else {
        return;
    };
    let Some(section) = document.get_element_by_id("end-screen") else {
        return;
    };
    let watch = watch_url(game, parameter);
    let screen = EndScreen {
        document: &document,
        section: &section,
        trial_id,
        watch: watch.as_deref(),
    };
    if !screen.fetch().await {
        return;
    }
    let _ = section.remove_attribute("hidden");
    section.scroll_into_view();
    for wait in RECHECK_MS {
        if api::sleep_ms(wait).await.is_err() {
            return;
        }
        match api::trial_status(trial_id).await {
            Ok(view) if awaits_verdict(&view) => {}
            // The verdict is in (the fragment shown may be of before it): the screen anew.
            Ok(_) => {
                screen.fetch().await;
                return;
            }
            Err(message) => {
                web_sys::console::error_1(&format!("SwarmControl: no status of the trial: {message}").into());
                return;
            }
        }
    }
}

/// The page's end screen of one trial.
struct EndScreen<'a> {
    document: &'a Document,
    section: &'a Element,
    trial_id: &'a str,
    /// Where "Watch the AI play this maze" leads, on the maze games.
    watch: Option<&'a str>,
}

impl EndScreen<'_> {
    /// Fetches the server's fragment and puts it in the section (with the button);
    /// whether there was one.
    async fn fetch(&self) -> bool {
        let failed = match api::get_text(&paths::end_screen(self.trial_id), "text/html").await {
            Ok((200, html)) => {
                self.section.set_inner_html(&html);
                if let Some(url) = self.watch {
                    if let Err(e) = self.add_watch_button(url) {
                        web_sys::console::error_2(&"SwarmControl: no watch button:".into(), &e);
                    }
                }
                return true;
            }
            Ok((status, body)) => api::error_text(status, &body),
            Err(message) => message,
        };
        web_sys::console::error_1(&format!("SwarmControl: no end screen: {failed}").into());
        false
    }

    /// `<p class="end-actions"><a class="button" href=URL>Watch the AI play this maze</a></p>`
    /// under the fragment.
    fn add_watch_button(&self, url: &str) -> Result<(), JsValue> {
        let actions = self.document.create_element("p")?;
        actions.set_class_name("end-actions");
        let button = self.document.create_element("a")?;
        button.set_class_name("button");
        button.set_attribute("href", url)?;
        button.set_text_content(Some(WATCH_BUTTON));
        actions.append_child(&button)?;
        self.section.append_child(&actions)?;
        Ok(())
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
    }

    #[test]
    fn only_a_trial_awaiting_its_verdict_is_asked_for_again() {
        let status = |json: &str| awaits_verdict(&api::parse_status(200, json).unwrap());
        assert!(status(r#"{"id":"t","status":"pending"}"#));
        assert!(!status(r#"{"id":"t","status":"verified"}"#));
        assert!(!status(r#"{"id":"t","status":"rejected","rejection_reason":"why"}"#));
        assert!(RECHECK_MS.iter().map(|ms| i64::from(*ms)).sum::<i64>() >= 60_000);
    }
}
