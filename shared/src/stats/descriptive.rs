//! Per-group descriptive statistics for the results pages: centre, spread, quartiles and
//! a 95 % confidence interval of the mean.

use statrs::distribution::{Continuous, ContinuousCDF, Normal, StudentsT};

use super::moments::Moments;
use super::tally::Tally;

/// What a results page shows for one group of trials.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Number of observations.
    pub n: u64,
    /// Arithmetic mean.
    pub mean: f64,
    /// Sample standard deviation (divisor n − 1); `None` when n < 2, where it is undefined.
    pub sd: Option<f64>,
    /// Median (the 50 % quantile, same interpolation as the quartiles).
    pub median: f64,
    /// First quartile, by linear interpolation (numpy's default, R's type 7).
    pub q1: f64,
    /// Third quartile, by linear interpolation (numpy's default, R's type 7).
    pub q3: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// 95 % confidence interval of the mean, mean ± t(0.975, n − 1) · sd / √n; `None` when
    /// n < 2. A constant sample of n ≥ 2 gets the degenerate interval (mean, mean).
    pub ci95: Option<(f64, f64)>,
}

/// The summary of a sample; `None` when it is empty.
pub fn summarize(t: &Tally) -> Option<Summary> {
    let m = Moments::of(t)?;
    let sd = m.variance().map(f64::sqrt);
    let ci95 = sd.and_then(|sd| {
        let half = t_quantile_975(m.n - 1)? * sd / (m.n as f64).sqrt();
        Some((m.mean - half, m.mean + half))
    });
    Some(Summary {
        n: m.n,
        mean: m.mean,
        sd,
        median: quantile(t, 0.5)?,
        q1: quantile(t, 0.25)?,
        q3: quantile(t, 0.75)?,
        min: t.min()?,
        max: t.max()?,
        ci95,
    })
}

/// The `p` quantile (0 ≤ p ≤ 1) by linear interpolation between order statistics: with
/// h = (n − 1) p, x₍⌊h⌋₎ + (h − ⌊h⌋)(x₍⌊h⌋+1₎ − x₍⌊h⌋₎) on the 0-based sorted sample, as
/// numpy.percentile's default and R's type 7, so the pages agree with the usual tools.
/// `None` when the sample is empty or `p` is outside [0, 1].
pub fn quantile(t: &Tally, p: f64) -> Option<f64> {
    if t.is_empty() || !(0.0..=1.0).contains(&p) {
        return None;
    }
    let h = (t.n() - 1) as f64 * p;
    let lo = h.floor();
    let frac = h - lo;
    let lo = lo as u64;
    let a = t.value_at_rank(lo);
    if frac == 0.0 || lo + 1 >= t.n() {
        return Some(a);
    }
    let b = t.value_at_rank(lo + 1);
    Some(a + frac * (b - a))
}

/// t(0.975, df), the two-sided 95 % critical value of Student's t; `None` for df = 0.
///
/// Not statrs's `StudentsT::inverse_cdf`: its inverse incomplete beta loses accuracy as df
/// grows (3e-6 relative at df = 1e5, 6e-5 at 1e6, wrong at 1e7) and does not return at all
/// for df ≈ 3e7, while groups of a million trials are expected. statrs's `sf` and `pdf`
/// stay accurate, so the quantile is the root of sf(q) = 0.025 found by Newton's method
/// from the normal quantile z(0.975), which lies below it for every df. sf is decreasing
/// and convex for q > 0, so each Newton step stays below the root and the iteration
/// climbs to it monotonically: a few steps for large df, about ten for df = 1.
fn t_quantile_975(df: u64) -> Option<f64> {
    const TAIL: f64 = 0.025;
    if df == 0 {
        return None;
    }
    let dist = StudentsT::new(0.0, 1.0, df as f64).ok()?;
    let mut q = Normal::standard().inverse_cdf(1.0 - TAIL);
    for _ in 0..100 {
        let step = (dist.sf(q) - TAIL) / dist.pdf(q);
        if !step.is_finite() || step <= 0.0 {
            break;
        }
        q += step;
        if step <= 4.0 * f64::EPSILON * q {
            break;
        }
    }
    Some(q)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_is_none() {
        assert_eq!(summarize(&Tally::default()), None);
        assert_eq!(quantile(&Tally::default(), 0.5), None);
    }

    #[test]
    fn single_value() {
        let s = summarize(&Tally::from_values(&[7.25])).unwrap();
        assert_eq!(
            (s.n, s.mean, s.median, s.q1, s.q3, s.min, s.max),
            (1, 7.25, 7.25, 7.25, 7.25, 7.25, 7.25)
        );
        assert_eq!((s.sd, s.ci95), (None, None));
    }

    #[test]
    fn all_equal() {
        let s = summarize(&Tally::from_counts([(0.1, 1000)])).unwrap();
        assert_eq!((s.mean, s.sd, s.ci95), (0.1, Some(0.0), Some((0.1, 0.1))));
        assert_eq!((s.q1, s.median, s.q3), (0.1, 0.1, 0.1));
    }

    #[test]
    fn type7_quartiles_with_ties() {
        // Expanded: 1 2 2 3 3 3 10; h(q1) = 1.5, h(q3) = 4.5.
        let t = Tally::from_counts([(3.0, 3), (1.0, 1), (2.0, 2), (10.0, 1)]);
        let s = summarize(&t).unwrap();
        assert_eq!((s.q1, s.median, s.q3), (2.0, 3.0, 3.0));
        assert!(
            (quantile(&t, 0.9).unwrap() - (3.0 + 0.4 * 7.0)).abs() < 1e-12,
            "h = 5.4"
        );
        assert_eq!((quantile(&t, 0.0), quantile(&t, 1.0)), (Some(1.0), Some(10.0)));
        assert_eq!(quantile(&t, 1.5), None);
    }

    #[test]
    fn t_quantile_matches_scipy_at_any_df() {
        // scipy.stats.t.ppf(0.975, df); the tolerance follows the accuracy of statrs's sf,
        // which degrades slowly with df (2e-9 relative at df = 1e8).
        let want = [
            (1, 12.706204736174694, 1e-12),
            (2, 4.302652729749462, 1e-12),
            (4, 2.7764451051977934, 1e-12),
            (30, 2.0422724563012378, 1e-12),
            (100_000, 1.9599877075346095, 1e-10),
            (349_999, 1.9599707625002611, 1e-10),
            (1_000_000, 1.959966356814107, 1e-10),
            (100_000_000, 1.9599640082627663, 1e-8),
        ];
        for (df, q, tol) in want {
            let got = t_quantile_975(df).unwrap();
            assert!((got - q).abs() <= tol * q, "df {df}: {got} vs {q}");
        }
        assert_eq!(t_quantile_975(0), None);
    }

    #[test]
    fn two_values_ci() {
        // 1 and 3: mean 2, sd √2, half-width t(0.975, 1) · √2 / √2 = 12.7062…
        let s = summarize(&Tally::from_values(&[1.0, 3.0])).unwrap();
        let (lo, hi) = s.ci95.unwrap();
        assert!((s.sd.unwrap() - 2f64.sqrt()).abs() < 1e-15);
        assert!((hi - 2.0 - 12.706204736174707).abs() < 1e-6, "{hi}");
        assert!((lo + hi - 4.0).abs() < 1e-12);
    }
}
