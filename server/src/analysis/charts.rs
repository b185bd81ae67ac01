//! The results page's plots as SVG (a box plot per group, and for numeric parameters a
//! scatter with the trend lines), on the frame and axes of `crate::svg`. Drawn from
//! tallies, so a million trials cost no more than a thousand: a scatter with many distinct
//! points becomes a density grid.

use std::fmt::Write;

use maud::{html, Markup};
use swarm_core::game::{GameDefinition, Measure, ParameterDomain, ParameterValue};

use super::levels::Levels;
use super::report::ResultsReport;
use crate::svg::{px, Axis, Fixed, Frame, Layout};
use crate::trials::filters::ResultsFilter;
use crate::trials::own::OwnResult;

const LAYOUT: Layout = Layout {
    width: 640.0,
    height: 340.0,
    left: 60.0,
    right: 16.0,
    top: 16.0,
    bottom: 56.0,
};
/// Above this many distinct (x, time) points the scatter is drawn as a density grid.
const MAX_DOTS: usize = 3000;
const GRID_COLUMNS: usize = 100;
const GRID_ROWS: usize = 50;

/// The plots of `game`'s `report` for `filter`, the asking player's results `own` marked:
/// the box plot, and for a numeric parameter the scatter.
pub fn plots(game: &GameDefinition, filter: &ResultsFilter, report: &ResultsReport, own: &[OwnResult]) -> Markup {
    let own_values: Vec<(ParameterValue, f64)> = own
        .iter()
        .map(|w| (w.parameter.clone(), game.measure.value_of(w.result)))
        .collect();
    let levels = Levels::of(game, filter.bins.as_deref());
    let own_levels: Vec<(usize, f64)> = own_values
        .iter()
        .filter_map(|(v, s)| Some((levels.index_of(v)?, *s)))
        .collect();
    let scatter = match game.domain {
        ParameterDomain::Integer { min, max, .. } => {
            let own_xy: Vec<(f64, f64)> = own_values
                .iter()
                .filter_map(|(v, s)| match v {
                    ParameterValue::Integer(x) => Some((f64::from(*x), *s)),
                    ParameterValue::Choice(_) => None,
                })
                .collect();
            Some(scatter(report, (f64::from(min), f64::from(max)), &own_xy))
        }
        ParameterDomain::Choice(_) => None,
    };
    html! { (box_plot(report, &own_levels)) @if let Some(scatter) = scatter { (scatter) } }
}

/// The result axis: a time from 0 to past the slowest any group shows (its max); a share
/// from 0 to 100 %.
fn result_axis(report: &ResultsReport) -> Axis {
    let top = match report.measure {
        Measure::CompletionTime => report
            .levels
            .iter()
            .flat_map(|l| [l.max, l.planner.as_ref().and_then(|p| p.median)])
            .flatten()
            .fold(1.0, f64::max),
        Measure::PercentSaved => 100.0,
    };
    Axis::nice(0.0, top, 6.0)
}

/// The result axis' title: "completion time (s)".
fn result_title(report: &ResultsReport) -> String {
    report.measure.label().to_lowercase()
}

fn frame(title: &str, description: &str, body: Markup) -> Markup {
    let frame = Frame {
        class: Some("results-plot"),
        title,
        description: Some(description),
        standalone: false,
    };
    LAYOUT.frame(&frame, body)
}

