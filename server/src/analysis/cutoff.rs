//! Whether the cutoff cuts the level groups alike. Won trials slower than the cutoff are left
//! out of every statistic; when a group loses many of its wins, or the groups lose very
//! different shares, the statistics compare its faster players with other groups' players
//! in general, and the page says so.

use serde::Serialize;

/// A group loses "many" wins above this share of them.
pub const LARGE_SHARE: f64 = 0.10;
/// The groups' shares "differ" by more than this many percentage points.
pub const SPREAD_POINTS: f64 = 10.0;
/// Only groups with at least this many wins are judged: one slow win in two is no pattern.
pub const MIN_WINS: u64 = 10;

/// One group's wins: its label, its wins within the cutoff, and above it.
pub struct GroupWins<'a> {
    pub label: &'a str,
    pub analysed: u64,
    pub excluded: u64,
}

#[derive(Debug, PartialEq, Serialize)]
pub struct CutoffCheck {
    pub large_share: f64,
    pub spread_points_limit: f64,
    pub min_wins: u64,
    /// Groups (of those judged) that lose more than [`LARGE_SHARE`] of their wins.
    pub large: Vec<String>,
    /// The largest difference between two judged groups' shares, in percentage points, and
    /// the groups cut least and most; `None` with fewer than two judged groups.
    pub spread_points: Option<f64>,
    pub least_cut: Option<String>,
    pub most_cut: Option<String>,
    /// Whether the page warns: a large share, or a spread above the limit.
    pub warning: bool,
}

/// The share of a group's wins that the cutoff excludes (`None`: no wins).
pub fn share(analysed: u64, excluded: u64) -> Option<f64> {
    let won = analysed + excluded;
    (won > 0).then(|| excluded as f64 / won as f64)
}

pub fn check(groups: &[GroupWins]) -> CutoffCheck {
    let judged: Vec<(&str, f64)> = groups
        .iter()
        .filter(|g| g.analysed + g.excluded >= MIN_WINS)
        .filter_map(|g| Some((g.label, share(g.analysed, g.excluded)?)))
        .collect();
    let large: Vec<String> = judged
        .iter()
        .filter(|(_, s)| *s > LARGE_SHARE)
        .map(|(l, _)| (*l).to_owned())
        .collect();
    let least = judged.iter().min_by(|a, b| a.1.total_cmp(&b.1));
    let most = judged.iter().max_by(|a, b| a.1.total_cmp(&b.1));
    let spread_points = match (least, most) {
        (Some(lo), Some(hi)) if judged.len() >= 2 => Some(100.0 * (hi.1 - lo.1)),
        _ => None,
    };
    let warning = !large.is_empty() || spread_points.is_some_and(|p| p > SPREAD_POINTS);
    let name = |g: Option<&(&str, f64)>| spread_points.and(g).map(|(l, _)| (*l).to_owned());
    CutoffCheck {
        large_share: LARGE_SHARE,
        spread_points_limit: SPREAD_POINTS,
        min_wins: MIN_WINS,
        large,
        spread_points,
        least_cut: name(least),
        most_cut: name(most),
        warning,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn group(label: &str, analysed: u64, excluded: u64) -> GroupWins<'_> {
        GroupWins {
            label,
            analysed,
            excluded,
        }
    }

    #[test]
    fn small_even_cuts_pass() {
        let c = check(&[group("a", 95, 5), group("b", 92, 8), group("c", 1, 1)]);
        assert!(c.large.is_empty());
        assert!(
            (c.spread_points.unwrap() - 3.0).abs() < 1e-9,
            "c has too few wins to judge"
        );
        assert!(!c.warning);
    }

    #[test]
    fn a_large_share_or_uneven_cuts_warn() {
        let c = check(&[group("a", 85, 15), group("b", 97, 3)]);
        assert_eq!(c.large, ["a"]);
        assert!((c.spread_points.unwrap() - 12.0).abs() < 1e-9);
        assert_eq!((c.least_cut.as_deref(), c.most_cut.as_deref()), (Some("b"), Some("a")));
        assert!(c.warning);
        // 9 % and 0 %: neither large, and 9 points apart: no warning.
        let even = check(&[group("a", 91, 9), group("b", 100, 0)]);
        assert!(!even.warning);
        assert_eq!(share(0, 0), None);
        let alone = check(&[group("a", 50, 1)]);
        assert_eq!((alone.spread_points, alone.warning), (None, false));
    }
}
