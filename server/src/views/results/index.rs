//! `/results`, every experiment with its trial counts, and `/results/columns`, the data
//! dictionary of the downloads.

use maud::{html, Markup};
use swarm_core::game::GameDefinition;

use super::column_heads;
use crate::views::layout::page;

/// One experiment's row: its trials played here and imported from the original site.
pub struct IndexRow {
    pub game: &'static GameDefinition,
    pub live: u64,
    pub imported: u64,
}

pub fn index_page(rows: &[IndexRow]) -> Markup {
    page(
        "Results",
        html! {
            h1 { "Results" }
            p {
                "Each experiment varies one parameter from trial to trial. Its page compares completion \
                 times across the parameter's levels with a one-way ANOVA, Welch's ANOVA and the \
                 Kruskal–Wallis test, and lets you download every trial."
            }
            table class="results-index" {
                thead { (column_heads(&["Experiment", "Varies", "Trials played here", "Imported (2013)"])) }
                tbody {
                    @for r in rows {
                        tr {
                            th scope="row" { a href={ "/results/" (r.game.name) } { (r.game.title) } }
                            td { (r.game.parameter_label) }
                            td class="num" { (r.live) }
                            td class="num" { (r.imported) }
                        }
                    }
                }
            }
            p {
                "Downloads of every trial of every experiment: "
                a href="/results/trials.csv" { "CSV" } ", "
                a href="/results/trials.jsonl" { "JSON Lines" }
                "; what each column means: "
                a href="/results/columns" { "the data dictionary" } "."
            }
        },
    )
}

/// The columns of the downloads, each with its meaning, in order.
pub fn columns_page(columns: &[(&str, &str)]) -> Markup {
    page(
        "Data dictionary",
        html! {
            h1 { "Data dictionary" }
            p {
                "The columns of the trial downloads (CSV with a header row, RFC 4180, UTF-8; JSON Lines with \
                 the same keys), in order."
            }
            table class="columns" {
                tbody {
                    @for (name, meaning) in columns {
                        tr {
                            th scope="row" { code { (name) } }
                            td { (meaning) }
                        }
                    }
                }
            }
            p { a href="/results" { "Back to the results" } }
        },
    )
}
