//! The groups an experiment's trials are compared in: its named levels (views,
//! controllers), each value of a small numeric domain (1–10 robots), or bins of a large one
//! (1–500 robots, 0–200 % noise).

use swarm_core::game::{GameDefinition, ParameterDomain, ParameterValue};

/// Numeric domains with at most this many values keep one group per value.
const MAX_SINGLE_LEVELS: usize = 12;
/// Equal-width bins of a numeric domain that starts at 0.
const EQUAL_BINS: u32 = 10;

/// How parameter values map onto groups.
#[derive(Clone, Debug, PartialEq)]
pub enum Levels {
    /// One group per name, in the domain's order.
    Names(Vec<String>),
    /// One group per value.
    Values(Vec<u32>),
    /// Bin `i` holds `edges[i] <= v < edges[i + 1]`; the last also holds `v == edges[last]`.
    Bins(Vec<u32>),
}

impl Levels {
    /// The groups of `game`, with `bins` (already checked against the domain) overriding
    /// the default bins of a large numeric domain.
    pub fn of(game: &GameDefinition, bins: Option<&[u32]>) -> Self {
        match game.domain {
            ParameterDomain::Choice(names) => Self::Names(names.iter().map(|n| (*n).to_owned()).collect()),
            ParameterDomain::Integer { min, max, step } => {
                if let Some(edges) = bins {
                    return Self::Bins(edges.to_vec());
                }
                let values: Vec<u32> = (min..=max).step_by(step as usize).collect();
                if values.len() <= MAX_SINGLE_LEVELS {
                    Self::Values(values)
                } else {
                    Self::Bins(default_edges(min, max))
                }
            }
        }
    }

    pub fn is_numeric(&self) -> bool {
        !matches!(self, Self::Names(_))
    }

    pub fn len(&self) -> usize {
        match self {
            Self::Names(n) => n.len(),
            Self::Values(v) => v.len(),
            Self::Bins(e) => e.len() - 1,
        }
    }

    /// The group of a value (`None`: outside every group, e.g. a name no longer in the game).
    pub fn index_of(&self, value: &ParameterValue) -> Option<usize> {
        match (self, value) {
            (Self::Names(names), ParameterValue::Choice(c)) => names.iter().position(|n| n == c),
            (Self::Values(values), ParameterValue::Integer(v)) => values.iter().position(|x| x == v),
            (Self::Bins(edges), ParameterValue::Integer(v)) => {
                let last = edges.len() - 1;
                if *v < edges[0] || *v > edges[last] {
                    return None;
                }
                Some(edges.partition_point(|e| e <= v).saturating_sub(1).min(last - 1))
            }
            _ => None,
        }
    }

    /// How a group is labelled: the name, the value, or the range of a bin ("20–49").
    pub fn label(&self, index: usize) -> String {
        match self {
            Self::Names(names) => names[index].clone(),
            Self::Values(values) => values[index].to_string(),
            Self::Bins(edges) => {
                let lo = edges[index];
                let hi = if index + 2 == edges.len() {
                    edges[index + 1]
                } else {
                    edges[index + 1] - 1
                };
                if lo == hi {
                    lo.to_string()
                } else {
                    format!("{lo}–{hi}")
                }
            }
        }
    }
}

/// A level written as text (a command's `--level`, a reference file's `level`): a number
/// for an integer domain, a name for a choice, checked against the game's domain.
pub fn parse_value(game: &GameDefinition, text: &str) -> Result<ParameterValue, String> {
    let value = match game.domain {
        ParameterDomain::Integer { .. } => {
            ParameterValue::Integer(text.parse().map_err(|e| format!("level {text:?}: {e}"))?)
        }
        ParameterDomain::Choice(_) => ParameterValue::Choice(text.to_owned()),
    };
    game.check_parameter(&value).map_err(|e| e.to_string())?;
    Ok(value)
}

/// The levels that stand for `game`'s default groups where one value must (the planner's
/// reference, `swarmcontrol plan --reference`): each name, each value, or a bin's middle
/// value on the domain's step, so a bin's players are compared with a level in the middle
/// of theirs rather than at an edge.
pub fn representatives(game: &GameDefinition) -> Vec<ParameterValue> {
    let levels = Levels::of(game, None);
    match (&levels, game.domain) {
        (Levels::Names(names), _) => names.iter().map(|n| ParameterValue::Choice(n.clone())).collect(),
        (Levels::Values(values), _) => values.iter().map(|v| ParameterValue::Integer(*v)).collect(),
        (Levels::Bins(edges), ParameterDomain::Integer { min, step, .. }) => (0..levels.len())
            .map(|i| {
                let last = edges[i + 1] - u32::from(i + 2 < edges.len());
                let middle = edges[i] + (last - edges[i]) / 2;
                // On the domain's grid (min + k·step), rounded down but never below the bin.
                let on_grid = min + (middle - min) / step * step;
                ParameterValue::Integer(if on_grid >= edges[i] { on_grid } else { on_grid + step })
            })
            .collect(),
        (Levels::Bins(_), ParameterDomain::Choice(_)) => unreachable!("bins are of integer domains"),
    }
}

