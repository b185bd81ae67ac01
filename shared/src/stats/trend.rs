//! Least-squares polynomial trends (linear, quadratic) of an outcome against a numeric
//! condition, e.g. completion time against the number of robots (1..500) or the noise level.

use super::moments::sum;

/// A fitted polynomial y ≈ Σⱼ cⱼ xʲ (cⱼ = `coefficients[j]`) with its goodness of fit.
#[derive(Clone, Debug, PartialEq)]
pub struct PolynomialFit {
    /// Coefficients in powers of the raw x, constant term first (numpy.polyfit's reversed).
    pub coefficients: Vec<f64>,
    /// Coefficient of determination 1 − SS_res / SS_tot over the weighted points. When
    /// every y is equal SS_tot is 0 and the (then exact) fit reports 1.0, the convention of
    /// scikit-learn's r2_score, so the value is always finite.
    pub r_squared: f64,
    /// Number of observations: the sum of the counts.
    pub n: u64,
}

impl PolynomialFit {
    /// The fitted value at `x` (Horner's scheme), to draw the trend line.
    pub fn eval(&self, x: f64) -> f64 {
        self.coefficients.iter().rev().fold(0.0, |acc, &c| acc * x + c)
    }

    /// The degree of the polynomial (number of coefficients − 1).
    pub fn degree(&self) -> usize {
        self.coefficients.len().saturating_sub(1)
    }
}

/// Weighted least-squares fit of a polynomial of `degree` to `(x, y, count)` points, where
/// `count` is how many trials share that x and y: the result equals ordinary least
/// squares on the expanded points, without expanding them. Points with a zero count or a
/// non-finite coordinate are ignored.
///
/// `None` when there are fewer distinct x than `degree + 1` (the polynomial is not
/// determined). Meant for degrees 1 and 2 (any small degree works).
///
/// Numerics: x is centred on its weighted mean and scaled to [−1, 1] before the fit, the
/// least-squares problem is solved by a Householder QR of the √count-weighted design
/// matrix (no normal equations, whose condition number is the square of the design's),
/// and the coefficients are then expanded back into powers of the raw x.
pub fn fit_polynomial(points: &[(f64, f64, u64)], degree: usize) -> Option<PolynomialFit> {
    let pts: Vec<(f64, f64, f64)> = points
        .iter()
        .filter(|&&(x, y, c)| c > 0 && x.is_finite() && y.is_finite())
        .map(|&(x, y, c)| (x, y, c as f64))
        .collect();
    let mut xs: Vec<f64> = pts.iter().map(|p| p.0).collect();
    xs.sort_by(|a, b| a.partial_cmp(b).expect("finite values compare"));
    xs.dedup();
    if xs.len() < degree + 1 {
        return None;
    }
    let n: u64 = points
        .iter()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .map(|p| p.2)
        .sum();
    let total_w = sum(pts.iter().map(|p| p.2));
    let centre = (sum(pts.iter().map(|p| p.2 * p.0)) / total_w).clamp(xs[0], xs[xs.len() - 1]);
    let scale = pts.iter().map(|p| (p.0 - centre).abs()).fold(0.0, f64::max);
    let scale = if scale > 0.0 { scale } else { 1.0 };

    // Weighted design matrix rows √c · [1, t, t², …] and right-hand side √c · y.
    let cols = degree + 1;
    let mut a: Vec<Vec<f64>> = pts
        .iter()
        .map(|&(x, _, c)| {
            let (t, w) = ((x - centre) / scale, c.sqrt());
            (0..cols).map(|j| w * t.powi(j as i32)).collect()
        })
        .collect();
    let mut b: Vec<f64> = pts.iter().map(|&(_, y, c)| c.sqrt() * y).collect();
    let beta = solve_least_squares(&mut a, &mut b, cols)?;

    let coefficients = expand_to_raw(&beta, centre, scale);
    let fitted = |x: f64| beta.iter().rev().fold(0.0, |acc, &c| acc * ((x - centre) / scale) + c);
    let mean_y = sum(pts.iter().map(|p| p.2 * p.1)) / total_w;
    let ss_res = sum(pts.iter().map(|&(x, y, c)| c * (y - fitted(x)) * (y - fitted(x))));
    let ss_tot = sum(pts.iter().map(|&(_, y, c)| c * (y - mean_y) * (y - mean_y)));
    let r_squared = if ss_tot > 0.0 { 1.0 - ss_res / ss_tot } else { 1.0 };
    Some(PolynomialFit {
        coefficients,
        r_squared,
        n,
    })
}

