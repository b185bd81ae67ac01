//! Pearson's chi-square test of independence for a contingency table: the attrition table
//! of an experiment (rows = level groups, columns = how the trials ended), and whether how
//! a trial ends depends on its level group.

use std::fmt;

use statrs::distribution::{ChiSquared, ContinuousCDF};

use super::moments::sum;

/// Whether the χ² approximation behind the p-value can be trusted, by Cochran's rule
/// (Cochran 1954, "Some methods for strengthening the common χ² tests"): **no expected
/// count below 1, and at most 20 % of the cells with an expected count below 5** (counted
/// over the cells of the tested table, after empty rows and columns are dropped).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cochran {
    /// The rule holds: the p-value is a sound approximation.
    Satisfied,
    /// The rule is broken: the p-value is only indicative (sparse rows or columns should
    /// be merged, or an exact test used).
    Violated,
}

/// The result of Pearson's chi-square test of independence (no continuity correction).
///
/// Rows and columns whose counts are all zero carry no information and are dropped before
/// the test; `rows`, `columns`, `df`, `cramers_v` and the Cochran counts refer to the
/// table that remains. `expected` keeps the shape of the table given, so it can be shown
/// next to it.
#[derive(Clone, Debug, PartialEq)]
pub struct ChiSquare {
    /// X² = Σ (observed − expected)² / expected.
    pub statistic: f64,
    /// Degrees of freedom, (rows − 1)(columns − 1) of the tested table.
    pub df: u64,
    /// P(χ²(df) ≥ statistic), from the chi-squared survival function.
    pub p: f64,
    /// Expected counts under independence, rowᵢ total · columnⱼ total / N, in the shape of
    /// the table given (exactly 0 in a dropped row or column).
    pub expected: Vec<Vec<f64>>,
    /// The smallest expected count of the tested table.
    pub min_expected: f64,
    /// Cells of the tested table with an expected count below 1.
    pub cells_below_one: usize,
    /// Cells of the tested table with an expected count below 5.
    pub cells_below_five: usize,
    /// Cochran's rule on the expected counts: see [`Cochran`].
    pub cochran: Cochran,
    /// Cramér's V = √(X² / (N · (min(rows, columns) − 1))), in [0, 1].
    pub cramers_v: f64,
    /// The total count N.
    pub n: u64,
    /// Rows of the tested table (non-empty rows of the table given).
    pub rows: usize,
    /// Columns of the tested table (non-empty columns of the table given).
    pub columns: usize,
    /// Indices of the rows dropped because all their counts are zero.
    pub dropped_rows: Vec<usize>,
    /// Indices of the columns dropped because all their counts are zero.
    pub dropped_columns: Vec<usize>,
}

/// Why a table cannot be tested.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContingencyError {
    /// Row `row` has `len` cells where the first row has `expected`.
    Ragged { row: usize, len: usize, expected: usize },
    /// Fewer than two rows or fewer than two columns have a non-zero count (an empty
    /// table, a single level group, a single way of ending): nothing to compare.
    TooSmall { rows: usize, columns: usize },
    /// The counts add up to more than `u64::MAX`.
    Overflow,
}

impl fmt::Display for ContingencyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Ragged { row, len, expected } => {
                write!(
                    f,
                    "row {row} of the table has {len} cells, the first row has {expected}"
                )
            }
            Self::TooSmall { rows, columns } => write!(
                f,
                "the table has {rows} non-empty rows and {columns} non-empty columns; \
                 a chi-square test needs at least 2 of each"
            ),
            Self::Overflow => write!(f, "the counts of the table add up to more than {}", u64::MAX),
        }
    }
}

impl std::error::Error for ContingencyError {}

