//! A results page's numbers: the per-level table of results (completion times, or shares
//! saved), and whether the
//! parameter changes them (the ANOVA table, Welch's ANOVA, Kruskal–Wallis, the trend).

use maud::{html, Markup};

use super::column_heads;
use super::numbers::{fmt_num, fmt_opt, fmt_p, fmt_percent, fmt_result};
use crate::analysis::report::{FitReport, ResultsReport};

pub fn levels_table(report: &ResultsReport) -> Markup {
    let label = report.parameter_label.to_lowercase();
    // The planner's reference is not a column here (the table would overflow the page's
    // column): the note under it gives it per level, and the plots draw it.
    let heads = [
        report.parameter_label,
        "n",
        "excluded by the cutoff",
        "mean",
        "SD",
        "median",
        "95% CI of the mean",
    ];
    html! {
        div class="table-scroll" {
            table class="levels" {
                caption {
                    @if report.measure.is_time() {
                        (report.measure.label()) " of won trials within the cutoff, per " (label)
                    } @else {
                        (report.measure.label()) " of the trials that ran to their end, per " (label)
                    }
                }
                thead { (column_heads(&heads)) }
                tbody {
                    @for l in &report.levels {
                        tr {
                            th scope="row" { (l.label) }
                            td class="num" { (l.n) }
                            td class="num" {
                                (l.excluded)
                                @if let Some(share) = l.excluded_share { " (" (fmt_percent(share)) ")" }
                            }
                            td class="num" { (fmt_result(l.mean)) }
                            td class="num" { (fmt_result(l.sd)) }
                            td class="num" { (fmt_result(l.median)) }
                            td class="num" {
                                @match l.ci95 {
                                    Some([lo, hi]) => { (format!("{lo:.1} – {hi:.1}")) }
                                    None => { "–" }
                                }
                            }
                        }
                    }
                }
            }
        }
        (cutoff_warning(report))
        (super::reference::reference_note(report))
    }
}

/// What the cutoff does to the groups, when it cuts them much or unevenly.
fn cutoff_warning(report: &ResultsReport) -> Markup {
    let c = &report.cutoff_check;
    let share_of = |label: &str| {
        report
            .levels
            .iter()
            .find(|l| l.label == label)
            .and_then(|l| l.excluded_share)
            .map(fmt_percent)
            .unwrap_or_default()
    };
    let judged = report.levels.iter().filter(|l| l.n + l.excluded >= c.min_wins).count();
    let spread = match (c.spread_points, &c.least_cut, &c.most_cut) {
        (Some(points), Some(least), Some(most)) if points > c.spread_points_limit => Some((points, least, most)),
        _ => None,
    };
    html! {
        @if c.warning {
            p class="cutoff-warning" {
                strong { "Mind the cutoff." }
                @if !c.large.is_empty() {
                    " The cutoff of " (report.filter.cutoff_seconds) " s excludes more than "
                    (fmt_percent(c.large_share)) " of the wins in "
                    @if c.large.len() == judged && judged > 1 { "every group" } @else { (c.large.join(", ")) }
                    "."
                }
                @if let Some((points, least, most)) = spread {
                    " The share it excludes differs by " (format!("{points:.1}")) " percentage points between "
                    (least) " (" (share_of(least)) ") and " (most) " (" (share_of(most)) "), more than "
                    (c.spread_points_limit) "."
                }
                " The statistics above describe the faster players of those groups only: compare them with care, \
                 or try a higher cutoff. (Groups with at least " (c.min_wins) " wins are judged.)"
            }
        }
    }
}

pub fn tests_section(report: &ResultsReport) -> Markup {
    html! {
        h2 { "Does the parameter change " (report.measure.noun().to_lowercase()) "?" }
        @match &report.anova {
            // Constant groups that differ: F = ∞ and p = 0 in the table's arithmetic, but no
            // F test without error variance; said like Welch's row says it.
            Some(a) if a.within.ss == 0.0 => {
                p class="no-test" {
                    "The ANOVA cannot be computed: the times do not vary within any group, so there is \
                     no variance within groups to test the differences between them against."
                }
            }
            Some(a) => {
                div class="table-scroll" {
                    table class="anova" {
                        caption { "One-way ANOVA" }
                        thead { (column_heads(&["Source", "Sum of squares", "df", "Mean square", "F", "p"])) }
                        tbody {
                            tr {
                                th scope="row" { "Between groups" }
                                td class="num" { (fmt_num(a.between.ss)) }
                                td class="num" { (a.between.df) }
                                td class="num" { (fmt_opt(a.between.ms)) }
                                td class="num" { (fmt_num(a.f)) }
                                td class="num p-value" {
                                    // Two unbreakable parts, so a phone may put the exact
                                    // value under "< 0.0001" but never splits either.
                                    @for part in fmt_p(a.p).trim_start_matches("= ").splitn(2, " (").enumerate() {
                                        @if part.0 == 0 { span class="nowrap" { (part.1) } } @else { " " span class="nowrap" { "(" (part.1) } }
                                    }
                                }
                            }
                            tr {
                                th scope="row" { "Within groups" }
                                td class="num" { (fmt_num(a.within.ss)) }
                                td class="num" { (a.within.df) }
                                td class="num" { (fmt_opt(a.within.ms)) }
                                td {}
                                td {}
                            }
                            tr {
                                th scope="row" { "Total" }
                                td class="num" { (fmt_num(a.total.ss)) }
                                td class="num" { (a.total.df) }
                                td {}
                                td {}
                                td {}
                            }
                        }
                    }
                }
                p class="effect" { "Effect size: η² = " (fmt_num(a.eta_squared)) }
            }
            None => {
                p class="no-test" {
                    "Not enough trials for an ANOVA: it needs won trials in at least two groups and more trials than groups."
                }
            }
        }
        ul class="checks" {
            @match &report.welch {
                Some(w) => {
                    li {
                        "Welch's ANOVA (does not assume equal variances): F(" (fmt_num(w.df1)) ", " (fmt_num(w.df2))
                        ") = " (fmt_num(w.f)) ", p " (fmt_p(w.p)) " (" (w.groups_used) " groups with n ≥ 2 and some spread)"
                    }
                }
                None => { li { "Welch's ANOVA: needs two groups with at least two different times each." } }
            }
            @match &report.kruskal_wallis {
                Some(k) => {
                    li {
                        "Kruskal–Wallis (does not assume normality; ties corrected): H = " (fmt_num(k.h))
                        ", df = " (k.df) ", p " (fmt_p(k.p))
                    }
                }
                None => { li { "Kruskal–Wallis: needs won trials in at least two groups." } }
            }
        }
        @if let Some(trend) = &report.trend {
            p class="trend" {
                "Least-squares trend, with x the " (report.parameter_label.to_lowercase()) ": linear "
                (describe(&trend.linear, &["x"])) "; quadratic " (describe(&trend.quadratic, &["x", "x²"])) "."
            }
        }
    }
}

/// A fitted polynomial as an equation ("time = 12.000 + 0.300·x (R² = 0.120)").
fn describe(fit: &Option<FitReport>, terms: &[&str]) -> String {
    let Some(f) = fit else {
        return "not enough distinct values".into();
    };
    let mut eq = String::new();
    for (i, c) in f.coefficients.iter().enumerate() {
        if i == 0 {
            eq.push_str(&fmt_num(*c));
        } else {
            let sign = if *c < 0.0 { "−" } else { "+" };
            eq.push_str(&format!(" {sign} {}·{}", fmt_num(c.abs()), terms[i - 1]));
        }
    }
    format!("time = {eq} (R² = {})", fmt_num(f.r_squared))
}
