//! Scatter plots of completion times as SVG, drawn on the server so every page (the end
//! screen, the results pages) shows the same picture without a plotting library in the
//! browser. x is the game's parameter (a linear axis for counts, one column per name for
//! choices, points spread deterministically within the column), y the completion time.

use swarm_core::game::{GameDefinition, ParameterDomain, ParameterValue};

use crate::html::escape;
use crate::results::ResultPoint;

const WIDTH: f64 = 560.0;
const HEIGHT: f64 = 320.0;
const LEFT: f64 = 56.0;
const RIGHT: f64 = 16.0;
const TOP: f64 = 16.0;
const BOTTOM: f64 = 48.0;

/// A "nice" tick step (1, 2 or 5 × 10^k) giving about `target` ticks over `span`.
pub fn nice_step(span: f64, target: f64) -> f64 {
    if span <= 0.0 || !span.is_finite() {
        return 1.0;
    }
    let raw = span / target;
    let magnitude = 10f64.powf(raw.log10().floor());
    let fraction = raw / magnitude;
    let nice = if fraction <= 1.0 {
        1.0
    } else if fraction <= 2.0 {
        2.0
    } else if fraction <= 5.0 {
        5.0
    } else {
        10.0
    };
    nice * magnitude
}

/// A number in [0, 1) from a string, the same on every run (FNV-1a): spreads the points of
/// one choice column without randomness.
fn spread(key: &str) -> f64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in key.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x100_0000_01b3);
    }
    (h >> 11) as f64 / (1u64 << 53) as f64
}

fn fmt(v: f64) -> String {
    let s = format!("{v:.1}");
    s.trim_end_matches(".0").to_owned()
}

/// The x position of a parameter value in plot coordinates (`None` if outside the domain).
fn x_of(domain: &ParameterDomain, value: &ParameterValue, key: &str) -> Option<f64> {
    let w = WIDTH - LEFT - RIGHT;
    match (domain, value) {
        (ParameterDomain::Integer { min, max, .. }, ParameterValue::Integer(v)) => {
            let t = if max > min {
                (f64::from(*v) - f64::from(*min)) / f64::from(max - min)
            } else {
                0.5
            };
            Some(LEFT + 0.02 * w + 0.96 * w * t)
        }
        (ParameterDomain::Choice(names), ParameterValue::Choice(s)) => {
            let i = names.iter().position(|n| n == s)?;
            let slot = w / names.len() as f64;
            Some(LEFT + slot * (i as f64 + 0.5) + slot * 0.5 * (spread(key) - 0.5))
        }
        _ => None,
    }
}

