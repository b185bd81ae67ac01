//! `/my-data`: what the site stores about the visitor, in plain words, their copy of it
//! and the withdrawal form; and the page a withdrawal answers with, saying what it deleted.

use maud::{html, Markup};

use super::layout::page;
use crate::stored_data::REPLAYS_ARE_PUBLIC;
use crate::withdrawal::stored::StoredData;
use crate::withdrawal::Deleted;
use crate::wording::plural;

pub fn my_data_page(d: &StoredData) -> Markup {
    page(
        "Your data",
        html! {
            h1 { "What this site stores about you" }
            section class="my-data" {
                ul {
                    li {
                        strong { "Your ID: " } code { (d.id) }
                        ". A random ID your browser keeps in a cookie, so your games are told apart from other \
                         people's; it is not your name or anything about you. Downloads publish a pseudonym made \
                         from it, never the ID itself."
                    }
                    li {
                        strong { "First visit: " } (d.created_at) ". "
                        strong { "Consent: " }
                        @match &d.consented_at {
                            Some(at) => { "given " (at) "." }
                            None => { "not given." }
                        }
                    }
                    li {
                        strong { "Recruiter IDs: " }
                        @if d.recruitments.is_empty() {
                            "none (you did not come from a recruiting service's study link)."
                        } @else {
                            @for (i, r) in d.recruitments.iter().enumerate() {
                                @if i > 0 { "; " }
                                (r.service) " participant " code { (r.participant) }
                                @if !r.study.is_empty() { ", study " code { (r.study) } }
                                @if !r.session.is_empty() { ", session " code { (r.session) } }
                                " (seen " (r.first_seen_at) " to " (r.last_seen_at) ")"
                            }
                            "."
                        }
                    }
                    li {
                        strong { "Your browser: " }
                        @if d.user_agents.is_empty() {
                            "nothing stored yet (it is stored with each game you play)."
                        } @else {
                            @for (i, ua) in d.user_agents.iter().enumerate() {
                                @if i > 0 { "; " }
                                code { (ua) }
                            }
                            " (the user-agent string sent with your games)."
                        }
                    }
                }
                h2 { "Your games (" (d.trials.len()) ")" }
                @if d.trials.is_empty() {
                    p { "You have not finished a game here." }
                } @else {
                    p {
                        "With each game we store what you did in it (your inputs, tick by tick), how it ended, and \
                         whether our replay of your inputs confirmed it (the verdict)."
                    }
                    p class="replays" { (REPLAYS_ARE_PUBLIC) }
                    div class="table-scroll" {
                        table class="my-trials" {
                            thead { tr { th { "Game" } th { "Level" } th { "Outcome" } th { "Time (s)" } th { "Played" } th { "Verdict" } } }
                            tbody {
                                @for t in &d.trials {
                                    tr {
                                        td { (t.game) }
                                        td { (t.parameter_text()) }
                                        td { (t.outcome) }
                                        td class="num" { (format!("{:.1}", t.seconds())) }
                                        td { (t.created_at) }
                                        td { (t.status) }
                                    }
                                }
                            }
                        }
                    }
                }
                p { a href="/my-data.json" download { "Download all of it (JSON)" } ", input logs included." }
            }
            section class="withdraw" {
                h2 { "Withdraw and delete my data" }
                p {
                    "You may withdraw from the study at any time. Everything above is deleted: your games, the \
                     levels you were given, your recruiter IDs and your ID. Only how many games were started at each \
                     level on each day is kept, with nothing that links it to you, so that the study's dropout \
                     figures stay honest. Data already published cannot be called back."
                }
                form method="post" action="/my-data/withdraw" class="withdraw-form" {
                    label {
                        input type="checkbox" name="confirm" value="yes" required;
                        " I understand this cannot be undone"
                    }
                    " "
                    button type="submit" { "Withdraw and delete my data" }
                }
            }
        },
    )
}

pub fn withdrawn_page(deleted: &Deleted) -> Markup {
    let t = &deleted.trials;
    page(
        "Withdrawn",
        html! {
            h1 { "Your data is deleted" }
            p class="withdrawn" { "You have withdrawn from the study. We deleted:" }
            ul class="deleted" {
                li { (plural(t.trials, "game you played", "games you played")) }
                @if t.ai_trials > 0 {
                    li { (plural(t.ai_trials, "run of the automatic controller you started", "runs of the automatic controller you started")) }
                }
                li {
                    (plural(t.starts, "game handed out to you", "games handed out to you")) ", and "
                    (plural(t.held_levels, "level held for you", "levels held for you"))
                }
                li { (plural(deleted.recruitments, "recruiter ID", "recruiter IDs")) }
                li { (plural(deleted.participants, "participant ID", "participant IDs")) ", and this browser's cookies" }
            }
            p { "If you play again, you are a new visitor and will be asked for your consent again." }
            p { a href="/" { "Back to the games" } }
        },
    )
}
