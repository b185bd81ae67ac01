//! The numbers of a results page, computed from the database's tallies with the statistics
//! of `swarm_core::stats`. Serialised as is for `/api/results/<game>` (documented in
//! docs/results.md), so the page and the JSON cannot disagree.

use std::collections::{BTreeMap, HashMap};

use serde::Serialize;
use swarm_core::game::{GameDefinition, Measure, ParameterValue};
use swarm_core::stats::{self, Tally};

use super::attrition::AttritionReport;
use super::cutoff::{self, CutoffCheck, GroupWins};
use super::exemplar::Exemplar;
use super::levels::Levels;
use super::reference::{Beside, LevelReference, ReferenceEcho};
use crate::trials::analysable::{cutoff_key, Counts};
use crate::trials::filters::ResultsFilter;

#[derive(Debug, Serialize)]
pub struct ResultsReport {
    pub game: &'static str,
    pub title: &'static str,
    pub parameter_label: &'static str,
    /// What the results are (`completion-time` in seconds, `percent-saved` in percent):
    /// every number below is in its unit.
    pub measure: Measure,
    pub filter: FilterEcho,
    pub counts: CountsReport,
    /// One entry per group, in the game's order; groups without trials have n = 0.
    pub levels: Vec<LevelReport>,
    /// Whether the cutoff cuts the groups' wins alike.
    pub cutoff_check: CutoffCheck,
    pub anova: Option<AnovaReport>,
    pub welch: Option<WelchReport>,
    pub kruskal_wallis: Option<KruskalReport>,
    /// Numeric parameters: the result against the parameter value.
    pub trend: Option<TrendReport>,
    /// Every trial people started here, per group, by how it ended, and whether finishing
    /// depends on the group; `None` for imported or the controller's trials (no starts).
    pub attrition: Option<AttritionReport>,
    /// The planner's reference file behind each group's `planner`, where the server has one
    /// for this definition (`super::reference`); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference: Option<ReferenceEcho>,
    /// Trials analysed: (parameter value, result, how many) for numeric
    /// parameters, for the scatter plot. Not serialised (the downloads have every trial).
    #[serde(skip)]
    pub points: Vec<(f64, f64, u64)>,
}

impl ResultsReport {
    /// The planner's reference beside the groups (`super::reference::References::beside`).
    pub fn set_reference(&mut self, beside: Beside) {
        for (level, planner) in self.levels.iter_mut().zip(beside.per_level) {
            level.planner = planner;
        }
        self.reference = Some(beside.echo);
    }
}

/// The filter the numbers are for, as the API echoes it.
#[derive(Debug, Serialize)]
pub struct FilterEcho {
    pub cutoff_seconds: f64,
    pub from: Option<String>,
    pub to: Option<String>,
    pub source: &'static str,
    pub mine: bool,
    /// `first`: each participant's first verified trial per level; `all`: every one.
    pub trials: &'static str,
    pub bins: Option<Vec<u32>>,
}

#[derive(Debug, Serialize)]
pub struct CountsReport {
    /// Won trials (analysed + excluded).
    pub completed: u64,
    pub abandoned: u64,
    /// Won trials slower than the cutoff, left out of every statistic.
    pub excluded: u64,
    pub analysed: u64,
    pub live: u64,
    pub imported: u64,
    /// The automatic controller's trials (only with `source=ai`).
    pub ai: u64,
    /// Trials awaiting replay verification, and rejected by it: in no statistic.
    pub pending: u64,
    pub rejected: u64,
}

#[derive(Debug, Serialize)]
pub struct LevelReport {
    pub label: String,
    /// Trials with a result within the cutoff: the ones the statistics below describe.
    pub n: u64,
    /// Won trials slower than the cutoff, and their share of the group's wins.
    pub excluded: u64,
    pub excluded_share: Option<f64>,
    pub mean: Option<f64>,
    pub sd: Option<f64>,
    pub median: Option<f64>,
    pub q1: Option<f64>,
    pub q3: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// 95 % confidence interval of the mean (Student's t), when n ≥ 2.
    pub ci95: Option<[f64; 2]>,
    /// Replays of the group's trials counted here (`crate::analysis::exemplars`): the best,
    /// median and worst result, a typical abandoned trial; filled in after [`build`].
    pub exemplars: Vec<Exemplar>,
    /// The planner's best times at this group's levels and the group's median over theirs;
    /// absent without a reference (filled in by `ResultsReport::set_reference`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub planner: Option<LevelReference>,
}

#[derive(Debug, Serialize)]
pub struct AnovaRowReport {
    pub ss: f64,
    pub df: u64,
    pub ms: Option<f64>,
}

