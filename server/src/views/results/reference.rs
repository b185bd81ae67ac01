//! The planner's reference under the per-level table: what it is (the best found by a
//! search with full knowledge of the simulation, not the optimum), where it came from, and
//! per group how many times the people's median (the controller's, with `source=ai`) is the
//! planner's. Nothing without a reference.

use maud::{html, Markup};

use super::numbers::{fmt_result, fmt_times};
use crate::analysis::report::ResultsReport;

pub fn reference_note(report: &ResultsReport) -> Markup {
    let Some(reference) = &report.reference else {
        return html! {};
    };
    let whose = if report.filter.source == "ai" {
        "the controller's"
    } else {
        "people's"
    };
    let seeds = report
        .levels
        .iter()
        .filter_map(|l| l.planner.as_ref())
        .map(|p| p.seeds)
        .max();
    html! {
        div class="planner-reference" {
            p {
                strong { "The planner's best times" } " (" (reference.what) "): "
                code { "swarmcontrol plan --reference" } ", "
                @if let Some(seeds) = seeds { "up to " (seeds) " seeds per level, " }
                (reference.budget_candidates) " candidates"
                @if let Some(wall) = reference.budget_seconds { " and " (wall) " s of wall clock" }
                " per search"
                @if !reference.variant.is_empty() { ", variant " code { (reference.variant) } }
                " (" (reference.file) ", definition version " code { (reference.definition_version) }
                "). Drawn as a dashed green bar on the plots."
            }
            ul class="planner-ratios" {
                @for l in &report.levels {
                    @if let Some(p) = &l.planner {
                        li {
                            (l.label) ": "
                            @match (p.ratio, p.median) {
                                (Some(ratio), Some(planner)) => {
                                    (whose) " median is " strong { (fmt_times(ratio)) }
                                    " the planner's (" (fmt_result(l.median)) " s against " (fmt_result(Some(planner))) " s)"
                                }
                                (None, Some(planner)) => {
                                    "the planner's " (fmt_result(Some(planner))) " s; no " (whose) " median to compare"
                                }
                                _ => {
                                    "not won by the planner on most of its " (p.seeds) " seeds within its budget (won "
                                    (p.won) "): no ratio"
                                }
                            }
                        }
                    }
                }
            }
        }
    }
}