/// Minimises ‖A β − b‖ for the m × `cols` matrix `a` (rows) by Householder QR, in place.
/// `None` if A is rank-deficient (cannot happen with enough distinct x, kept for safety).
fn solve_least_squares(a: &mut [Vec<f64>], b: &mut [f64], cols: usize) -> Option<Vec<f64>> {
    let m = a.len();
    for k in 0..cols {
        let norm = a[k..].iter().map(|r| r[k] * r[k]).sum::<f64>().sqrt();
        if norm == 0.0 {
            return None;
        }
        let alpha = if a[k][k] > 0.0 { -norm } else { norm };
        // v = column k below the diagonal minus alpha·e_k; reflect with H = I − 2vvᵀ/vᵀv.
        let mut v: Vec<f64> = a[k..].iter().map(|r| r[k]).collect();
        v[0] -= alpha;
        let vv: f64 = v.iter().map(|x| x * x).sum();
        if vv == 0.0 {
            continue;
        }
        for j in k..cols {
            let dot: f64 = a[k..].iter().zip(&v).map(|(row, vi)| vi * row[j]).sum();
            let f = 2.0 * dot / vv;
            for (row, vi) in a[k..].iter_mut().zip(&v) {
                row[j] -= f * vi;
            }
        }
        let dot: f64 = b[k..].iter().zip(&v).map(|(bi, vi)| vi * bi).sum();
        let f = 2.0 * dot / vv;
        for (bi, vi) in b[k..].iter_mut().zip(&v) {
            *bi -= f * vi;
        }
    }
    // Back substitution on the upper-triangular R.
    let mut beta = vec![0.0; cols];
    for k in (0..cols).rev() {
        let r = a[k][k];
        if r.abs() <= f64::EPSILON * (m as f64) * a[0][0].abs() {
            return None;
        }
        let s: f64 = (k + 1..cols).map(|j| a[k][j] * beta[j]).sum();
        beta[k] = (b[k] - s) / r;
    }
    Some(beta)
}

/// Coefficients of Σ βⱼ ((x − c)/s)ʲ in powers of x: Σⱼ≥ₘ βⱼ C(j, m) (−c)ʲ⁻ᵐ / sʲ.
fn expand_to_raw(beta: &[f64], centre: f64, scale: f64) -> Vec<f64> {
    (0..beta.len())
        .map(|m| {
            sum((m..beta.len())
                .map(|j| beta[j] * binomial(j, m) * (-centre).powi((j - m) as i32) / scale.powi(j as i32)))
        })
        .collect()
}

/// C(n, k) as a float (small n only).
fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-9 * b.abs().max(1.0)
    }

    #[test]
    fn too_few_distinct_x() {
        assert_eq!(fit_polynomial(&[], 1), None);
        assert_eq!(fit_polynomial(&[(1.0, 2.0, 5), (1.0, 3.0, 2)], 1), None);
        assert_eq!(
            fit_polynomial(&[(1.0, 2.0, 1), (2.0, 3.0, 1), (3.0, 1.0, 0)], 2),
            None,
            "zero count ignored"
        );
        assert!(fit_polynomial(&[(1.0, 2.0, 1), (2.0, 3.0, 1)], 1).is_some());
    }

    #[test]
    fn exact_line_and_parabola() {
        let line: Vec<_> = (1..=500)
            .step_by(37)
            .map(|x| (x as f64, 3.0 - 0.5 * x as f64, 2))
            .collect();
        let f = fit_polynomial(&line, 1).unwrap();
        assert!(close(f.coefficients[0], 3.0) && close(f.coefficients[1], -0.5), "{f:?}");
        assert!(close(f.r_squared, 1.0));
        assert_eq!(f.n, 28);
        let parabola: Vec<_> = (1..=500)
            .step_by(50)
            .map(|x| (x as f64, 1.0 + 2.0 * x as f64 - 0.01 * (x * x) as f64, 1))
            .collect();
        let f = fit_polynomial(&parabola, 2).unwrap();
        assert!(
            close(f.coefficients[0], 1.0) && close(f.coefficients[1], 2.0) && close(f.coefficients[2], -0.01),
            "{f:?}"
        );
        assert!(close(f.eval(250.0), 1.0 + 500.0 - 625.0));
        assert_eq!(f.degree(), 2);
    }

    #[test]
    fn counts_equal_repeated_points() {
        let counted = [(1.0, 2.0, 3), (2.0, 5.0, 1), (4.0, 4.0, 2)];
        let repeated = [
            (1.0, 2.0, 1),
            (1.0, 2.0, 1),
            (1.0, 2.0, 1),
            (2.0, 5.0, 1),
            (4.0, 4.0, 1),
            (4.0, 4.0, 1),
        ];
        let (a, b) = (
            fit_polynomial(&counted, 1).unwrap(),
            fit_polynomial(&repeated, 1).unwrap(),
        );
        assert!(a.coefficients.iter().zip(&b.coefficients).all(|(x, y)| close(*x, *y)));
        assert!(close(a.r_squared, b.r_squared));
        assert_eq!(a.n, b.n);
    }

    #[test]
    fn constant_y_reports_r_squared_one() {
        let f = fit_polynomial(&[(1.0, 7.0, 1), (2.0, 7.0, 4), (3.0, 7.0, 1)], 1).unwrap();
        assert!(close(f.coefficients[0], 7.0) && f.coefficients[1].abs() < 1e-12);
        assert_eq!(f.r_squared, 1.0);
    }

    #[test]
    fn degree_zero_is_the_weighted_mean() {
        let f = fit_polynomial(&[(5.0, 1.0, 1), (5.0, 4.0, 2)], 0).unwrap();
        assert!(close(f.coefficients[0], 3.0));
        assert_eq!(f.r_squared, 0.0);
    }
}
