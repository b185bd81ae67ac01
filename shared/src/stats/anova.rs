//! Classical one-way analysis of variance (Fisher's F test, equal variances assumed),
//! with the full table a results page shows.

use statrs::distribution::{ContinuousCDF, FisherSnedecor};

use super::moments::{sum, Moments};
use super::tally::Tally;

/// One row of an ANOVA table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnovaRow {
    /// Sum of squares.
    pub ss: f64,
    /// Degrees of freedom.
    pub df: u64,
    /// Mean square, ss / df.
    pub ms: f64,
}

/// The one-way ANOVA table: between groups (the effect), within groups (the error) and
/// the total, with F, its p-value and the effect size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnovaTable {
    /// Between groups: Σ nᵢ (meanᵢ − grand mean)², df = k − 1.
    pub between: AnovaRow,
    /// Within groups: Σᵢ Σ (x − meanᵢ)², df = N − k.
    pub within: AnovaRow,
    /// Total sum of squares, between.ss + within.ss (so the table adds up on the page).
    pub total_ss: f64,
    /// Total degrees of freedom, N − 1.
    pub total_df: u64,
    /// F = between.ms / within.ms; `+∞` when within.ss is 0 and between.ss is not.
    pub f: f64,
    /// P(F(k − 1, N − k) ≥ f), from the F distribution's survival function; 0 when f = ∞.
    pub p: f64,
    /// η² = between.ss / total_ss: the share of the variance explained by the groups.
    pub eta_squared: f64,
}

/// One-way ANOVA of the groups; empty groups are ignored (a condition nobody played).
///
/// `None` when the test is undefined: fewer than two non-empty groups, no within-group
/// degree of freedom (every group has one observation), or no variation at all (every
/// value equal, F = 0/0). When the groups are constant but differ from each other
/// (within.ss = 0 < between.ss) the table is returned with `f = +∞` and `p = 0`: the
/// groups are perfectly separated, which is a result, not a failure (scipy.stats.f_oneway
/// does the same). Note that `+∞` has no JSON representation (serde_json writes `null`).
pub fn one_way_anova(groups: &[Tally]) -> Option<AnovaTable> {
    let moments: Vec<Moments> = groups.iter().filter_map(Moments::of).collect();
    let k = moments.len() as u64;
    let n: u64 = moments.iter().map(|m| m.n).sum();
    if k < 2 || n <= k {
        return None;
    }
    let grand = grand_mean(&moments);
    let ss_between = sum(moments.iter().map(|m| m.n as f64 * (m.mean - grand) * (m.mean - grand)));
    let ss_within = sum(moments.iter().map(|m| m.ss));
    let total_ss = ss_between + ss_within;
    if total_ss == 0.0 {
        return None;
    }
    let (df_b, df_w) = (k - 1, n - k);
    let between = AnovaRow {
        ss: ss_between,
        df: df_b,
        ms: ss_between / df_b as f64,
    };
    let within = AnovaRow {
        ss: ss_within,
        df: df_w,
        ms: ss_within / df_w as f64,
    };
    let (f, p) = if ss_within == 0.0 {
        (f64::INFINITY, 0.0)
    } else {
        let f = between.ms / within.ms;
        (f, f_survival(f, df_b as f64, df_w as f64)?)
    };
    Some(AnovaTable {
        between,
        within,
        total_ss,
        total_df: n - 1,
        f,
        p,
        eta_squared: ss_between / total_ss,
    })
}

/// The mean of the pooled sample from the group moments, kept within the group means so
/// that equal group means give exactly that mean (and a between-groups ss of exactly 0).
fn grand_mean(moments: &[Moments]) -> f64 {
    let n: f64 = moments.iter().map(|m| m.n as f64).sum();
    let lo = moments.iter().map(|m| m.mean).fold(f64::INFINITY, f64::min);
    let hi = moments.iter().map(|m| m.mean).fold(f64::NEG_INFINITY, f64::max);
    (sum(moments.iter().map(|m| m.n as f64 * m.mean)) / n).clamp(lo, hi)
}

/// P(X ≥ f) for X ~ F(df1, df2), by the survival function (not 1 − cdf, which would
/// round every p below 1e-16 to 0). `None` for invalid degrees of freedom.
pub(crate) fn f_survival(f: f64, df1: f64, df2: f64) -> Option<f64> {
    let dist = FisherSnedecor::new(df1, df2).ok()?;
    Some(dist.sf(f).clamp(0.0, 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(v: &[f64]) -> Tally {
        Tally::from_values(v)
    }

    #[test]
    fn undefined_cases() {
        assert_eq!(one_way_anova(&[]), None);
        assert_eq!(one_way_anova(&[t(&[1.0, 2.0, 3.0])]), None, "single group");
        assert_eq!(one_way_anova(&[t(&[1.0, 2.0]), t(&[])]), None, "one non-empty group");
        assert_eq!(one_way_anova(&[t(&[1.0]), t(&[2.0]), t(&[5.0])]), None, "no within df");
        assert_eq!(one_way_anova(&[t(&[2.0, 2.0]), t(&[2.0])]), None, "all equal");
    }

    #[test]
    fn constant_groups_that_differ() {
        let a = one_way_anova(&[Tally::from_counts([(0.1, 3)]), Tally::from_counts([(0.2, 2)])]).unwrap();
        assert_eq!((a.f, a.p, a.within.ss, a.eta_squared), (f64::INFINITY, 0.0, 0.0, 1.0));
        assert_eq!((a.between.df, a.within.df, a.total_df), (1, 3, 4));
    }

    #[test]
    fn equal_means_give_f_zero() {
        let a = one_way_anova(&[t(&[1.0, 3.0]), t(&[0.0, 2.0, 4.0])]).unwrap();
        assert_eq!((a.between.ss, a.f, a.p), (0.0, 0.0, 1.0));
    }

    #[test]
    fn group_of_one_counts_in_between_only() {
        // Groups {1,2,3} and {5}: grand 2.75, ssb = 3·0.75² + 2.25² = 6.75, ssw = 2.
        let a = one_way_anova(&[t(&[1.0, 2.0, 3.0]), t(&[5.0])]).unwrap();
        assert!((a.between.ss - 6.75).abs() < 1e-12 && (a.within.ss - 2.0).abs() < 1e-12);
        assert!((a.f - 6.75).abs() < 1e-12);
        assert_eq!((a.between.df, a.within.df), (1, 2));
    }

    #[test]
    fn counts_equal_expanded_values() {
        let counted = [
            Tally::from_counts([(1.0, 2), (2.0, 1)]),
            Tally::from_counts([(2.0, 1), (4.0, 3)]),
        ];
        let expanded = [t(&[1.0, 1.0, 2.0]), t(&[2.0, 4.0, 4.0, 4.0])];
        assert_eq!(one_way_anova(&counted), one_way_anova(&expanded));
    }
}
