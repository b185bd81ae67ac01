//! The lab's plots, on the frame and axes of `crate::svg`, from each configuration's first
//! seed: the mean's normalised step responses per gain, σx² against time per W, and the
//! hybrid's x mean and variances against time with its thresholds and variance-mode spans.

use maud::{html, Markup};
use swarm_core::lab::{LabSample, Law};

use super::plan::{Kind, Plan, Run};
use super::report::spans;
use crate::svg::{px, Axis, Frame, Layout};

const COLOURS: [&str; 10] = [
    "#1f5fa8", "#c85a00", "#2a8a3a", "#b0302a", "#6b4fa0", "#8a5a2b", "#c04f96", "#555555", "#8a8a10", "#1796a8",
];

/// A polyline of `points` (x, y in data units) on `axes`, at most about 1500 vertices.
fn line(layout: &Layout, axes: (&Axis, &Axis), points: &[(f64, f64)], colour: &str, dash: Option<&str>) -> Markup {
    let stride = points.len().div_ceil(1500).max(1);
    let mut d = String::new();
    for (i, (x, y)) in points.iter().step_by(stride).enumerate() {
        let (x, y) = (layout.x(axes.0, *x), layout.y(axes.1, y.clamp(axes.1.lo, axes.1.hi)));
        d.push_str(&format!("{}{:.1} {:.1}", if i == 0 { "M" } else { " L" }, x, y));
    }
    html! { path d=(d) fill="none" stroke=(colour) stroke-width="1.5" stroke-dasharray=[dash] {} }
}

fn x_axis(layout: &Layout, axis: &Axis, title: &str) -> Markup {
    html! {
        @for t in axis.ticks() { (layout.x_label(layout.x(axis, t), &axis.label(t))) }
        (layout.x_title(title))
    }
}

fn legend(layout: &Layout, y: f64, entries: &[(String, &str)]) -> Markup {
    let width = layout.area_width() / entries.len().max(1) as f64;
    html! {
        g font-size="11" {
            @for (i, (label, colour)) in entries.iter().enumerate() {
                @let x = layout.left + width * i as f64;
                line x1=(px(x)) x2=(px(x + 14.0)) y1=(px(y - 4.0)) y2=(px(y - 4.0)) stroke=(*colour) stroke-width="2" {}
                text x=(px(x + 18.0)) y=(px(y)) { (label) }
            }
        }
    }
}

fn document(layout: &Layout, title: &str, body: Markup) -> String {
    let frame = Frame {
        class: None,
        title,
        description: None,
        standalone: true,
    };
    let body = html! {
        rect width="100%" height="100%" fill="#fff" {}
        text x=(layout.left) y="18" font-size="14" font-weight="bold" { (title) }
        (body)
    };
    format!("{}\n", layout.frame(&frame, body).into_string())
}

pub fn plot(plan: &Plan, runs: &[&[Run]]) -> String {
    match plan.kind {
        Kind::Mean => mean(plan, runs),
        Kind::Variance => variance(plan, runs),
        Kind::Hybrid => hybrid(plan, &runs[0][0].samples),
    }
}

const SINGLE: Layout = Layout {
    width: 760.0,
    height: 400.0,
    left: 64.0,
    right: 16.0,
    top: 52.0,
    bottom: 48.0,
};

fn mean(plan: &Plan, runs: &[&[Run]]) -> String {
    let h = plan.configs[0].setup.half_period;
    let shown = h.min(300);
    let xa = Axis::nice(0.0, f64::from(shown), 8.0);
    let ya = Axis::nice(0.0, 1.7, 8.0);
    let mut lines = Vec::new();
    let mut entries = Vec::new();
    for (i, (config, runs)) in plan.configs.iter().zip(runs).enumerate() {
        let Law::Mean { goals, .. } = config.setup.law else {
            continue;
        };
        let rows: Vec<&LabSample> = runs[0].samples.iter().skip(h as usize).take(shown as usize).collect();
        let (from, to) = (f64::from(goals[0].x), f64::from(goals[1].x));
        let points: Vec<(f64, f64)> = rows
            .iter()
            .enumerate()
            .map(|(k, s)| (k as f64, (f64::from(s.mean.x) - from) / (to - from)))
            .collect();
        let colour = COLOURS[i % COLOURS.len()];
        lines.push(line(&SINGLE, (&xa, &ya), &points, colour, None));
        entries.push((format!("{}/{}", config.key[0], config.key[1]), colour));
    }
    let band = |v: f64| line(&SINGLE, (&xa, &ya), &[(xa.lo, v), (xa.hi, v)], "#999", Some("4 3"));
    let body = html! {
        (legend(&SINGLE, 36.0, &entries))
        (SINGLE.y_axis(&ya, "x̄ step, normalised (0 → 1)"))
        (band(0.98)) (band(1.02)) (band(0.1)) (band(0.9))
        @for l in &lines { (l) }
        (x_axis(&SINGLE, &xa, "ticks after the goal switch (60 = 1 s); seed 1, first complete step, Kp/Kd"))
    };
    document(&SINGLE, "Mean PD: step response of x̄ per gain", body)
}

