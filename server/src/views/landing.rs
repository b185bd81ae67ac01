//! The landing page (`/`): what the site is, a card per experiment with its preview, links
//! and the visitor's stars, and the way to the AI.

use maud::{html, Markup};
use swarm_core::game::GameDefinition;

use super::layout::page;
use super::stars;
use crate::trials::own::Wins;

/// The page, with each game's wins by the visitor.
pub fn landing_page(games: &[(&GameDefinition, Wins)]) -> Markup {
    page(
        "Home",
        html! {
            h1 { "Steer a swarm of robots" }
            p {
                "Imagine controlling hundreds of robots at once, with one joystick: every robot receives the \
                 same command and moves the same way, except where walls and other robots stop it. This is "
                em { "global control" }
                ", and it is how swarms of very small robots, steered by magnetic fields \
                 or light, are controlled. SwarmControl turns such tasks into short browser games, and every \
                 game you finish helps measure how well people can do them."
            }
            p {
                "The original SwarmControl.net, run by researchers at the University of Houston from 2013 \
                 to 2018, was one of the first online swarm-control experiments: thousands of visitors played its \
                 games. In its maze task, completion times did not fall as the swarm grew from 1 to 500 \
                 robots (holding the total force constant): they were lowest near 130 robots and rose only \
                 gradually beyond. And people finished faster when they saw only the swarm's mean (or mean and \
                 variance) than when they saw every robot, the lesson behind its automatic controllers. This site is a remake of it."
            }
            h2 { "Experiments" }
            ul class="game-list" {
                @for (game, wins) in games {
                    (card(game, *wins))
                }
            }
            h2 { "Watch the AI play" }
            p {
                "The researchers then built an automatic controller that steers the swarm from its mean and \
                 variance alone. "
                a href="/watch" { "Watch it push the hexagon through the maze" }
                ", with the plan and the statistics it uses drawn on the field, and take over with the arrow keys \
                 whenever you like."
            }
            (super::loaded_experiments())
            (super::layout::client_glue(super::layout::Bundle::Play))
            script type="module" src=(crate::static_names::url("/static/js/previews.js")) {}
        },
    )
}

fn card(game: &GameDefinition, wins: Wins) -> Markup {
    let play = format!("/play/{}", game.name);
    html! {
        li class="game-card" {
            a class="preview-link" href=(play) tabindex="-1" aria-hidden="true" {
                img class="preview-still" src={ "/preview/" (game.name) } alt="" width="180" height="180" decoding="async";
                canvas class="preview" data-preview=(game.name) width="180" height="180" {}
            }
            div class="game-card-text" {
                h3 { a href=(play) { (game.title) } }
                p class="parameter" { "Varies: " (game.parameter_label) }
                p class="game-stars" {
                    (stars::landing_stars(wins.verified, game.landing_stars))
                    (stars::checking(wins.pending))
                }
                p class="game-card-links" {
                    a href={ "/sandbox/" (game.name) } { "Sandbox" }
                    " · "
                    a href={ "/results/" (game.name) } { "Results" }
                }
            }
        }
    }
}
