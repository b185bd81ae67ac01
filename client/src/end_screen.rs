//! The end screen after a saved trial: the server renders it (the player's time, the plot
//! of everyone's results with the player's own marked, the stars, "Play again" and "Next
//! experiment") as an HTML fragment at `/trials/{id}/end`; this puts it into the page's
//! `#end-screen` and shows it.

use crate::api;

/// Where the fragment of a trial's end screen is.
pub fn url(trial_id: &str) -> String {
    format!("/trials/{trial_id}/end")
}

pub async fn show(trial_id: &str) {
    let Some(document) = web_sys::window().and_then(|w| w.document()) else {
        return;
    };
    let Some(section) = document.get_element_by_id("end-screen") else {
        return;
    };
    match api::get_text(&url(trial_id), "text/html").await {
        Ok((200, html)) => {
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
