//! Mean and sum of squared deviations of a tally: the building block shared by the
//! summaries and the three tests, computed once, carefully, in one place.

use super::tally::Tally;

/// Count, mean and sum of squared deviations from the mean of one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Moments {
    pub n: u64,
    pub mean: f64,
    /// Σ count · (value − mean)².
    pub ss: f64,
}

impl Moments {
    /// The moments of `t`; `None` when empty.
    ///
    /// Two passes (mean first, then deviations from it), the mean refined by the mean
    /// deviation of the first pass (the "corrected two-pass" algorithm), sums compensated
    /// (Neumaier). A sample of one distinct value gets that value as its mean and exactly
    /// zero `ss`, so a constant group is recognised as such and not as a tiny variance
    /// left over from rounding (0.1 + 0.1 + 0.1 ≠ 0.3).
    pub fn of(t: &Tally) -> Option<Self> {
        let (lo, hi) = (t.min()?, t.max()?);
        let n = t.n();
        if lo == hi {
            return Some(Self { n, mean: lo, ss: 0.0 });
        }
        let nf = n as f64;
        let mean0 = sum(t.iter().map(|(v, c)| c as f64 * v)) / nf;
        let mean = (mean0 + sum(t.iter().map(|(v, c)| c as f64 * (v - mean0))) / nf).clamp(lo, hi);
        let dev = sum(t.iter().map(|(v, c)| c as f64 * (v - mean)));
        let ss = sum(t.iter().map(|(v, c)| c as f64 * (v - mean) * (v - mean))) - dev * dev / nf;
        Some(Self {
            n,
            mean,
            ss: ss.max(0.0),
        })
    }

    /// The sample variance ss / (n − 1); `None` for fewer than two observations.
    pub fn variance(&self) -> Option<f64> {
        (self.n >= 2).then(|| self.ss / (self.n - 1) as f64)
    }
}

/// A compensated (Neumaier) sum: the statistics add up to a few thousand terms of very
/// different sizes, and this keeps the result correct to about one rounding.
pub(crate) fn sum(terms: impl IntoIterator<Item = f64>) -> f64 {
    let (mut s, mut comp) = (0.0f64, 0.0f64);
    for x in terms {
        let t = s + x;
        comp += if s.abs() >= x.abs() { (s - t) + x } else { (x - t) + s };
        s = t;
    }
    s + comp
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_sample_has_zero_ss() {
        let m = Moments::of(&Tally::from_counts([(0.1, 3)])).unwrap();
        assert_eq!((m.n, m.mean, m.ss), (3, 0.1, 0.0));
        assert_eq!(m.variance(), Some(0.0));
    }

    #[test]
    fn far_from_origin() {
        // Variance 1 around 1e9: the one-pass formula would lose every digit.
        let m = Moments::of(&Tally::from_values(&[1e9 - 1.0, 1e9, 1e9 + 1.0])).unwrap();
        assert_eq!(m.mean, 1e9);
        assert_eq!(m.variance(), Some(1.0));
    }

    #[test]
    fn empty_and_single() {
        assert_eq!(Moments::of(&Tally::default()), None);
        assert_eq!(Moments::of(&Tally::from_values(&[4.0])).unwrap().variance(), None);
    }

    #[test]
    fn compensated_sum() {
        assert_eq!(sum([1e16, 1.0, -1e16]), 1.0);
    }
}