/// Pearson's chi-square test of independence of the rows and columns of `table` (a slice
/// of rows, e.g. `&[Vec<u64>]` or `&[[u64; 2]]`), as scipy.stats.chi2_contingency with
/// `correction=False`: no Yates continuity correction, not even for a 2 × 2 table.
///
/// All-zero rows and columns are dropped first (listed in the result). An error when the
/// rows differ in length, when fewer than two rows or two columns remain, or when the
/// total count does not fit in a `u64`.
pub fn chi_square_independence<R: AsRef<[u64]>>(table: &[R]) -> Result<ChiSquare, ContingencyError> {
    let width = table.first().map_or(0, |r| r.as_ref().len());
    for (row, r) in table.iter().enumerate() {
        let len = r.as_ref().len();
        if len != width {
            return Err(ContingencyError::Ragged {
                row,
                len,
                expected: width,
            });
        }
    }
    let mut row_totals = vec![0u64; table.len()];
    let mut column_totals = vec![0u64; width];
    for (r, total) in table.iter().zip(&mut row_totals) {
        for (&x, column) in r.as_ref().iter().zip(&mut column_totals) {
            *total = total.checked_add(x).ok_or(ContingencyError::Overflow)?;
            *column = column.checked_add(x).ok_or(ContingencyError::Overflow)?;
        }
    }
    let n = row_totals
        .iter()
        .try_fold(0u64, |acc, &t| acc.checked_add(t))
        .ok_or(ContingencyError::Overflow)?;
    let kept = |totals: &[u64]| -> Vec<usize> { (0..totals.len()).filter(|&i| totals[i] > 0).collect() };
    let dropped = |totals: &[u64]| -> Vec<usize> { (0..totals.len()).filter(|&i| totals[i] == 0).collect() };
    let (rows, columns) = (kept(&row_totals), kept(&column_totals));
    if rows.len() < 2 || columns.len() < 2 {
        return Err(ContingencyError::TooSmall {
            rows: rows.len(),
            columns: columns.len(),
        });
    }

    let nf = n as f64;
    let expected: Vec<Vec<f64>> = row_totals
        .iter()
        .map(|&r| column_totals.iter().map(|&c| r as f64 * c as f64 / nf).collect())
        .collect();
    // The cells of the tested table, as (row, column) indices into the table given.
    let tested = || rows.iter().flat_map(|&i| columns.iter().map(move |&j| (i, j)));
    let statistic = sum(tested().map(|(i, j)| {
        let d = table[i].as_ref()[j] as f64 - expected[i][j];
        d * d / expected[i][j]
    }));
    let min_expected = tested().map(|(i, j)| expected[i][j]).fold(f64::INFINITY, f64::min);

    // Cochran's counts exactly, in integers: E < k ⇔ R·C < k·N (no product overflows:
    // every total is at most N < 2⁶⁴).
    let (mut cells_below_one, mut cells_below_five) = (0, 0);
    for (i, j) in tested() {
        let rc = row_totals[i] as u128 * column_totals[j] as u128;
        cells_below_one += usize::from(rc < n as u128);
        cells_below_five += usize::from(rc < 5 * n as u128);
    }
    let cells = rows.len() * columns.len();
    let cochran = if cells_below_one == 0 && 5 * cells_below_five <= cells {
        Cochran::Satisfied
    } else {
        Cochran::Violated
    };

    let df = ((rows.len() - 1) * (columns.len() - 1)) as u64;
    let p = ChiSquared::new(df as f64)
        .expect("df ≥ 1")
        .sf(statistic)
        .clamp(0.0, 1.0);
    let k = rows.len().min(columns.len()) - 1;
    let cramers_v = (statistic / (nf * k as f64)).sqrt().min(1.0);
    Ok(ChiSquare {
        statistic,
        df,
        p,
        expected,
        min_expected,
        cells_below_one,
        cells_below_five,
        cochran,
        cramers_v,
        n,
        rows: rows.len(),
        columns: columns.len(),
        dropped_rows: dropped(&row_totals),
        dropped_columns: dropped(&column_totals),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1.0)
    }

    #[test]
    fn two_by_two_by_hand() {
        // Margins 30/70 and 40/60 of N = 100: expected 12, 18, 28, 42;
        // X² = 8²/12 + 8²/18 + 8²/28 + 8²/42 = 64 · 100/504 = 12.698412698…
        // scipy.stats.chi2_contingency([[20, 10], [20, 50]], correction=False):
        // (12.698412698412698, p = 0.00036596609147799197, dof 1).
        let r = chi_square_independence(&[[20, 10], [20, 50]]).unwrap();
        assert_eq!(r.expected, vec![vec![12.0, 18.0], vec![28.0, 42.0]]);
        assert!(close(r.statistic, 6400.0 / 504.0), "{}", r.statistic);
        assert!((r.p - 0.000_365_966_091_477_991_97).abs() < 1e-15, "{}", r.p);
        assert_eq!((r.df, r.n, r.rows, r.columns), (1, 100, 2, 2));
        assert!(close(r.cramers_v, (r.statistic / 100.0).sqrt()));
        assert_eq!(
            (r.min_expected, r.cells_below_five, r.cochran),
            (12.0, 0, Cochran::Satisfied)
        );
        assert!(r.dropped_rows.is_empty() && r.dropped_columns.is_empty());
    }

    #[test]
    fn independent_table_gives_zero() {
        let r = chi_square_independence(&[vec![2, 4, 6], vec![3, 6, 9]]).unwrap();
        assert_eq!((r.statistic, r.p, r.cramers_v, r.df), (0.0, 1.0, 0.0, 2));
    }

    #[test]
    fn perfect_association_gives_v_one() {
        let r = chi_square_independence(&[[7, 0, 0], [0, 5, 0], [0, 0, 9]]).unwrap();
        assert!(close(r.statistic, 2.0 * 21.0), "{}", r.statistic);
        assert!(close(r.cramers_v, 1.0), "{}", r.cramers_v);
    }

    #[test]
    fn zero_rows_and_columns_are_dropped() {
        let with_zeros = [[10, 0, 4], [0, 0, 0], [7, 0, 9], [0, 0, 0], [3, 0, 12]];
        let without = [[10, 4], [7, 9], [3, 12]];
        let (a, b) = (
            chi_square_independence(&with_zeros).unwrap(),
            chi_square_independence(&without).unwrap(),
        );
        assert_eq!(
            (a.dropped_rows.as_slice(), a.dropped_columns.as_slice()),
            (&[1, 3][..], &[1][..])
        );
        assert_eq!((a.rows, a.columns, a.df), (3, 2, 2));
        assert_eq!(
            (a.statistic, a.p, a.cramers_v, a.min_expected),
            (b.statistic, b.p, b.cramers_v, b.min_expected)
        );
        assert_eq!((a.cells_below_five, a.cochran), (b.cells_below_five, b.cochran));
        // Expected counts keep the given shape, 0 in the dropped row and column.
        assert_eq!(a.expected.len(), 5);
        assert_eq!(a.expected[1], vec![0.0; 3]);
        assert!(a.expected.iter().all(|row| row[1] == 0.0));
        assert_eq!(a.expected[2][2], b.expected[1][1]);
    }

    #[test]
    fn too_small_tables_are_errors() {
        let too_small = |rows, columns| Err(ContingencyError::TooSmall { rows, columns });
        let empty: [[u64; 2]; 0] = [];
        assert_eq!(chi_square_independence(&empty), too_small(0, 0));
        assert_eq!(chi_square_independence(&[[0u64; 0]; 3]), too_small(0, 0));
        assert_eq!(chi_square_independence(&[[0, 0], [0, 0]]), too_small(0, 0));
        // 1 × N and N × 1 tables.
        assert_eq!(chi_square_independence(&[[3, 5, 8]]), too_small(1, 3));
        assert_eq!(chi_square_independence(&[[3], [5], [8]]), too_small(3, 1));
        // Tables that shrink to 1 × N or N × 1 once the zeros are dropped.
        assert_eq!(chi_square_independence(&[[3, 0, 5], [0, 0, 0]]), too_small(1, 2));
        assert_eq!(chi_square_independence(&[[3, 0], [5, 0], [1, 0]]), too_small(3, 1));
        assert_eq!(chi_square_independence(&[[0, 4], [0, 0]]), too_small(1, 1));
    }

    #[test]
    fn ragged_and_overflowing_tables_are_errors() {
        let ragged = [vec![1, 2, 3], vec![4, 5]];
        assert_eq!(
            chi_square_independence(&ragged),
            Err(ContingencyError::Ragged {
                row: 1,
                len: 2,
                expected: 3
            })
        );
        assert_eq!(
            chi_square_independence(&[[u64::MAX, 1], [1, 1]]),
            Err(ContingencyError::Overflow)
        );
        assert_eq!(
            chi_square_independence(&[[u64::MAX / 2, 1], [u64::MAX / 2, 1]]),
            Err(ContingencyError::Overflow)
        );
    }

    #[test]
    fn cochran_at_most_a_fifth_below_five() {
        // Margins 50/50 and 8, 23, 23, 23, 23: expected 4 in 2 of the 10 cells (20 %).
        let r = chi_square_independence(&[[4, 12, 11, 12, 11], [4, 11, 12, 11, 12]]).unwrap();
        assert_eq!((r.min_expected, r.cells_below_one, r.cells_below_five), (4.0, 0, 2));
        assert_eq!(r.cochran, Cochran::Satisfied);
        // Margins 40/60 and 10, 10, 10, 35, 35: expected 4 in 3 of the 10 cells (30 %).
        let r = chi_square_independence(&[[4, 4, 4, 14, 14], [6, 6, 6, 21, 21]]).unwrap();
        assert_eq!((r.min_expected, r.cells_below_one, r.cells_below_five), (4.0, 0, 3));
        assert_eq!(r.cochran, Cochran::Violated);
    }

    #[test]
    fn cochran_expected_five_is_not_below_five() {
        // Margins 50/50 and 10, 30, 30, 30: expected exactly 5 in the first column.
        let r = chi_square_independence(&[[4, 15, 16, 15], [6, 15, 14, 15]]).unwrap();
        assert_eq!(
            (r.min_expected, r.cells_below_five, r.cochran),
            (5.0, 0, Cochran::Satisfied)
        );
        // One count moved: margins 49/51 and 9, 31, 30, 30, expected 4.41 and 4.59.
        let r = chi_square_independence(&[[4, 15, 15, 15], [5, 16, 15, 15]]).unwrap();
        assert_eq!((r.cells_below_five, r.cochran), (2, Cochran::Violated));
    }

    #[test]
    fn cochran_no_expected_count_below_one() {
        // Margins 40/360 and 10, 90, 100, 100, 100 of N = 400: expected exactly 1 in one
        // cell (not below 1), 1 of 10 cells below 5.
        let r = chi_square_independence(&[[1, 9, 10, 10, 10], [9, 81, 90, 90, 90]]).unwrap();
        assert_eq!((r.min_expected, r.cells_below_one, r.cells_below_five), (1.0, 0, 1));
        assert_eq!(r.cochran, Cochran::Satisfied);
        // One count fewer: N = 399, that cell's expected 40 · 9 / 399 = 0.902.
        let r = chi_square_independence(&[[1, 9, 10, 10, 10], [8, 81, 90, 90, 90]]).unwrap();
        assert!(close(r.min_expected, 360.0 / 399.0));
        assert_eq!((r.cells_below_one, r.cells_below_five), (1, 1));
        assert_eq!(r.cochran, Cochran::Violated);
    }

    #[test]
    fn error_messages() {
        let e = ContingencyError::TooSmall { rows: 1, columns: 3 };
        assert!(e.to_string().contains("1 non-empty rows and 3 non-empty columns"));
    }
}