fn variance(plan: &Plan, runs: &[&[Run]]) -> String {
    let ticks = plan.configs[0].setup.ticks;
    let xa = Axis::nice(0.0, f64::from(ticks), 8.0);
    let top = runs
        .iter()
        .flat_map(|r| r[0].samples.iter().map(|s| f64::from(s.var_x)))
        .fold(2.0, f64::max);
    let ya = Axis::nice(0.0, top, 6.0);
    let mut entries = vec![("σ²ref".to_owned(), "#000")];
    let mut lines = Vec::new();
    for (i, (config, runs)) in plan.configs.iter().zip(runs).enumerate() {
        let s = &runs[0].samples;
        if i == 0 {
            let reference: Vec<(f64, f64)> = s
                .iter()
                .map(|s| (f64::from(s.tick), f64::from(s.reference.unwrap_or(0.0))))
                .collect();
            lines.push(line(&SINGLE, (&xa, &ya), &reference, "#000", Some("5 3")));
        }
        let colour = COLOURS[i % COLOURS.len()];
        let points: Vec<(f64, f64)> = s.iter().map(|s| (f64::from(s.tick), f64::from(s.var_x))).collect();
        lines.push(line(&SINGLE, (&xa, &ya), &points, colour, None));
        entries.push((format!("W = {}", config.key[0]), colour));
    }
    let body = html! {
        (legend(&SINGLE, 36.0, &entries))
        (SINGLE.y_axis(&ya, "σx² (m²)"))
        @for l in &lines { (l) }
        (x_axis(&SINGLE, &xa, "tick (60 = 1 s); seed 1 of each W"))
    };
    document(&SINGLE, "Variance law as coded: σx² per noise W", body)
}

const TOP: Layout = Layout {
    width: 760.0,
    height: 620.0,
    left: 64.0,
    right: 16.0,
    top: 52.0,
    bottom: 340.0,
};
const BOTTOM: Layout = Layout {
    top: 330.0,
    bottom: 48.0,
    ..TOP
};

fn hybrid(plan: &Plan, s: &[LabSample]) -> String {
    let ticks = plan.configs[0].setup.ticks;
    let xa = Axis::nice(0.0, f64::from(ticks), 8.0);
    let pa = Axis::nice(0.0, 15.0, 6.0);
    let band = s[0].band.expect("a hybrid sample carries its band");
    let top = s
        .iter()
        .map(|s| f64::from(s.var_x.max(s.var_y)))
        .fold(f64::from(band.max) * 1.2, f64::max);
    let va = Axis::nice(0.0, top, 6.0);
    let series = |f: &dyn Fn(&LabSample) -> f32| -> Vec<(f64, f64)> {
        s.iter().map(|s| (f64::from(s.tick), f64::from(f(s)))).collect()
    };
    let shade = |layout: &Layout, a: &Axis, spans: Vec<(u32, u32)>, colour: &str| {
        html! {
            @for (a0, b0) in spans {
                @let (x0, x1) = (layout.x(&xa, f64::from(a0)), layout.x(&xa, f64::from(b0)));
                rect x=(px(x0)) y=(px(layout.y(a, a.hi))) width=(px((x1 - x0).max(1.0))) height=(px(layout.area_height()))
                    fill=(colour) fill-opacity="0.12" {}
            }
        }
    };
    let threshold = |v: f32| {
        line(
            &BOTTOM,
            (&xa, &va),
            &[(xa.lo, f64::from(v)), (xa.hi, f64::from(v))],
            "#b0302a",
            Some("5 3"),
        )
    };
    let body = html! {
        (legend(&TOP, 36.0, &[("x̄".into(), COLOURS[0]), ("target x".into(), "#000"), ("active goal x".into(), COLOURS[1]), ("σx²".into(), COLOURS[2]), ("σy²".into(), COLOURS[4])]))
        (shade(&TOP, &pa, spans(s, |s| s.flags.x), "#c85a00"))
        (TOP.y_axis(&pa, "x (m)"))
        (line(&TOP, (&xa, &pa), &series(&|s| s.target.x), "#000", Some("5 3")))
        (line(&TOP, (&xa, &pa), &series(&|s| s.goal.x), COLOURS[1], None))
        (line(&TOP, (&xa, &pa), &series(&|s| s.mean.x), COLOURS[0], None))
        (shade(&BOTTOM, &va, spans(s, |s| s.flags.y), "#6b4fa0"))
        (BOTTOM.y_axis(&va, "σ² (m²)"))
        (threshold(band.max)) (threshold(band.min))
        (line(&BOTTOM, (&xa, &va), &series(&|s| s.var_y), COLOURS[4], None))
        (line(&BOTTOM, (&xa, &va), &series(&|s| s.var_x), COLOURS[2], None))
        (x_axis(&BOTTOM, &xa, "tick (60 = 1 s); seed 1; shaded: x (top) and y (bottom) in variance mode; red: σ²max, σ²min"))
    };
    let title = format!("Hybrid ({}): x mean and variances", plan.configs[0].key[0]);
    document(&TOP, &title, body)
}