/// The scatter of `points` for `game`; `highlight` is the trial to ring ("this game").
pub fn completion_times(game: &GameDefinition, points: &[ResultPoint], highlight: Option<&str>) -> String {
    let plot_w = WIDTH - LEFT - RIGHT;
    let plot_h = HEIGHT - TOP - BOTTOM;
    let max_seconds = points.iter().map(|p| p.seconds).fold(0.0, f64::max);
    let step = nice_step(max_seconds.max(1.0), 5.0);
    let y_max = (max_seconds / step).ceil().max(1.0) * step;
    let y_of = |s: f64| TOP + plot_h * (1.0 - s / y_max);
    let label = format!(
        "Completion times of {}: {} won games, by {}",
        game.title,
        points.len(),
        game.parameter_label.to_lowercase()
    );
    let mut svg = format!(
        "<svg class=\"plot\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {WIDTH} {HEIGHT}\" role=\"img\" aria-label=\"{label}\">\n<title>{label}</title>\n",
        label = escape(&label)
    );
    // Axes and y grid.
    svg.push_str(&format!(
        "<rect x=\"{LEFT}\" y=\"{TOP}\" width=\"{plot_w}\" height=\"{plot_h}\" fill=\"#ffffff\" stroke=\"#888\"/>\n"
    ));
    let mut s = 0.0;
    while s <= y_max + 1e-9 {
        let y = y_of(s);
        svg.push_str(&format!(
            "<line x1=\"{LEFT}\" x2=\"{}\" y1=\"{y:.1}\" y2=\"{y:.1}\" stroke=\"#e4e4e0\"/><text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\" font-size=\"12\">{}</text>\n",
            LEFT + plot_w,
            LEFT - 6.0,
            y + 4.0,
            fmt(s)
        ));
        s += step;
    }
    // x ticks: the names of a choice, or a few values of a count.
    match game.domain {
        ParameterDomain::Choice(names) => {
            for name in names {
                let slot = plot_w / names.len() as f64;
                let i = names.iter().position(|n| n == name).unwrap_or(0);
                let x = LEFT + slot * (i as f64 + 0.5);
                svg.push_str(&tick_label(x, name));
            }
        }
        ParameterDomain::Integer { min, max, .. } => {
            let xstep = nice_step(f64::from(max - min), 5.0).max(1.0);
            let mut v = (f64::from(min) / xstep).ceil() * xstep;
            while v <= f64::from(max) + 1e-9 {
                if let Some(x) = x_of(&game.domain, &ParameterValue::Integer(v as u32), "") {
                    svg.push_str(&tick_label(x, &fmt(v)));
                }
                v += xstep;
            }
        }
    }
    svg.push_str(&format!(
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"13\">{}</text>\n",
        LEFT + plot_w / 2.0,
        HEIGHT - 8.0,
        escape(game.parameter_label)
    ));
    svg.push_str(&format!(
        "<text transform=\"translate(14 {:.1}) rotate(-90)\" text-anchor=\"middle\" font-size=\"13\">Completion time (s)</text>\n",
        TOP + plot_h / 2.0
    ));
    if points.is_empty() {
        svg.push_str(&format!(
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"14\">No finished games yet</text>\n",
            LEFT + plot_w / 2.0,
            TOP + plot_h / 2.0
        ));
    }
    // Everyone's first, the player's on top, the highlighted game last.
    for mine in [false, true] {
        for p in points.iter().filter(|p| p.mine == mine) {
            let Some(x) = x_of(&game.domain, &p.parameter, &p.trial_id) else {
                continue;
            };
            let (r, fill) = if mine { (4.0, "#d35f00") } else { (3.0, "#5b7290") };
            svg.push_str(&format!(
                "<circle class=\"{}\" cx=\"{x:.1}\" cy=\"{:.1}\" r=\"{r}\" fill=\"{fill}\" fill-opacity=\"0.75\"/>\n",
                if mine { "mine" } else { "other" },
                y_of(p.seconds)
            ));
        }
    }
    if let Some(p) = highlight.and_then(|id| points.iter().find(|p| p.trial_id == id)) {
        if let Some(x) = x_of(&game.domain, &p.parameter, &p.trial_id) {
            let y = y_of(p.seconds);
            svg.push_str(&format!(
                "<circle class=\"this-game\" cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"8\" fill=\"none\" stroke=\"#b00000\" stroke-width=\"2.5\"/><text x=\"{:.1}\" y=\"{:.1}\" font-size=\"12\" fill=\"#b00000\">you</text>\n",
                x + 10.0,
                y - 8.0
            ));
        }
    }
    svg.push_str("</svg>");
    svg
}

fn tick_label(x: f64, text: &str) -> String {
    format!(
        "<text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"12\">{}</text>\n",
        HEIGHT - BOTTOM + 16.0,
        escape(text)
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarm_core::games;

    fn point(id: &str, parameter: ParameterValue, seconds: f64, mine: bool) -> ResultPoint {
        ResultPoint {
            trial_id: id.into(),
            parameter,
            seconds,
            mine,
        }
    }

    #[test]
    fn nice_steps() {
        assert_eq!(nice_step(100.0, 5.0), 20.0);
        assert_eq!(nice_step(499.0, 5.0), 100.0);
        assert_eq!(nice_step(7.0, 5.0), 2.0);
        assert_eq!(nice_step(0.0, 5.0), 1.0);
    }

    #[test]
    fn marks_everyone_the_player_and_this_game() {
        let game = games::find("varying-visualization").unwrap();
        let points = vec![
            point("a", ParameterValue::Choice("mean".into()), 40.0, false),
            point("b", ParameterValue::Choice("full-state".into()), 80.0, false),
            point("c", ParameterValue::Choice("mean".into()), 30.0, true),
        ];
        let svg = completion_times(game, &points, Some("c"));
        assert_eq!(svg.matches("class=\"other\"").count(), 2);
        assert_eq!(svg.matches("class=\"mine\"").count(), 1);
        assert_eq!(svg.matches("class=\"this-game\"").count(), 1);
        for name in ["full-state", "convex-hull", "mean", "mean-variance"] {
            assert!(svg.contains(&format!(">{name}</text>")), "{name}");
        }
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>"));
    }

    #[test]
    fn counts_get_a_linear_axis_and_empty_plots_say_so() {
        let game = games::find("varying-number").unwrap();
        let svg = completion_times(game, &[], None);
        assert!(svg.contains("No finished games yet"));
        assert!(svg.contains(">100</text>") && svg.contains(">500</text>"));
        let low = x_of(&game.domain, &ParameterValue::Integer(1), "").unwrap();
        let high = x_of(&game.domain, &ParameterValue::Integer(500), "").unwrap();
        assert!(low < high);
        assert_eq!(x_of(&game.domain, &ParameterValue::Choice("x".into()), ""), None);
    }

    #[test]
    fn the_spread_within_a_column_is_deterministic() {
        assert_eq!(spread("trial-1"), spread("trial-1"));
        assert!((0.0..1.0).contains(&spread("trial-2")));
    }
}
