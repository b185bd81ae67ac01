//! A results page's account of every trial people started here: per group, how each one
//! ended, and whether finishing depends on the group (Pearson's chi-square test). Shown
//! after the completion times, which describe only the trials that were won.

use maud::{html, Markup};

use super::column_heads;
use super::numbers::{fmt_num, fmt_p};
use crate::analysis::attrition::{AttritionReport, AttritionRow, Finishing, FinishingTest, SIGNIFICANCE};
use crate::analysis::report::ResultsReport;

pub fn attrition_section(report: &ResultsReport) -> Markup {
    let label = report.parameter_label.to_lowercase();
    html! {
        h2 { "Did players finish at every level alike?" }
        @match &report.attrition {
            Some(a) if a.total.assigned == 0 => {
                p class="no-test" {
                    "No trial of these has been started here by a person yet (imported trials have no record of \
                     their starts)."
                }
            }
            Some(a) => {
                (table(report.parameter_label, &label, a))
                (finishing(a))
            }
            None => {
                p class="no-test" {
                    "Imported trials and the automatic controller's runs have no record of their starts: \
                     this account covers the trials people started here (source all or live)."
                }
            }
        }
    }
}

fn table(parameter_label: &str, label: &str, a: &AttritionReport) -> Markup {
    // A column of its own only where it has trials: records from before end reasons.
    let unrecorded = a.total.reason_not_recorded > 0;
    let mut heads = vec![parameter_label, "Assigned", "Won", "Time limit", "Idle", "Left"];
    if unrecorded {
        heads.push("Abandoned, reason not recorded");
    }
    heads.extend([
        "Rejected by replay",
        "Awaiting verification",
        "Never reported",
        "Still running",
        "Withdrawn",
    ]);
    html! {
        div class="table-scroll" {
            table class="levels attrition" {
                caption { "Trials started here by people, per " (label) ", by how they ended" }
                thead { (column_heads(&heads)) }
                tbody {
                    @for row in &a.levels { (row_cells(row, unrecorded)) }
                }
                tfoot { (row_cells(&a.total, unrecorded)) }
            }
        }
        p class="attrition-note" {
            "Left: the page was closed or left while the trial ran (the browser's report). Never reported: no \
             record " (a.never_reported_after_minutes) " minutes after the start (a trial lasts at most 15 minutes \
             of play and its idle pause); still running: no record yet, and younger than that. Withdrawn: \
             started by participants who later withdrew and had their data deleted; only the count is kept."
        }
    }
}

fn row_cells(row: &AttritionRow, unrecorded: bool) -> Markup {
    html! {
        tr {
            th scope="row" { (row.label) }
            td class="num" { (row.assigned) }
            td class="num" { (row.won) }
            td class="num" { (row.time_limit) }
            td class="num" { (row.idle) }
            td class="num" { (row.left) }
            @if unrecorded { td class="num" { (row.reason_not_recorded) } }
            td class="num" { (row.rejected) }
            td class="num" { (row.pending) }
            td class="num" { (row.never_reported) }
            td class="num" { (row.running) }
            td class="num" { (row.withdrawn) }
        }
    }
}

/// The test of finishing (won) against not finishing, and what it says.
fn finishing(a: &AttritionReport) -> Markup {
    html! {
        p class="finishing-test" {
            "Finished (won) against not finished (abandoned at the time limit, idle or by leaving, or never \
             reported), per group; trials awaiting verification, still running, rejected by replay or withdrawn \
             are left out: "
            @match &a.finishing_test {
                Some(t) => { (figures(t)) }
                None => { "not enough trials for a test." }
            }
        }
        p class="finishing" {
            @match (a.finishing, &a.finishing_test) {
                (Finishing::Depends, _) => {
                    strong { "Finishing depends on the level:" }
                    " players gave up on some levels more often than others, so the completion times above \
                     compare different kinds of players."
                }
                (Finishing::NoDependenceFound, _) => {
                    "No dependence of finishing on the level was found (p ≥ " (SIGNIFICANCE) ")."
                }
                (Finishing::ExpectedCountsTooSmall, Some(t)) => {
                    "Expected counts are too small for the test: " (t.cells_below_five) " of " (t.cells)
                    " cells expect fewer than 5 trials (the smallest " (fmt_num(t.min_expected)) "), and Cochran's \
                     rule allows none below 1 and at most 20 % below 5. The p-value is only indicative: no \
                     conclusion is drawn from it."
                }
                _ => {
                    "The test needs trials that finished and trials that did not, in at least two groups."
                }
            }
        }
    }
}

fn figures(t: &FinishingTest) -> Markup {
    html! {
        "Pearson's χ² = " (fmt_num(t.statistic)) ", df = " (t.df) ", p " (fmt_p(t.p))
        ", Cramér's V = " (fmt_num(t.cramers_v)) " (N = " (t.n) " trials in " (t.groups_used) " groups)."
    }
}
