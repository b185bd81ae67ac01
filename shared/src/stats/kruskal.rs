//! The Kruskal–Wallis H test: the rank-based one-way test, for completion times whose
//! distributions are skewed and heavy-tailed rather than normal.

use statrs::distribution::{ChiSquared, ContinuousCDF};

use super::moments::sum;
use super::tally::Tally;

/// The result of the Kruskal–Wallis test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KruskalWallis {
    /// The tie-corrected H statistic.
    pub h: f64,
    /// Degrees of freedom, k − 1 for the k non-empty groups.
    pub df: u64,
    /// P(χ²(df) ≥ h), from the chi-squared survival function (the usual large-sample
    /// approximation, as scipy.stats.kruskal).
    pub p: f64,
}

/// The Kruskal–Wallis test of the groups, tie-corrected as scipy.stats.kruskal; empty
/// groups are ignored, a group of one takes part.
///
/// Each distinct value of the pooled sample gets its midrank (the mean of the ranks its
/// ties occupy), so the result is exactly that of ranking the expanded sample:
/// H = 12 / (N (N + 1)) Σ nᵢ (R̄ᵢ − (N + 1)/2)², divided by the tie correction
/// C = 1 − Σ (t³ − t) / (N³ − N) over the tie counts t (the centred form of H avoids the
/// cancellation of 12/(N(N+1)) Σ Rᵢ²/nᵢ − 3(N + 1) when N is large).
///
/// `None` when fewer than two groups are non-empty or when every value is equal (C = 0:
/// nothing to rank).
pub fn kruskal_wallis(groups: &[Tally]) -> Option<KruskalWallis> {
    let groups: Vec<&Tally> = groups.iter().filter(|g| !g.is_empty()).collect();
    if groups.len() < 2 {
        return None;
    }
    let pooled = Tally::pooled(groups.iter().copied());
    if pooled.distinct() < 2 {
        return None;
    }
    let n = pooled.n();
    // Midranks (1-based) of the pooled distinct values, and the exact tie sum Σ (t³ − t).
    let mut midranks = Vec::with_capacity(pooled.distinct());
    let mut below = 0u64;
    let mut ties = 0u128;
    for (_, t) in pooled.iter() {
        midranks.push(below as f64 + (t as f64 + 1.0) / 2.0);
        below += t;
        let t = t as u128;
        ties += t * t * t - t;
    }
    let nf = n as f64;
    let centre = (nf + 1.0) / 2.0;
    let spread = sum(groups.iter().map(|g| {
        let rank_sum = sum(g.iter().map(|(v, c)| c as f64 * midrank_of(&pooled, &midranks, v)));
        let d = rank_sum / g.n() as f64 - centre;
        g.n() as f64 * d * d
    }));
    let nn = n as u128;
    let correction = 1.0 - ties as f64 / (nn * nn * nn - nn) as f64;
    let h = 12.0 / (nf * (nf + 1.0)) * spread / correction;
    let df = groups.len() as u64 - 1;
    let p = ChiSquared::new(df as f64).ok()?.sf(h).clamp(0.0, 1.0);
    Some(KruskalWallis { h, df, p })
}

/// The midrank of `v`, a value of the pooled tally (binary search: the pooled values are
/// sorted and every group value is among them).
fn midrank_of(pooled: &Tally, midranks: &[f64], v: f64) -> f64 {
    let i = pooled
        .as_slice()
        .binary_search_by(|e| e.0.partial_cmp(&v).expect("finite values compare"))
        .expect("every group value is in the pooled sample");
    midranks[i]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(v: &[f64]) -> Tally {
        Tally::from_values(v)
    }

    #[test]
    fn undefined_cases() {
        assert_eq!(kruskal_wallis(&[]), None);
        assert_eq!(kruskal_wallis(&[t(&[1.0, 2.0])]), None, "single group");
        assert_eq!(kruskal_wallis(&[t(&[1.0, 2.0]), t(&[])]), None, "one non-empty group");
        assert_eq!(kruskal_wallis(&[t(&[2.0, 2.0]), t(&[2.0])]), None, "all equal");
    }

    #[test]
    fn group_of_one() {
        // scipy.stats.kruskal([1, 2, 3], [5]) = (1.8, 0.17971249487899588).
        let k = kruskal_wallis(&[t(&[1.0, 2.0, 3.0]), t(&[5.0])]).unwrap();
        assert!((k.h - 1.8).abs() < 1e-12);
        assert!((k.p - 0.179_712_494_878_995_88).abs() < 1e-9);
        assert_eq!(k.df, 1);
    }

    #[test]
    fn groups_of_one_each() {
        // Ranks 1, 2, 3 in three groups of one: H = 12/(3·4)·(1 + 0 + 1) = 2.
        let k = kruskal_wallis(&[t(&[1.0]), t(&[2.0]), t(&[3.0])]).unwrap();
        assert!((k.h - 2.0).abs() < 1e-12);
        assert_eq!(k.df, 2);
    }

    #[test]
    fn counts_equal_expanded_values() {
        let counted = [
            Tally::from_counts([(1.0, 2), (2.0, 1)]),
            Tally::from_counts([(2.0, 1), (4.0, 3)]),
        ];
        let expanded = [t(&[1.0, 1.0, 2.0]), t(&[2.0, 4.0, 4.0, 4.0])];
        let (a, b) = (kruskal_wallis(&counted).unwrap(), kruskal_wallis(&expanded).unwrap());
        assert_eq!(a, b);
    }
}