/// Default bins: a 1-2-5 series for a domain spanning orders of magnitude (robot counts:
/// the effect of N is roughly logarithmic), equal widths for one starting at 0 (noise).
fn default_edges(min: u32, max: u32) -> Vec<u32> {
    if min >= 1 && max / min >= 50 {
        let mut edges = vec![min];
        let mut decade = 1u32;
        'series: loop {
            for m in [1, 2, 5] {
                let e = m * decade;
                if e >= max {
                    break 'series;
                }
                if e > min {
                    edges.push(e);
                }
            }
            decade *= 10;
        }
        edges.push(max);
        edges
    } else {
        let width = (max - min).div_ceil(EQUAL_BINS).max(1);
        let mut edges: Vec<u32> = (0..EQUAL_BINS)
            .map(|i| min + i * width)
            .take_while(|e| *e < max)
            .collect();
        edges.push(max);
        edges
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarm_core::games::{robot_positioning, varying_noise, varying_number, varying_visualization};

    #[test]
    fn each_game_gets_sensible_groups() {
        assert_eq!(
            Levels::of(&varying_number::GAME, None),
            Levels::Bins(vec![1, 2, 5, 10, 20, 50, 100, 200, 500])
        );
        assert_eq!(
            Levels::of(&varying_noise::GAME, None),
            Levels::Bins(vec![0, 20, 40, 60, 80, 100, 120, 140, 160, 180, 200])
        );
        assert_eq!(
            Levels::of(&robot_positioning::GAME, None),
            Levels::Values((1..=10).collect())
        );
        let views = Levels::of(&varying_visualization::GAME, None);
        assert_eq!(views.len(), 4);
        assert!(!views.is_numeric());
    }

    #[test]
    fn values_fall_in_half_open_bins_and_the_last_is_closed() {
        let bins = Levels::Bins(vec![1, 2, 5, 10]);
        let at = |v| bins.index_of(&ParameterValue::Integer(v));
        assert_eq!(
            [at(1), at(2), at(4), at(5), at(9), at(10)],
            [Some(0), Some(1), Some(1), Some(2), Some(2), Some(2)]
        );
        assert_eq!(at(0), None);
        assert_eq!(at(11), None);
        assert_eq!([bins.label(0), bins.label(1), bins.label(2)], ["1", "2–4", "5–10"]);
    }

    #[test]
    fn each_group_has_a_representative_level_inside_it() {
        let counts: Vec<u32> = representatives(&varying_number::GAME)
            .into_iter()
            .map(|v| match v {
                ParameterValue::Integer(n) => n,
                ParameterValue::Choice(_) => unreachable!(),
            })
            .collect();
        assert_eq!(counts, [1, 3, 7, 14, 34, 74, 149, 350]);
        let bins = Levels::of(&varying_noise::GAME, None);
        for (i, v) in representatives(&varying_noise::GAME).iter().enumerate() {
            assert_eq!(bins.index_of(v), Some(i), "{v}");
        }
        assert_eq!(representatives(&robot_positioning::GAME).len(), 10);
        assert_eq!(
            representatives(&varying_visualization::GAME)[3],
            ParameterValue::Choice("mean".into())
        );
    }

    #[test]
    fn a_level_is_read_by_its_domain() {
        assert_eq!(
            parse_value(&varying_number::GAME, "14"),
            Ok(ParameterValue::Integer(14))
        );
        assert!(parse_value(&varying_number::GAME, "0").is_err());
        assert!(parse_value(&varying_number::GAME, "ten").is_err());
        assert!(parse_value(&varying_visualization::GAME, "nonesuch").is_err());
    }

    #[test]
    fn names_and_values_find_their_group() {
        let views = Levels::of(&varying_visualization::GAME, None);
        assert_eq!(views.index_of(&ParameterValue::Choice("mean".into())), Some(3));
        assert_eq!(views.index_of(&ParameterValue::Integer(3)), None);
        let counts = Levels::of(&robot_positioning::GAME, None);
        assert_eq!(counts.index_of(&ParameterValue::Integer(10)), Some(9));
    }
}
