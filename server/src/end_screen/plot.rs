//! The end screen's scatter of results as SVG (completion times, or shares saved):
//! everyone's analysable results of the trial's variant within the results page's default
//! cutoff (people's here and the original site's players', in two colours), the player's
//! own on top (those awaiting their
//! verdict hollow), this game ringed. Drawn from the in-memory tallies, and bounded in size
//! whatever their number: a dot per distinct (level, time) up to [`MAX_DOTS`], above that a
//! density grid of fixed cells, one path per shade. x is the parameter (a linear axis for
//! counts, one column per name for choices, dots spread deterministically within it), y the
//! result. The frame and axes are `crate::svg`'s.

use std::collections::HashMap;
use std::fmt::Write;

use maud::{html, Markup};
use swarm_core::game::{GameDefinition, Measure, ParameterDomain, ParameterValue};

use crate::analysis::cache::{Levels, ParameterCounts};
use crate::svg::{px, Axis, Fixed, Frame, Layout};
use crate::trials::kinds::{Origin, Status};
use crate::wording::plural;

/// 560 × 320, a plot area of 488 × 256 px.
const LAYOUT: Layout = Layout {
    width: 560.0,
    height: 320.0,
    left: 56.0,
    right: 16.0,
    top: 16.0,
    bottom: 48.0,
};
const LEFT: f64 = LAYOUT.left;
const TOP: f64 = LAYOUT.top;
const PLOT_W: f64 = LAYOUT.area_width();
const PLOT_H: f64 = LAYOUT.area_height();
/// Above this many distinct points of everyone's, the plot is a density grid.
pub const MAX_DOTS: usize = 400;
/// The grid's cells: 8 px squares, 61 × 32 of them filling the plot area.
const CELL: f64 = 8.0;
const COLUMNS: usize = 61;
const ROWS: usize = 32;
/// Shades of the grid (one path each), darker where more trials fall.
const SHADES: usize = 5;

/// One of the player's own results.
#[derive(Clone, Debug)]
pub struct OwnMark {
    pub id: String,
    pub parameter: ParameterValue,
    /// As the game's measure keys it.
    pub result: i64,
    pub status: Status,
    /// Verified and in the table (so drawn as the player's, not among everyone's).
    pub held: bool,
}

/// Everyone's wins of one origin as drawn: a dot per distinct (level, time), or trials per
/// grid cell (row-major, row 0 at the bottom) when there are many.
struct Layer {
    class: &'static str,
    origin: Origin,
    trials: u64,
    /// (x in px, result, how many).
    dots: Vec<(f64, f64, u64)>,
    grid: Vec<u64>,
}

/// A number in [0, 1) from a key, the same on every run (splitmix64's finaliser): spreads
/// the points of one choice column without randomness.
fn spread(key: u64) -> f64 {
    let mut z = key.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

fn id_key(id: &str) -> u64 {
    id.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    })
}

/// The x position of a parameter value in px (`None` if outside the domain).
fn x_of(domain: &ParameterDomain, value: &ParameterValue, key: u64) -> Option<f64> {
    match (domain, value) {
        (ParameterDomain::Integer { min, max, .. }, ParameterValue::Integer(v)) => {
            let t = if max > min {
                (f64::from(*v) - f64::from(*min)) / f64::from(max - min)
            } else {
                0.5
            };
            Some(LEFT + 0.02 * PLOT_W + 0.96 * PLOT_W * t.clamp(0.0, 1.0))
        }
        (ParameterDomain::Choice(names), ParameterValue::Choice(s)) => {
            let i = names.iter().position(|n| n == s)?;
            let slot = PLOT_W / names.len() as f64;
            Some(LEFT + slot * (i as f64 + 0.5) + slot * 0.5 * (spread(key) - 0.5))
        }
        _ => None,
    }
}

/// The player's own wins held in the table, by level and time: drawn as theirs, so left
/// out of everyone's.
type Held<'a> = HashMap<&'a ParameterValue, Vec<i64>>;