#[derive(Debug, Serialize)]
pub struct AnovaReport {
    pub between: AnovaRowReport,
    pub within: AnovaRowReport,
    pub total: AnovaRowReport,
    pub f: f64,
    pub p: f64,
    pub eta_squared: f64,
}

#[derive(Debug, Serialize)]
pub struct WelchReport {
    pub f: f64,
    pub df1: f64,
    pub df2: f64,
    pub p: f64,
    /// Groups with n ≥ 2 and some spread (the others cannot be weighted).
    pub groups_used: usize,
}

#[derive(Debug, Serialize)]
pub struct KruskalReport {
    pub h: f64,
    pub df: u64,
    pub p: f64,
}

#[derive(Debug, Serialize)]
pub struct FitReport {
    /// Result = c0 + c1·x (+ c2·x²), in the measure's unit: constant term first.
    pub coefficients: Vec<f64>,
    pub r_squared: f64,
}

#[derive(Debug, Serialize)]
pub struct TrendReport {
    pub linear: Option<FitReport>,
    pub quadratic: Option<FitReport>,
}

/// Builds the report from the counts, the trials with a result given as (parameter value,
/// result key, how many), wins slower than the cutoff too, and the attrition table.
pub fn build<'a>(
    game: &'static GameDefinition,
    filter: &ResultsFilter,
    counts: Counts,
    won: impl IntoIterator<Item = (&'a ParameterValue, i64, u64)>,
    attrition: Option<AttritionReport>,
) -> ResultsReport {
    let levels = Levels::of(game, filter.bins.as_deref());
    let measure = game.measure;
    let cutoff = cutoff_key(measure, filter);
    let result = |key: i64| measure.value_of(key);
    let mut per_level: Vec<HashMap<i64, u64>> = vec![HashMap::new(); levels.len()];
    let mut excluded = vec![0u64; levels.len()];
    let mut points = Vec::new();
    let mut per_x: BTreeMap<u32, TickSums> = BTreeMap::new();
    for (value, ticks, n) in won {
        let Some(index) = levels.index_of(value) else {
            continue;
        };
        if ticks > cutoff {
            excluded[index] += n;
            continue;
        }
        *per_level[index].entry(ticks).or_default() += n;
        if let ParameterValue::Integer(x) = value {
            points.push((f64::from(*x), result(ticks), n));
            per_x.entry(*x).or_default().add(ticks, n);
        }
    }
    let tallies: Vec<Tally> = per_level
        .into_iter()
        .map(|counts| Tally::from_counts(counts.into_iter().map(|(key, n)| (result(key), n))))
        .collect();
    let level_reports: Vec<LevelReport> = tallies
        .iter()
        .enumerate()
        .map(|(i, t)| level_report(levels.label(i), t, excluded[i]))
        .collect();
    let cutoff_check = cutoff::check(
        &level_reports
            .iter()
            .map(|l| GroupWins {
                label: &l.label,
                analysed: l.n,
                excluded: l.excluded,
            })
            .collect::<Vec<_>>(),
    );
    let trend = levels.is_numeric().then(|| TrendReport {
        linear: fit(&per_x, 1, measure.key_scale()),
        quadratic: fit(&per_x, 2, measure.key_scale()),
    });
    ResultsReport {
        game: game.name,
        title: game.title,
        parameter_label: game.parameter_label,
        measure,
        filter: FilterEcho {
            cutoff_seconds: filter.cutoff_seconds,
            from: filter.from.clone(),
            to: filter.to.clone(),
            source: filter.origin.name(),
            mine: filter.mine,
            trials: filter.counted.name(),
            bins: match &levels {
                Levels::Bins(edges) => Some(edges.clone()),
                _ => None,
            },
        },
        counts: CountsReport {
            completed: counts.completed(),
            abandoned: counts.abandoned,
            excluded: counts.excluded,
            analysed: counts.analysed,
            live: counts.live,
            imported: counts.imported,
            ai: counts.ai,
            pending: counts.pending,
            rejected: counts.rejected,
        },
        levels: level_reports,
        cutoff_check,
        anova: stats::one_way_anova(&tallies).map(|a| AnovaReport {
            between: AnovaRowReport {
                ss: a.between.ss,
                df: a.between.df,
                ms: Some(a.between.ms),
            },
            within: AnovaRowReport {
                ss: a.within.ss,
                df: a.within.df,
                ms: Some(a.within.ms),
            },
            total: AnovaRowReport {
                ss: a.total_ss,
                df: a.total_df,
                ms: None,
            },
            f: a.f,
            p: a.p,
            eta_squared: a.eta_squared,
        }),
        welch: stats::welch_anova(&tallies).map(|w| WelchReport {
            f: w.f,
            df1: w.df1,
            df2: w.df2,
            p: w.p,
            groups_used: w.groups_used,
        }),
        kruskal_wallis: stats::kruskal_wallis(&tallies).map(|k| KruskalReport {
            h: k.h,
            df: k.df,
            p: k.p,
        }),
        trend,
        attrition,
        reference: None,
        points,
    }
}