/// Box plots: quartile box, median line, whiskers to the extremes (within the cutoff),
/// the mean as a diamond with its 95 % interval, and the asking player's trials as dots.
pub fn box_plot(report: &ResultsReport, own: &[(usize, f64)]) -> Markup {
    let axis = result_axis(report);
    let y = |s: f64| LAYOUT.y(&axis, s);
    let column = LAYOUT.area_width() / report.levels.len().max(1) as f64;
    let half = (column * 0.3).min(40.0);
    let body = html! {
        (LAYOUT.y_axis(&axis, &result_title(report)))
        @for (i, level) in report.levels.iter().enumerate() {
            @let cx = LAYOUT.left + column * (i as f64 + 0.5);
            (LAYOUT.x_label(cx, &level.label))
            (LAYOUT.x_note(cx, &format!("n={}", level.n)))
            @if let (Some(q1), Some(median), Some(q3), Some(min), Some(max)) =
                (level.q1, level.median, level.q3, level.min, level.max) {
                g class="box" {
                    line class="whisker" x1=(px(cx)) x2=(px(cx)) y1=(px(y(min))) y2=(px(y(max))) {}
                    rect x=(px(cx - half)) y=(px(y(q3))) width=(px(2.0 * half)) height=(px((y(q1) - y(q3)).max(1.0))) {}
                    line class="median" x1=(px(cx - half)) x2=(px(cx + half)) y1=(px(y(median))) y2=(px(y(median))) {}
                }
                @if let Some(mean) = level.mean {
                    @let x = cx + half + 8.0;
                    @if let Some([lo, hi]) = level.ci95 {
                        line class="ci" x1=(px(x)) x2=(px(x)) y1=(px(y(lo.max(0.0)))) y2=(px(y(hi))) {}
                    }
                    path class="mean" d={ "M" (px(x)) " " (px(y(mean) - 5.0)) " l5 5 l-5 5 l-5 -5 z" } {
                        title { "mean " (Fixed(mean, 1)) " " (report.measure.unit()) }
                    }
                }
            }
        }
        @for (i, level) in report.levels.iter().enumerate() {
            @if let Some(median) = level.planner.as_ref().and_then(|p| p.median) {
                @let cx = LAYOUT.left + column * (i as f64 + 0.5);
                (planner_mark(cx - half - 4.0, cx + half + 4.0, y(median), median))
            }
        }
        @for (i, (level, secs)) in own.iter().enumerate() {
            @let x = LAYOUT.left + column * (*level as f64 + 0.5) - half - 8.0 - (i % 3) as f64 * 3.0;
            circle class="mine" cx=(px(x)) cy=(px(y(*secs))) r="4" {
                title { "your trial: " (Fixed(*secs, 1)) " " (report.measure.unit()) }
            }
        }
    };
    let planner = if report.reference.is_some() {
        " The planner's median best time (the best found by a search with full knowledge of the simulation, not the optimum) as a dashed green bar."
    } else {
        ""
    };
    frame(
        &format!("{} by {}", report.measure.noun(), report.parameter_label.to_lowercase()),
        &format!("Box plot per group: box from the first to the third quartile, line at the median, whiskers to the lowest and highest result (of trials within the cutoff, for a time), diamond at the mean with its 95% confidence interval; your own trials as orange dots.{planner}"),
        body,
    )
}

/// The planner's median best time at a group or level: a dashed green bar from `x1` to
/// `x2` (coloured here, not in the stylesheet, so it reads the same in a saved SVG).
fn planner_mark(x1: f64, x2: f64, y: f64, seconds: f64) -> Markup {
    html! {
        line class="planner" x1=(px(x1)) x2=(px(x2)) y1=(px(y)) y2=(px(y))
            stroke="#2e7d32" stroke-width="3" stroke-dasharray="6 3" {
            title { "the planner's median best time: " (Fixed(seconds, 1)) " s" }
        }
    }
}