/// Everyone's wins within `cutoff` as a layer per origin (people here, the original site's
/// players), the player's held wins left out, and the slowest time among them and `own`
/// (the y axis' extent). Each of a
/// million tallies costs a few nanoseconds: no hashing or allocation per tally, and as a
/// grid no list of points; the grid's time scale comes from the table's slowest times, so
/// it is filled in one pass.
fn layers(game: &GameDefinition, levels: Option<&Levels>, cutoff: i64, own: &[OwnMark]) -> ([Layer; 2], f64) {
    let domain = &game.domain;
    let seconds = |key: i64| game.measure.value_of(key);
    let mut held: Held<'_> = HashMap::new();
    for m in own.iter().filter(|m| m.held) {
        held.entry(&m.parameter).or_default().push(m.result);
    }
    let mut out = [("other", Origin::Live), ("original", Origin::Imported)].map(|(class, origin)| Layer {
        class,
        origin,
        trials: 0,
        dots: Vec::new(),
        grid: Vec::new(),
    });
    let levels: Vec<(&ParameterValue, &ParameterCounts)> = levels.into_iter().flatten().collect();
    let tallies: usize = levels
        .iter()
        .map(|(_, c)| c.of(Origin::Live).results.len() + c.of(Origin::Imported).results.len())
        .sum();
    let as_grid = tallies > MAX_DOTS;
    let mut slowest = own.iter().map(|m| seconds(m.result)).fold(0.0, f64::max);
    if as_grid {
        for (_, c) in &levels {
            for layer in &out {
                let max = c.of(layer.origin).max_result;
                if max > 0 {
                    slowest = slowest.max(seconds(max.min(cutoff)));
                }
            }
        }
    }
    let y_max = result_axis(game.measure, slowest).hi;
    for layer in &mut out {
        if as_grid {
            layer.grid = vec![0; COLUMNS * ROWS];
        }
        let salt = if layer.origin == Origin::Live { 0 } else { 1 << 40 };
        for (value, counts) in &levels {
            let mine: &[i64] = match layer.origin {
                Origin::Live => held.get(value).map_or(&[], Vec::as_slice),
                _ => &[],
            };
            let column = x_of(domain, value, 0).map(column_of);
            for (ticks, n) in counts.of(layer.origin).results.iter().filter(|(t, _)| **t <= cutoff) {
                let n = n.saturating_sub(mine.iter().filter(|t| *t == ticks).count() as u64);
                if n == 0 {
                    continue;
                }
                layer.trials += n;
                let key = salt ^ (*ticks as u64).wrapping_mul(0x2545_f491_4f6c_dd1d);
                if as_grid {
                    // Counts have one column per value; choices spread over their column.
                    let c = match domain {
                        ParameterDomain::Integer { .. } => column,
                        ParameterDomain::Choice(_) => x_of(domain, value, key).map(column_of),
                    };
                    if let Some(c) = c {
                        let r = ((seconds(*ticks) / y_max * ROWS as f64) as usize).min(ROWS - 1);
                        layer.grid[r * COLUMNS + c] += n;
                    }
                } else if let Some(x) = x_of(domain, value, key) {
                    layer.dots.push((x, seconds(*ticks), n));
                    slowest = slowest.max(seconds(*ticks));
                }
            }
        }
    }
    (out, slowest)
}

fn column_of(x: f64) -> usize {
    (((x - LEFT) / CELL) as usize).min(COLUMNS - 1)
}

/// The y axis: times up to `slowest` seconds (at least one), shares from 0 to 100 %.
fn result_axis(measure: Measure, slowest: f64) -> Axis {
    match measure {
        Measure::CompletionTime => Axis::nice(0.0, slowest.max(1.0), 5.0),
        Measure::PercentSaved => Axis::nice(0.0, 100.0, 5.0),
    }
}

