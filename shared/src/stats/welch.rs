//! Welch's heteroscedastic one-way ANOVA (Welch 1951): the F test that does not assume
//! equal variances, which completion times of different conditions rarely have.

use super::anova::f_survival;
use super::moments::{sum, Moments};
use super::tally::Tally;

/// The result of Welch's test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WelchAnova {
    /// Welch's F statistic.
    pub f: f64,
    /// Numerator degrees of freedom, k − 1 for the k groups used (integer-valued).
    pub df1: f64,
    /// Denominator degrees of freedom, (k² − 1) / (3 Σ (1 − wᵢ/W)² / (nᵢ − 1)), not integer.
    pub df2: f64,
    /// P(F(df1, df2) ≥ f), from the F distribution's survival function.
    pub p: f64,
    /// How many groups entered the test (those with n ≥ 2 and a non-zero variance), so the
    /// page can say that some were left out.
    pub groups_used: usize,
}

/// Welch's ANOVA of the groups.
///
/// Each group is weighted by wᵢ = nᵢ / sᵢ²; a group with fewer than two observations or
/// zero variance cannot carry such a weight and is excluded ([`WelchAnova::groups_used`]
/// tells how many remained; empty groups are excluded too). `None` when fewer than two
/// groups remain.
///
/// With W = Σ wᵢ, m = Σ wᵢ meanᵢ / W, A = Σ wᵢ (meanᵢ − m)² / (k − 1) and
/// T = Σ (1 − wᵢ/W)² / (nᵢ − 1): F = A / (1 + 2 (k − 2) T / (k² − 1)),
/// df1 = k − 1, df2 = (k² − 1) / (3 T).
pub fn welch_anova(groups: &[Tally]) -> Option<WelchAnova> {
    let usable: Vec<(Moments, f64)> = groups
        .iter()
        .filter_map(Moments::of)
        .filter_map(|m| m.variance().filter(|&v| v > 0.0).map(|v| (m, v)))
        .collect();
    let k = usable.len();
    if k < 2 {
        return None;
    }
    let w: Vec<f64> = usable.iter().map(|(m, v)| m.n as f64 / v).collect();
    let big_w = sum(w.iter().copied());
    let mean_w = sum(usable.iter().zip(&w).map(|((m, _), wi)| wi * m.mean)) / big_w;
    let kf = k as f64;
    let a = sum(usable
        .iter()
        .zip(&w)
        .map(|((m, _), wi)| wi * (m.mean - mean_w) * (m.mean - mean_w)))
        / (kf - 1.0);
    let t = sum(usable.iter().zip(&w).map(|((m, _), wi)| {
        let r = 1.0 - wi / big_w;
        r * r / (m.n - 1) as f64
    }));
    let f = a / (1.0 + 2.0 * (kf - 2.0) * t / (kf * kf - 1.0));
    let (df1, df2) = (kf - 1.0, (kf * kf - 1.0) / (3.0 * t));
    Some(WelchAnova {
        f,
        df1,
        df2,
        p: f_survival(f, df1, df2)?,
        groups_used: k,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(v: &[f64]) -> Tally {
        Tally::from_values(v)
    }

    #[test]
    fn too_few_usable_groups() {
        assert_eq!(welch_anova(&[]), None);
        assert_eq!(welch_anova(&[t(&[1.0, 2.0, 4.0])]), None, "single group");
        assert_eq!(welch_anova(&[t(&[1.0, 2.0, 4.0]), t(&[3.0])]), None, "n = 1 group");
        assert_eq!(
            welch_anova(&[t(&[1.0, 2.0, 4.0]), t(&[3.0, 3.0])]),
            None,
            "zero-variance group"
        );
        assert_eq!(welch_anova(&[t(&[2.0, 2.0]), t(&[2.0, 2.0, 2.0])]), None, "all equal");
    }

    #[test]
    fn excluded_groups_are_reported() {
        let groups = [
            t(&[1.0, 2.0, 4.0]),
            t(&[9.0]),
            t(&[]),
            t(&[5.0, 5.0]),
            t(&[3.0, 6.0, 7.0]),
        ];
        let w = welch_anova(&groups).unwrap();
        assert_eq!(w.groups_used, 2);
        assert_eq!(w.df1, 1.0);
        assert_eq!(Some(w), welch_anova(&[t(&[1.0, 2.0, 4.0]), t(&[3.0, 6.0, 7.0])]));
    }

    #[test]
    fn two_groups_is_welch_t_squared() {
        // For k = 2 Welch's F is the square of Welch's t and df2 the Welch–Satterthwaite df.
        let (a, b) = ([1.0, 2.0, 4.0, 5.0], [3.0, 6.0, 7.0]);
        let w = welch_anova(&[t(&a), t(&b)]).unwrap();
        let (va, vb): (f64, f64) = (10.0 / 3.0 / 4.0, 13.0 / 3.0 / 3.0); // s²/n
        let tt = (3.0 - 16.0 / 3.0) / (va + vb).sqrt();
        let df = (va + vb).powi(2) / (va * va / 3.0 + vb * vb / 2.0);
        assert!((w.f - tt * tt).abs() < 1e-12, "{} vs {}", w.f, tt * tt);
        assert!((w.df2 - df).abs() < 1e-12, "{} vs {df}", w.df2);
    }
}