/// Scatter of the result against a numeric parameter, with the linear and quadratic
/// least-squares fits; your trials in orange.
pub fn scatter(report: &ResultsReport, x_range: (f64, f64), own: &[(f64, f64)]) -> Markup {
    let axis = result_axis(report);
    let x_axis = Axis::nice(x_range.0, x_range.1, 6.0);
    let x = |v: f64| LAYOUT.x(&x_axis, v);
    let y = |s: f64| LAYOUT.y(&axis, s);
    let label = report.parameter_label.to_lowercase();
    let body = html! {
        (LAYOUT.y_axis(&axis, &result_title(report)))
        @for t in x_axis.ticks() {
            (LAYOUT.x_label(x(t), &x_axis.label(t)))
        }
        (LAYOUT.x_title(&label))
        @if report.points.len() <= MAX_DOTS {
            @for (v, secs, n) in &report.points {
                circle class="trial" cx=(px(x(*v))) cy=(px(y(*secs))) r="2.5" fill-opacity=(Fixed((0.35 * *n as f64).min(1.0), 2)) {}
            }
        } @else {
            (density_grid(report, &x_axis, &axis))
        }
        @if let Some(trend) = &report.trend {
            @for (fit, class) in [(&trend.linear, "fit linear"), (&trend.quadratic, "fit quadratic")] {
                @if let Some(fit) = fit {
                    path class=(class) d=(trend_line(&fit.coefficients, &x_axis, &axis, x_range)) {}
                }
            }
        }
        @for p in report.levels.iter().filter_map(|l| l.planner.as_ref()) {
            @if let (Some(median), [level]) = (p.median, p.levels.as_slice()) {
                @if let Ok(v) = level.parse::<f64>() {
                    (planner_mark(x(v) - 8.0, x(v) + 8.0, y(median), median))
                }
            }
        }
        @for (v, secs) in own {
            circle class="mine" cx=(px(x(*v))) cy=(px(y(*secs))) r="4" {
                title { "your trial: " (Fixed(*secs, 1)) " " (report.measure.unit()) }
            }
        }
    };
    frame(
        &format!("{} against {label}", report.measure.noun()),
        "Each trial analysed (darker where many coincide), the linear trend as a solid line and the quadratic as a dashed line; your own trials in orange.",
        body,
    )
}

fn density_grid(report: &ResultsReport, x_axis: &Axis, axis: &Axis) -> Markup {
    let mut grid = vec![0u64; GRID_COLUMNS * GRID_ROWS];
    for (x, secs, n) in &report.points {
        let c = ((x_axis.frac(*x) * GRID_COLUMNS as f64) as usize).min(GRID_COLUMNS - 1);
        let r = ((axis.frac(*secs) * GRID_ROWS as f64) as usize).min(GRID_ROWS - 1);
        grid[r * GRID_COLUMNS + c] += n;
    }
    let most = grid.iter().copied().max().unwrap_or(1).max(1) as f64;
    let (w, h) = (
        LAYOUT.area_width() / GRID_COLUMNS as f64,
        LAYOUT.area_height() / GRID_ROWS as f64,
    );
    html! {
        @for (i, n) in grid.iter().enumerate().filter(|(_, n)| **n > 0) {
            @let (c, r) = (i % GRID_COLUMNS, i / GRID_COLUMNS);
            rect class="density" x=(px(LAYOUT.left + c as f64 * w)) y=(px(LAYOUT.area_bottom() - (r + 1) as f64 * h))
                width=(Fixed(w, 2)) height=(Fixed(h, 2)) fill-opacity=(Fixed(0.15 + 0.85 * ((*n as f64).ln_1p() / most.ln_1p()), 2)) {}
        }
    }
}

/// A fitted polynomial (constant term first) as a path's data over the x range.
fn trend_line(coefficients: &[f64], x_axis: &Axis, axis: &Axis, range: (f64, f64)) -> String {
    let mut d = String::new();
    for i in 0..=60 {
        let x = range.0 + (range.1 - range.0) * f64::from(i) / 60.0;
        let y = coefficients
            .iter()
            .rev()
            .fold(0.0, |acc, c| acc * x + c)
            .clamp(axis.lo, axis.hi);
        let _ = write!(
            d,
            "{}{:.1} {:.1} ",
            if i == 0 { "M" } else { "L" },
            LAYOUT.x(x_axis, x),
            LAYOUT.y(axis, y)
        );
    }
    d.truncate(d.trim_end().len());
    d
}
