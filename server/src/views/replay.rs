//! `/trials/{id}/replay`: a stored trial played back in the browser by the same core that
//! verified it (`client/src/replay`). The page carries the trial (`replay-trial`, a
//! [`ReplayView`]) and, for a file experiment, the definition version it was played under;
//! its buttons, speeds, views and overlays are `swarm_core::replay_protocol`'s words.

use maud::{html, Markup};
use swarm_core::game::GameDefinition;
use swarm_core::games;
use swarm_core::look::FIELD_PX;
use swarm_core::record::Outcome;
use swarm_core::replay_protocol::{speed_name, ReplayAction, ReplayOverlay, ReplayView, SPEEDS};
use swarm_core::time::ticks_to_seconds;
use swarm_core::trial_protocol::TrialStatus;
use swarm_core::visualization::Visualization;

use super::json_script;
use super::layout::{game_page, Bundle};
use super::results::numbers::fmt_result;

/// The id of the page's data block holding the [`ReplayView`].
pub const TRIAL_DATA_ID: &str = "replay-trial";

/// The replay page of `view`, a trial of `game`; `own`: the asker sent it.
pub fn replay_page(game: &GameDefinition, view: &ReplayView, own: bool, driveable: bool) -> Markup {
    let record = &view.record;
    let who = match (&view.controller, own) {
        (Some(preset), _) => format!("The automatic controller ({preset})"),
        (None, true) => "You".to_owned(),
        (None, false) => "A player".to_owned(),
    };
    let seconds = fmt_result(Some(ticks_to_seconds(record.completion_ticks)));
    let ending = match record.outcome {
        Outcome::Won => format!("won in {seconds} s"),
        Outcome::Abandoned => format!("stopped after {seconds} s without a win"),
    };
    game_page(
        &format!("Replay: {}", game.title),
        Bundle::Watch,
        html! {},
        html! {
            h1 { "Replay: " (game.title) }
            p class="intro" {
                (who) " played this game and " (ending) ". The replay simulates it again from its input log, tick by tick, with the code that verified it."
            }
            p class="replay-level" {
                (game.parameter_label) ": " (record.parameter.to_string()) " · seed " (record.seed)
                @if let Some(hash) = &view.final_hash { " · final state " code { (hash) } }
            }
            @match (view.status, &view.rejection_reason) {
                (TrialStatus::Verified, _) => {}
                (TrialStatus::Pending, _) => p class="notice" {
                    "Only you can watch this replay while the server has not verified the game yet."
                },
                (TrialStatus::Rejected, reason) => p class="notice" {
                    "Only you can watch this replay: the server rejected the game"
                    @if let Some(reason) = reason { " (" (reason) ")" } "."
                },
            }
            div class="game replay" {
                canvas id="game-canvas" width=(FIELD_PX) height=(FIELD_PX) data-replay=(view.id) tabindex="0" role="img"
                    aria-label=(format!("The replay of this game of {}", game.title)) {}
                input type="range" id="replay-scrub" class="replay-scrub" min="0" max=(record.completion_ticks) value="0" step="1"
                    aria-label="Simulated time (ticks)";
                div class="watch-controls replay-controls" role="toolbar" aria-label="Replay controls" {
                    @for action in ReplayAction::ALL {
                        button type="button" data-replay=(action.name()) title=(button_title(action)) { (button_text(action)) }
                    }
                    label { "Speed "
                        select id="replay-speed" {
                            @for speed in SPEEDS {
                                option value=(speed_name(speed)) selected[speed == 1.0] { (speed_label(speed)) }
                            }
                        }
                    }
                    label { "View "
                        select id="replay-view" {
                            option value="" selected { "as played" }
                            @for v in Visualization::ALL {
                                option value=(v.name()) { (v.label()) }
                            }
                        }
                    }
                }
                div id="game-status" role="status" {}
                fieldset class="watch-overlays replay-overlays" {
                    legend { "Overlays" }
                    @for overlay in ReplayOverlay::ALL.into_iter().filter(|o| *o != ReplayOverlay::Race || driveable) {
                        label { input type="checkbox" data-replay-overlay=(overlay.name()) checked[overlay.on_at_first()]; " " (overlay.label()) }
                    }
                }
            }
            section class="science" {
                h2 { "About replays" }
                p {
                    "Keys: Space plays or pauses, the left and right arrows step one tick, Home goes back to the start. "
                    "The scrub bar seeks to any tick. The view menu shows the game as another view would have shown it "
                    "to the player; the physics is the same in every view."
                }
                p {
                    "Every trial on this site is stored with its input log, and its result counts only once the server "
                    "has replayed that log to the same outcome. A verified game's replay can be watched by anyone who has "
                    "this link. Researchers can replay whole downloads with "
                    code { "swarmcontrol replay" } " (see the results pages' dataset)."
                }
            }
            (json_script(TRIAL_DATA_ID, view))
            // A file experiment's definition, the version the trial was played under; the
            // client knows the built-in ones.
            (json_script("experiment-definitions", &game.source.filter(|_| !games::is_built_in(game.name)).into_iter().collect::<Vec<_>>()))
            script type="module" src=(crate::static_names::url("/static/js/replay.js")) {}
        },
    )
}

fn button_text(action: ReplayAction) -> &'static str {
    match action {
        ReplayAction::Start => "Start",
        ReplayAction::StepBack => "◀ Tick",
        ReplayAction::Play => "Play",
        ReplayAction::Step => "Tick ▶",
    }
}

fn button_title(action: ReplayAction) -> &'static str {
    match action {
        ReplayAction::Start => "Back to the start (Home)",
        ReplayAction::StepBack => "One tick back (←)",
        ReplayAction::Play => "Play or pause (Space)",
        ReplayAction::Step => "One tick on (→)",
    }
}

fn speed_label(speed: f64) -> String {
    if speed == 0.25 {
        "¼×".to_owned()
    } else if speed == 0.5 {
        "½×".to_owned()
    } else {
        format!("{}×", speed_name(speed))
    }
}
