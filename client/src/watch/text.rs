//! Every string of `/watch`, in the player's formats (`crate::text`) where they overlap, so
//! the AI's outcome reads like a human trial's.

use swarm_core::controller::ai_trial::AiOutcome;
use swarm_core::trial_run::headline::time_is_up;

use super::session::Driver;
use crate::text::seconds;

/// The end overlay's headline.
pub fn headline(outcome: AiOutcome, ticks: u32, timeout_ticks: u32) -> String {
    match outcome {
        AiOutcome::Delivered => format!("The AI finished in {} seconds!", seconds(ticks)),
        AiOutcome::Timeout => time_is_up(timeout_ticks),
        AiOutcome::Failed => format!(
            "The controller lost its swarm after {} seconds (no robot in its region).",
            seconds(ticks)
        ),
    }
}

/// The line under the headline: where the record went.
pub fn not_stored(reason: &str) -> String {
    format!("Not stored: {reason}.")
}

pub const SAVED_AI: &str = "Saved as an AI trial.";
pub const WATCH_AGAIN: &str = "Press R or click the field to watch again.";

/// The line above the field while running: who drives, at what speed, in which mode.
pub fn status(driver: Driver, preset: &str, mode: &str, speed: u32, paused: bool) -> String {
    let who = match driver {
        Driver::Ai => format!("AI ({preset}) steering: {mode}."),
        Driver::Human => format!("You are steering (the AI would: {mode}). Press H to hand back."),
    };
    let pace = if paused {
        "Paused.".to_owned()
    } else {
        format!("{speed}x.")
    };
    format!("{who} {pace}")
}

/// The links under the field once the run is over (the `#end-screen` section): the AI's
/// stored trials on the results page, the world played by a human, and watching again.
pub fn end_links(game: &str, saved: bool) -> String {
    let results = format!("/results/{game}?source=ai");
    let mut html = String::new();
    if saved {
        html.push_str(&format!(
            "<p>This run is stored as an AI trial: compare it with the controller's other runs on <a href=\"{results}\">the results (source: ai)</a>.</p>\n"
        ));
    }
    html.push_str("<p class=\"end-actions\"><a class=\"button\" href=\"\">Watch again</a>");
    if games_played_by_people(game) {
        html.push_str(&format!(
            " <a class=\"button\" href=\"/play/{game}\">Play it yourself</a>"
        ));
    }
    html.push_str("</p>\n");
    html
}

/// The journal maze is the controller's world only; the others are experiments.
fn games_played_by_people(game: &str) -> bool {
    swarm_core::games::all().iter().any(|g| g.name == game)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outcomes_read_like_a_human_trials() {
        assert_eq!(
            headline(AiOutcome::Delivered, 5460, 60_000),
            "The AI finished in 91.0 seconds!"
        );
        assert_eq!(
            headline(AiOutcome::Timeout, 60_000, 60_000),
            "Time is up: the limit is 1000 seconds."
        );
        assert!(headline(AiOutcome::Failed, 600, 60_000).contains("after 10.0 seconds"));
        assert_eq!(not_stored("custom world"), "Not stored: custom world.");
        assert_eq!(
            status(Driver::Ai, "vi-pf-or", "Push", 16, false),
            "AI (vi-pf-or) steering: Push. 16x."
        );
        assert!(status(Driver::Human, "vi", "Push", 1, true).ends_with("Press H to hand back. Paused."));
    }

    #[test]
    fn end_links_lead_to_the_ai_results_and_to_playing() {
        let saved = end_links("varying-number", true);
        assert!(saved.contains("/results/varying-number?source=ai"));
        assert!(saved.contains("/play/varying-number"));
        let journal = end_links("journal-maze", false);
        assert!(!journal.contains("/results/") && !journal.contains("/play/"));
        assert!(journal.contains("Watch again"));
    }
}