/// The plot of `game`'s trials: everyone's analysable results of one variant (`levels`)
/// within `cutoff` (a key), and `own` (the player's); `this` is the trial to ring.
pub fn results(
    game: &GameDefinition,
    levels: Option<&Levels>,
    cutoff: i64,
    own: &[OwnMark],
    this: Option<&str>,
) -> Markup {
    let measure = game.measure;
    let ([live, imported], slowest) = layers(game, levels, cutoff, own);
    let axis = result_axis(measure, slowest);
    let y_of = |s: f64| LAYOUT.y(&axis, s);
    let label = format!(
        "{} of {}: {} played here, {} on the original site (2013), {} of yours; by {}",
        measure.noun(),
        game.title,
        plural(live.trials, "finished game", "finished games"),
        imported.trials,
        own.len(),
        game.parameter_label.to_lowercase()
    );
    let this = this.and_then(|id| own.iter().find(|m| m.id == id));
    let body = html! {
        rect x=(LEFT) y=(TOP) width=(PLOT_W) height=(PLOT_H) fill="#ffffff" stroke="#888" {}
        (LAYOUT.y_axis(&axis, &measure.label()))
        (x_axis(game))
        @if live.trials + imported.trials == 0 && own.is_empty() {
            text x=(px(LEFT + PLOT_W / 2.0)) y=(px(TOP + PLOT_H / 2.0)) text-anchor="middle" font-size="14" {
                "No finished games yet"
            }
        }
        @for layer in [&imported, &live] {
            @if live.grid.is_empty() {
                @for (x, s, n) in &layer.dots {
                    circle class=(layer.class) cx=(px(*x)) cy=(px(y_of(*s))) r="3"
                        fill-opacity=(Fixed((0.45 + 0.15 * (*n as f64 - 1.0)).min(0.95), 2)) {}
                }
            } @else {
                (density(layer))
            }
        }
        // The player's own on top, those awaiting their verdict hollow; this game ringed last.
        @for m in own {
            @if let Some(x) = x_of(&game.domain, &m.parameter, id_key(&m.id)) {
                @let (class, what) = match m.status {
                    Status::Pending => ("mine pending", "yours, being checked"),
                    _ => ("mine", "yours"),
                };
                circle class=(class) cx=(px(x)) cy=(px(y_of(measure.value_of(m.result)))) r="4" {
                    title { (what) ": " (measure.format(m.result)) }
                }
            }
        }
        @if let Some(m) = this {
            @if let Some(x) = x_of(&game.domain, &m.parameter, id_key(&m.id)) {
                @let y = y_of(measure.value_of(m.result));
                circle class="this-game" cx=(px(x)) cy=(px(y)) r="8" fill="none" stroke="#b00000" stroke-width="2.5" {}
                text x=(px(x + 10.0)) y=(px(y - 8.0)) font-size="12" fill="#b00000" { "you" }
            }
        }
    };
    let frame = Frame {
        class: Some("plot"),
        title: &label,
        description: None,
        standalone: false,
    };
    LAYOUT.frame(&frame, body)
}

/// The x axis: the names of a choice, a few values of a count; and its title.
fn x_axis(game: &GameDefinition) -> Markup {
    html! {
        @match game.domain {
            ParameterDomain::Choice(names) => {
                @let slot = PLOT_W / names.len() as f64;
                @for (i, name) in names.iter().enumerate() {
                    (LAYOUT.x_label(LEFT + slot * (i as f64 + 0.5), name))
                }
            }
            ParameterDomain::Integer { min, max, .. } => {
                @let axis = Axis::whole_numbers(f64::from(min), f64::from(max), 5.0);
                @for v in axis.ticks() {
                    @if let Some(x) = x_of(&game.domain, &ParameterValue::Integer(v as u32), 0) {
                        (LAYOUT.x_label(x, &axis.label(v)))
                    }
                }
            }
        }
        (LAYOUT.x_title(game.parameter_label))
    }
}

