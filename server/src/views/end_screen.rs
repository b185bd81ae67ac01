//! The end screen after a saved trial (`/trials/{id}/end`), an HTML fragment the client puts
//! under the field: what became of the game, the study's progress for a recruited
//! participant, where the time stands, the plot, the stars and where to go next (its replay
//! among them). Its `data-status` says where the verdict is (the client asks
//! `GET /api/trials/{id}/status`, and fetches the fragment anew once it is in).

use maud::{html, Markup};
use swarm_core::game::{GameDefinition, Measure};
use swarm_core::trial_protocol::paths;
use swarm_core::trial_run::{self, headline::Ending};

use super::{completion, stars};
use crate::end_screen::ranking::Ranking;
use crate::end_screen::EndScreen;
use crate::trials::kinds::Status;
use crate::trials::rows::StoredTrial;

pub fn end_screen(e: &EndScreen) -> Markup {
    let game = e.game;
    html! {
        div class="end-screen-body" data-status=(e.trial.status.as_str()) {
            (headline(game, &e.trial))
            @if let Some((service, progress)) = &e.completion {
                (completion::section(*service, progress))
            }
            @if let Some(ranking) = e.ranking {
                (comparison(game, &e.trial, ranking))
            }
            figure {
                (e.plot)
                figcaption {
                    "Everyone's finished games of " (game.title)
                    @if game.variants.len() > 1 { " (" (e.trial.variant()) ")" }
                    @if let Some(cutoff) = e.cutoff_seconds { " within " (cutoff) " s" }
                    ": "
                    span class="key other" { "played here" } ", "
                    @if e.original_players { span class="key original" { "by the original site's players (2013)" } ", " }
                    span class="key mine" { "yours" }
                    " (hollow while being checked), this one ringed."
                }
            }
            p class="badges" {
                "Your stars for " (game.title) ": "
                (stars::end_of_game_stars(e.wins.verified))
                (stars::checking(e.wins.pending))
            }
            p class="end-actions" {
                // Its sender may watch it whatever its status (the replay page shows a
                // pending or rejected trial to its sender alone).
                a class="button" href=(paths::replay(&e.trial.id)) { "Watch your replay" }
                " "
                a class="button" href={ "/play/" (game.name) } { "Play again" }
                " "
                a class="button" href={ "/play/" (e.next.name) } { "Next experiment: " (e.next.title) }
            }
        }
    }
}

/// What became of the game: its result (its time, or the share saved once the replay has
/// found it) in the page's words (`trial_run::headline`), and where it is in verification.
fn headline(game: &GameDefinition, trial: &StoredTrial) -> Markup {
    if trial.status == Status::Rejected {
        let reason = trial.rejection_reason.as_deref().unwrap_or("no reason was recorded");
        return html! {
            h2 { "This game was not counted" }
            p class="rejected" {
                "The server checks every game before it counts it (it replays it from its inputs, and a game \
                 cannot arrive sooner than it could be played), and this one did not pass: " (reason) ". \
                 It is in no results and earns no star."
            }
        };
    }
    let ending = Ending {
        measure: game.measure,
        outcome: trial.record.outcome,
        end_reason: trial.record.end_reason,
        ticks: trial.record.completion_ticks,
        time_limit: game.max_ticks,
        share_saved: trial.score,
    };
    html! {
        h2 { (trial_run::headline::headline(&ending)) }
        @if trial.status == Status::Pending {
            p class="checking" {
                "Being checked: the server replays every game from its inputs before it counts it \
                 (this takes a moment); a win earns its star once verified."
            }
        }
    }
}

/// "You were faster than X of the Y other finished games at …" (or "saved more robots
/// than"); nothing without others.
fn comparison(game: &GameDefinition, trial: &StoredTrial, r: Ranking) -> Markup {
    let verb = match game.measure {
        Measure::CompletionTime => "You were faster than ",
        Measure::PercentSaved => "You saved more robots than ",
    };
    let games = if r.others == 1 {
        "other finished game"
    } else {
        "other finished games"
    };
    html! {
        @if r.others > 0 {
            p class="ranking" {
                (verb) (r.worse) " of the " (r.others) " " (games) " at "
                (game.parameter_label.to_lowercase()) " " (trial.record.parameter.to_string())
                @if r.imported > 0 {
                    " (" (r.imported) " of them by players of the original site in 2013)"
                }
                "."
            }
        }
    }
}
