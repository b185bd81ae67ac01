//! The research side's pages: `/results` and the data dictionary (`index`), and
//! `/results/<game>`: its filter form, the counts, the per-level table, replays of a few of
//! each level's games, the plots, the tests, every started trial and how it ended, and the
//! downloads of the trials counted.

mod attrition;
mod exemplars;
mod filter;
mod index;
pub(crate) mod numbers;
mod reference;
mod statistics;

use maud::{html, Markup};
use swarm_core::game::GameDefinition;
use swarm_core::games;

use crate::analysis::charts;
use crate::analysis::report::ResultsReport;
use crate::trials::filters::{Counted, ResultsFilter, SourceFilter};
use crate::trials::own::OwnResult;

pub use index::{columns_page, index_page, IndexRow};

/// `/results/<game>` for `filter`: `report`'s numbers, `own` (the asking player's wins)
/// marked on the plots; `drivable`: the automatic controller can play the game.
pub fn game_page(
    game: &GameDefinition,
    filter: &ResultsFilter,
    report: &ResultsReport,
    own: &[OwnResult],
    drivable: bool,
) -> Markup {
    let c = &report.counts;
    let q = filter.query_string();
    let name = game.name;
    super::layout::page(
        &format!("Results: {}", game.title),
        html! {
            h1 { "Results: " (game.title) }
            p class="results-nav" { a href="/results" { "All experiments" } " · " (play_links(game, drivable)) }
            (filter::filter_form(game, filter))
            p class="counts" {
                @if game.measure.is_time() {
                    "Trials: " strong { (c.completed) } " completed (" (c.analysed) " analysed, "
                    strong { (c.excluded) } " excluded as slower than " (filter.cutoff_seconds) " s), "
                } @else {
                    "Trials: " strong { (c.analysed) } " ran to their end (all analysed), "
                }
                (c.abandoned) " abandoned; " (origins_sentence(filter.origin, c.live, c.imported, c.ai)) "."
                (unverified_sentence(c.pending, c.rejected))
                (counted_sentence(filter.counted))
            }
            (statistics::levels_table(report))
            (exemplars::exemplars_section(report))
            div class="plots" { (charts::plots(game, filter, report, own)) }
            (statistics::tests_section(report))
            (attrition::attrition_section(report))
            p class="downloads" {
                "These trials: "
                a href={ "/results/" (name) "/trials.csv?" (q) } { "CSV" } " · "
                a href={ "/results/" (name) "/trials.jsonl?" (q) } { "JSON Lines" } " · with input logs: "
                a href={ "/results/" (name) "/trials.csv?" (q) "&input_logs=true" } { "CSV" } " · "
                a href={ "/results/" (name) "/trials.jsonl?" (q) "&input_logs=true" } { "JSON Lines" } " · "
                a href={ "/results/" (name) "/dataset.zip?" (q) } { "Psych-DS dataset (zip)" } " · "
                a href={ "/api/results/" (name) "?" (q) } { "these numbers as JSON" } " · "
                a href="/results/columns" { "data dictionary" }
            }
        },
    )
}

/// Which of a participant's trials the numbers count.
fn counted_sentence(counted: Counted) -> &'static str {
    match counted {
        Counted::FirstPerParticipant => {
            " Each participant counts once per level: their first verified trial there \
             (the downloads hold every trial, with its order per participant)."
        }
        Counted::All => " Every verified trial counts, several of one participant's where they played a level again.",
    }
}

/// A table's header row: a column head per name.
fn column_heads(names: &[&str]) -> Markup {
    html! { tr { @for name in names { th scope="col" { (name) } } } }
}

/// "Play it" for the experiments, with the AI's page and runs on the mazes it drives; the
/// journal maze is the controller's world, watched only.
fn play_links(game: &GameDefinition, drivable: bool) -> Markup {
    let experiment = games::all().iter().any(|g| g.name == game.name);
    let play = html! { a href={ "/play/" (game.name) } { "Play it" } };
    let watch = html! { a href={ "/watch?world=" (game.name) } { "Watch the AI play it" } };
    html! {
        @match (experiment, drivable) {
            (false, _) => { (watch) }
            (true, false) => { (play) }
            (true, true) => {
                (play) " · " (watch) " · "
                a href={ "/results/" (game.name) "?source=ai" } { "the AI's runs" }
            }
        }
    }
}

/// Where the counted trials came from: people (here and imported) by default, the
/// automatic controller only when asked for.
fn origins_sentence(origin: SourceFilter, live: u64, imported: u64, ai: u64) -> String {
    if origin == SourceFilter::Ai {
        format!("{ai} played by the automatic controller (/watch), not by people")
    } else {
        format!("{live} played here, {imported} imported from the original site (unverified); the automatic controller's trials are shown with source ai")
    }
}

/// The trials not counted for want of a verdict or for failing it; nothing when there are
/// none (the usual case: verification takes well under a second).
fn unverified_sentence(pending: u64, rejected: u64) -> Markup {
    html! {
        @if pending > 0 || rejected > 0 {
            " Not counted: " (pending) " awaiting replay verification, " (rejected) " rejected by it ("
            a href="/results/columns" { "status" }
            "; a download with " code { "status=all" } " lists them)."
        }
    }
}
