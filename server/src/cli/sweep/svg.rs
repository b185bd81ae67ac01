//! The sweep's plot: per group our delivered trials' mean ± SD (blue, with the median as a
//! bar and the quartiles as a box) next to the authors' recorded mean ± SD (orange), as a
//! standalone SVG file on the frame and axes of `crate::svg`, styled by presentation
//! attributes, so it shows the same in the docs as in a browser.

use maud::html;

use super::paper;
use super::plan::Plan;
use super::report::GroupSummary;
use crate::svg::{px, Axis, Frame, Layout};

const LAYOUT: Layout = Layout {
    width: 720.0,
    height: 360.0,
    left: 64.0,
    right: 16.0,
    top: 52.0,
    bottom: 64.0,
};
const OURS: &str = "#1f5fa8";
const THEIRS: &str = "#c85a00";

pub fn plot(plan: &Plan, summaries: &[GroupSummary]) -> String {
    let shown = &plan.shown;
    let recorded: Vec<Option<paper::Recorded>> = plan.groups.iter().map(|g| paper::recorded(g, shown)).collect();
    let top = summaries
        .iter()
        .filter_map(|s| s.seconds.as_ref().map(|x| (x.mean + x.sd.unwrap_or(0.0)).max(x.q3)))
        .chain(recorded.iter().flatten().map(|r| r.mean + r.sd.unwrap_or(0.0)))
        .fold(1.0, f64::max);
    let axis = Axis::nice(0.0, top, 6.0);
    let y = |v: f64| LAYOUT.y(&axis, v.clamp(axis.lo, axis.hi));
    let labels: Vec<&str> = shown.iter().map(|d| d.label()).collect();
    let title = format!("Completion time by {}", labels.join(" × "));
    let left = LAYOUT.left;
    let column = LAYOUT.area_width() / plan.groups.len().max(1) as f64;
    let body = html! {
        rect width="100%" height="100%" fill="#fff" {}
        text x=(left) y="18" font-size="14" font-weight="bold" { (title) }
        g font-size="11" {
            circle cx=(left + 4.0) cy="32" r="4" fill=(OURS) {}
            text x=(left + 12.0) y="36" { "ours: mean ± SD over delivered, bar = median, box = quartiles" }
            path d={ "M" (left + 384.0) " 28 l4 4 -4 4 -4 -4z" } fill=(THEIRS) {}
            text x=(left + 392.0) y="36" { "the authors' recorded mean ± SD" }
        }
        (LAYOUT.y_axis(&axis, "simulated seconds to deliver"))
        @for (i, ((group, s), r)) in plan.groups.iter().zip(summaries).zip(&recorded).enumerate() {
            @let cx = left + column * (i as f64 + 0.5);
            @let label: Vec<String> = shown.iter().map(|d| group.value(*d)).collect();
            (LAYOUT.x_label(cx, &label.join(", ")))
            (LAYOUT.x_note(cx, &format!("{}/{} delivered", s.delivered, s.trials)))
            @let ours_x = if r.is_some() { cx - 10.0 } else { cx };
            @if let Some(x) = &s.seconds {
                @let sd = x.sd.unwrap_or(0.0);
                rect x=(px(ours_x - 6.0)) y=(px(y(x.q3))) width="12" height=(px((y(x.q1) - y(x.q3)).max(1.0)))
                    fill=(OURS) fill-opacity="0.15" stroke=(OURS) {}
                line x1=(px(ours_x - 6.0)) x2=(px(ours_x + 6.0)) y1=(px(y(x.median))) y2=(px(y(x.median))) stroke=(OURS) stroke-width="2" {}
                line x1=(px(ours_x)) x2=(px(ours_x)) y1=(px(y((x.mean - sd).max(0.0)))) y2=(px(y(x.mean + sd))) stroke=(OURS) {}
                circle cx=(px(ours_x)) cy=(px(y(x.mean))) r="4" fill=(OURS) {}
            }
            @if let Some(r) = r {
                @let tx = cx + 10.0;
                @let sd = r.sd.unwrap_or(0.0);
                line x1=(px(tx)) x2=(px(tx)) y1=(px(y((r.mean - sd).max(0.0)))) y2=(px(y(r.mean + sd))) stroke=(THEIRS) {}
                path d={ "M" (px(tx)) " " (px(y(r.mean) - 5.0)) " l5 5 -5 5 -5 -5z" } fill=(THEIRS) {}
            }
        }
    };
    let frame = Frame {
        class: None,
        title: &title,
        description: None,
        standalone: true,
    };
    format!("{}\n", LAYOUT.frame(&frame, body).into_string())
}
