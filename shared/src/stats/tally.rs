//! A sample held as its distinct values with their counts.
//!
//! The server computes per-group frequency tables in SQL (completion times come from
//! integer ticks, so ties are the rule) and a group can hold a million trials: every
//! statistic in [`crate::stats`] works on these counts directly, exactly as on the
//! expanded sample, and never expands them.

/// A sample as distinct finite values, sorted ascending, each with a count > 0.
///
/// Why a type of its own: the invariants (sorted, merged, no zero counts, no NaN) are
/// what the statistics rely on for exact midranks and quantiles, so they are established
/// once, here, and cannot be broken from outside.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tally {
    entries: Vec<(f64, u64)>,
    n: u64,
}

impl Tally {
    /// A tally of raw observations (each counted once). Non-finite values (NaN, ±∞) are
    /// dropped: they are not times, and one of them would poison every statistic.
    pub fn from_values(values: &[f64]) -> Self {
        Self::from_counts(values.iter().map(|&v| (v, 1)))
    }

    /// A tally of `(value, count)` pairs, e.g. the rows of a SQL `GROUP BY value`. Equal
    /// values are merged (so the rows need not be unique or sorted), zero counts and
    /// non-finite values are dropped. `-0.0` and `0.0` are the same value.
    pub fn from_counts(pairs: impl IntoIterator<Item = (f64, u64)>) -> Self {
        let mut raw: Vec<(f64, u64)> = pairs.into_iter().filter(|&(v, c)| c > 0 && v.is_finite()).collect();
        // Finite values only, so partial_cmp never fails.
        raw.sort_by(|a, b| a.0.partial_cmp(&b.0).expect("finite values compare"));
        let mut entries: Vec<(f64, u64)> = Vec::with_capacity(raw.len());
        for (v, c) in raw {
            match entries.last_mut() {
                Some(last) if last.0 == v => last.1 += c,
                _ => entries.push((if v == 0.0 { 0.0 } else { v }, c)),
            }
        }
        let n = entries.iter().map(|&(_, c)| c).sum();
        Self { entries, n }
    }

    /// The number of observations (the sum of the counts), not of distinct values.
    pub fn n(&self) -> u64 {
        self.n
    }

    /// Whether the sample has no observation; most statistics are undefined then.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The number of distinct values, e.g. to tell a constant sample (one distinct value).
    pub fn distinct(&self) -> usize {
        self.entries.len()
    }

    /// The `(value, count)` pairs in ascending order of value, to walk the sample without
    /// expanding it.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = (f64, u64)> + '_ {
        self.entries.iter().copied()
    }

    /// The `(value, count)` pairs as a slice, ascending by value.
    pub fn as_slice(&self) -> &[(f64, u64)] {
        &self.entries
    }

    /// The smallest value; `None` when empty.
    pub fn min(&self) -> Option<f64> {
        self.entries.first().map(|e| e.0)
    }

    /// The largest value; `None` when empty.
    pub fn max(&self) -> Option<f64> {
        self.entries.last().map(|e| e.0)
    }

    /// The value of 0-based rank `k` in the sorted expanded sample (`k < n`), found by
    /// walking the cumulative counts: what the quantiles need.
    pub(crate) fn value_at_rank(&self, k: u64) -> f64 {
        debug_assert!(k < self.n);
        let mut below = 0u64;
        for &(v, c) in &self.entries {
            below += c;
            if k < below {
                return v;
            }
        }
        self.entries.last().map_or(f64::NAN, |e| e.0)
    }

    /// All the tallies merged into one: the pooled sample (for ranks, grand statistics).
    pub fn pooled<'a>(tallies: impl IntoIterator<Item = &'a Tally>) -> Tally {
        Tally::from_counts(tallies.into_iter().flat_map(|t| t.iter()))
    }
}

impl<'a> IntoIterator for &'a Tally {
    type Item = (f64, u64);
    type IntoIter = std::iter::Copied<std::slice::Iter<'a, (f64, u64)>>;

    /// Iterates the `(value, count)` pairs, ascending by value.
    fn into_iter(self) -> Self::IntoIter {
        self.entries.iter().copied()
    }
}

impl FromIterator<(f64, u64)> for Tally {
    /// Same as [`Tally::from_counts`].
    fn from_iter<I: IntoIterator<Item = (f64, u64)>>(iter: I) -> Self {
        Tally::from_counts(iter)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merges_sorts_and_drops() {
        let t = Tally::from_counts([
            (3.0, 2),
            (1.0, 1),
            (3.0, 5),
            (2.0, 0),
            (f64::NAN, 4),
            (-0.0, 1),
            (0.0, 2),
        ]);
        assert_eq!(t.as_slice(), &[(0.0, 3), (1.0, 1), (3.0, 7)]);
        assert_eq!(t.n(), 11);
        assert_eq!(t.distinct(), 3);
        assert_eq!((t.min(), t.max()), (Some(0.0), Some(3.0)));
        assert!(t.as_slice()[0].0.is_sign_positive());
    }

    #[test]
    fn from_values_counts_each_once() {
        let t = Tally::from_values(&[2.5, 1.0, 2.5, f64::INFINITY]);
        assert_eq!(t.as_slice(), &[(1.0, 1), (2.5, 2)]);
        assert_eq!(t.iter().len(), 2);
    }

    #[test]
    fn empty() {
        let t = Tally::from_values(&[]);
        assert!(t.is_empty());
        assert_eq!(t.n(), 0);
        assert_eq!(t.min(), None);
        assert_eq!(Tally::from_counts([(1.0, 0)]), Tally::default());
    }

    #[test]
    fn rank_lookup_and_pooling() {
        let t = Tally::from_counts([(1.0, 2), (5.0, 3)]);
        let by_rank: Vec<f64> = (0..5).map(|k| t.value_at_rank(k)).collect();
        assert_eq!(by_rank, [1.0, 1.0, 5.0, 5.0, 5.0]);
        let p = Tally::pooled([&t, &Tally::from_values(&[5.0, 2.0])]);
        assert_eq!(p.as_slice(), &[(1.0, 2), (2.0, 1), (5.0, 4)]);
    }
}