/// A layer's grid, its cells shaded by how many trials fall in each (on a log scale), one
/// path per shade: at most 61 × 32 cells of a dozen bytes each, however many trials.
fn density(layer: &Layer) -> Markup {
    let most = layer.grid.iter().copied().max().unwrap_or(0);
    let mut paths = vec![String::new(); SHADES];
    if most > 0 {
        for (i, n) in layer.grid.iter().enumerate().filter(|(_, n)| **n > 0) {
            let shade = (((*n as f64).ln_1p() / (most as f64).ln_1p()) * SHADES as f64).ceil() as usize;
            let (c, r) = (i % COLUMNS, i / COLUMNS);
            let _ = write!(
                paths[shade.clamp(1, SHADES) - 1],
                "M{} {}h8v8h-8z",
                LEFT as usize + c * CELL as usize,
                (TOP + PLOT_H) as usize - (r + 1) * CELL as usize
            );
        }
    }
    html! {
        @for (shade, d) in paths.iter().enumerate().filter(|(_, d)| !d.is_empty()) {
            path class={ (layer.class) " density" } fill-opacity=(Fixed(0.2 + 0.75 * (shade + 1) as f64 / SHADES as f64, 2)) d=(d) {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::cache::GameCounts;
    use crate::trials::analysable::Tally;
    use crate::trials::filters::Counted;
    use crate::trials::kinds::Outcome;
    use swarm_core::games;

    /// Every trial of the table's default variant.
    fn everyone<'t>(t: &'t GameCounts, game: &GameDefinition) -> Option<&'t Levels> {
        t.variant_of(Counted::All, game.default_variant())
    }

    fn table(game: &str, rows: &[(&str, Origin, i64, u64)]) -> GameCounts {
        let mut t = GameCounts::default();
        let variant = games::find(game).unwrap().default_variant();
        for (parameter, origin, ticks, n) in rows {
            t.add(Tally {
                variant: variant.to_owned(),
                parameter: serde_json::from_str(parameter).unwrap(),
                origin: *origin,
                outcome: Outcome::Won,
                end_reason: None,
                result: Some(*ticks),
                ticks: *ticks,
                n: *n,
            });
        }
        t
    }

    fn mark(id: &str, json: &str, ticks: i64, status: Status, held: bool) -> OwnMark {
        OwnMark {
            id: id.into(),
            parameter: serde_json::from_str(json).unwrap(),
            result: ticks,
            status,
            held,
        }
    }

    #[test]
    fn marks_everyone_the_original_players_the_player_and_this_game() {
        let game = games::find("varying-visualization").unwrap();
        let t = table(
            game.name,
            &[
                ("\"mean\"", Origin::Live, 2400, 1),
                ("\"full-state\"", Origin::Live, 4800, 1),
                ("\"mean\"", Origin::Imported, 3000, 2),
                ("\"mean\"", Origin::Live, 1800, 1),
            ],
        );
        // The last live win is the player's own (held), drawn as theirs, not twice.
        let own = [
            mark("c", "\"mean\"", 1800, Status::Verified, true),
            mark("d", "\"mean\"", 1200, Status::Pending, false),
        ];
        let svg = results(game, everyone(&t, game), 18_000, &own, Some("c")).into_string();
        assert_eq!(svg.matches("class=\"other\"").count(), 2);
        assert_eq!(svg.matches("class=\"original\"").count(), 1);
        assert_eq!(svg.matches("class=\"mine\"").count(), 1);
        assert_eq!(svg.matches("class=\"mine pending\"").count(), 1);
        assert_eq!(svg.matches("class=\"this-game\"").count(), 1);
        assert!(
            svg.contains("2 finished games played here, 2 on the original site (2013), 2 of yours"),
            "{svg}"
        );
        for name in ["full-state", "convex-hull", "mean", "mean-variance"] {
            assert!(svg.contains(&format!(">{name}</text>")), "{name}");
        }
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>"));
    }

    #[test]
    fn the_cutoff_leaves_slow_games_out_and_empty_plots_say_so() {
        let game = games::find("varying-number").unwrap();
        let t = table(game.name, &[("30", Origin::Live, 20_000, 1)]);
        let svg = results(game, everyone(&t, game), 18_000, &[], None).into_string();
        assert!(svg.contains("No finished games yet"));
        assert!(svg.contains(">100</text>") && svg.contains(">500</text>"));
        let low = x_of(&game.domain, &ParameterValue::Integer(1), 0).unwrap();
        let high = x_of(&game.domain, &ParameterValue::Integer(500), 0).unwrap();
        assert!(low < high);
        assert_eq!(x_of(&game.domain, &ParameterValue::Choice("x".into()), 0), None);
    }

    #[test]
    fn a_million_trials_make_a_plot_of_bounded_size() {
        let game = games::find("varying-number").unwrap();
        let mut rows = Vec::new();
        for n in 1..=500u32 {
            for k in 0..200i64 {
                rows.push((n, 1200 + k * 83 + i64::from(n) % 83));
            }
        }
        let json: Vec<String> = (1..=500u32).map(|n| n.to_string()).collect();
        let rows: Vec<(&str, Origin, i64, u64)> = rows
            .iter()
            .map(|(n, t)| (json[*n as usize - 1].as_str(), Origin::Live, *t, 10))
            .collect();
        let t = table(game.name, &rows);
        let svg = results(game, everyone(&t, game), 18_000, &[], None).into_string();
        assert!(svg.contains("1000000 finished games played here"), "{}", &svg[..300]);
        assert!(!svg.contains("<circle class=\"other\""), "a density grid, not dots");
        assert!(svg.contains("class=\"other density\""));
        assert!(svg.len() < 40_000, "{} bytes", svg.len());
    }

    #[test]
    fn the_spread_within_a_column_is_deterministic() {
        assert_eq!(spread(7), spread(7));
        assert!((0.0..1.0).contains(&spread(8)));
        assert_ne!(spread(7), spread(8));
    }
}