fn level_report(label: String, tally: &Tally, excluded: u64) -> LevelReport {
    let s = stats::summarize(tally);
    LevelReport {
        label,
        n: tally.n(),
        excluded,
        excluded_share: cutoff::share(tally.n(), excluded),
        mean: s.as_ref().map(|s| s.mean),
        sd: s.as_ref().and_then(|s| s.sd),
        median: s.as_ref().map(|s| s.median),
        q1: s.as_ref().map(|s| s.q1),
        q3: s.as_ref().map(|s| s.q3),
        min: s.as_ref().map(|s| s.min),
        max: s.as_ref().map(|s| s.max),
        ci95: s.as_ref().and_then(|s| s.ci95).map(|(lo, hi)| [lo, hi]),
        exemplars: Vec::new(),
        planner: None,
    }
}

/// Exact sums of the result keys of the trials at one parameter value: the trend
/// needs only these, and integer sums do not depend on the order trials come in (so the
/// numbers are the same whichever path, cache or SQL, produced them).
#[derive(Clone, Copy, Debug, Default)]
struct TickSums {
    n: u64,
    sum: i128,
    sum_squares: i128,
}

impl TickSums {
    fn add(&mut self, ticks: i64, n: u64) {
        let (t, k) = (i128::from(ticks), i128::from(n));
        self.n += n;
        self.sum += k * t;
        self.sum_squares += k * t * t;
    }

    /// Σ (t − mean)² over these trials, in ticks², exactly up to the final division.
    fn within(&self) -> f64 {
        let n = self.n as i128;
        ((self.sum_squares * n - self.sum * self.sum) as f64) / (n as f64)
    }
}

/// The least-squares polynomial of the result against the parameter (keys divided by
/// `scale`, keys per unit). The fit of
/// the per-value means weighted by their counts has the same minimiser as the fit of every
/// trial (the within-value scatter adds a constant to the residual sum), so it is fitted on
/// those; R² is that of every trial: 1 − (within + Σ nₓ (ȳₓ − f(x))²) / total.
fn fit(per_x: &BTreeMap<u32, TickSums>, degree: usize, scale: f64) -> Option<FitReport> {
    let hz = scale;
    let means: Vec<(f64, f64, u64)> = per_x
        .iter()
        .map(|(x, s)| (f64::from(*x), s.sum as f64 / s.n as f64 / hz, s.n))
        .collect();
    let f = stats::fit_polynomial(&means, degree)?;
    let all = per_x.values().fold(TickSums::default(), |mut a, s| {
        a.n += s.n;
        a.sum += s.sum;
        a.sum_squares += s.sum_squares;
        a
    });
    let total = all.within() / (hz * hz);
    let within: f64 = per_x.values().map(|s| s.within()).sum::<f64>() / (hz * hz);
    let between_residual: f64 = means.iter().map(|(x, y, n)| *n as f64 * (y - f.eval(*x)).powi(2)).sum();
    let r_squared = if total > 0.0 {
        1.0 - (within + between_residual) / total
    } else {
        1.0
    };
    Some(FitReport {
        coefficients: f.coefficients.clone(),
        r_squared,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_trend_from_per_value_sums_is_the_trend_of_every_trial() {
        // Trials at x = 1..=9, several per value with different times (ticks).
        let mut per_x: BTreeMap<u32, TickSums> = BTreeMap::new();
        let mut every = Vec::new();
        for x in 1..=9u32 {
            for k in 0..(x % 4 + 1) {
                let ticks = i64::from(600 + 97 * x * x + 311 * k + (x * 7919 + k * 104_729) % 500);
                per_x.entry(x).or_default().add(ticks, 1);
                every.push((f64::from(x), ticks as f64 / 60.0, 1));
            }
        }
        for degree in [1, 2] {
            let ours = fit(&per_x, degree, 60.0).unwrap();
            let reference = stats::fit_polynomial(&every, degree).unwrap();
            for (a, b) in ours.coefficients.iter().zip(&reference.coefficients) {
                assert!((a - b).abs() <= 1e-9 * b.abs().max(1.0), "{a} vs {b}");
            }
            assert!((ours.r_squared - reference.r_squared).abs() < 1e-9);
        }
    }
}
