//! `swarm_core::stats` against reference values from scipy and numpy.
//!
//! The data sets and the expected values both live in `tests/data/stats_reference.json`,
//! written by `tests/reference/make_stats_reference.py`, whose header says exactly how each
//! value is computed: summaries with numpy (mean, std ddof=1, percentile method="linear")
//! and scipy.stats.t.ppf for the 95 % CI; scipy.stats.f_oneway for F and p with the table's
//! sums of squares in numpy; Welch's ANOVA by the textbook formula (Welch 1951) in numpy
//! with scipy.stats.f.sf (scipy has none; cross-checked against pingouin.welch_anova);
//! scipy.stats.kruskal; numpy.polyfit with R² in numpy; the chi-square test of
//! independence with scipy.stats.chi2_contingency(table, correction=False) (Pearson's X²,
//! no Yates correction, on the table without its all-zero rows and columns) and Cramér's V
//! with scipy.stats.contingency.association. Samples given as (value, count) are expanded
//! with numpy.repeat on the Python side and stay counted on the Rust side.
//!
//! The data sets: unequal group sizes, a group of one, integer-valued data (heavy ties),
//! a null case (large p), a strongly significant case (p < 1e-30), completion-time-like
//! data (4 groups of 20–200 values in seconds, 2 decimals), a million tick-valued times
//! as counts, an empty group; three trend sets (x in 1..500, tick-valued y with
//! counts, x in 0..1); and contingency tables (2×2, 3×2, 5×3, a zero row and a zero
//! column, small expected counts, a few cells below 5, a null case, a million trials with
//! p ≈ 1e-150, one that is not testable once its zero row is dropped).
//!
//! Every value must agree to 6 significant digits: relative error ≤ 1e-6 (p-values too,
//! however small; in practice 1e-10), absolute below a tiny floor for values near 0.
//!
//! Regenerate (from the repository root):
//!     python3 -m venv /tmp/statsvenv && /tmp/statsvenv/bin/pip install scipy numpy pingouin
//!     /tmp/statsvenv/bin/python shared/tests/reference/make_stats_reference.py

use serde::Deserialize;
use swarm_core::stats::{
    chi_square_independence, fit_polynomial, kruskal_wallis, one_way_anova, summarize, welch_anova, Cochran,
    ContingencyError, Tally,
};

const REL: f64 = 1e-6;
/// Below this magnitude a reference value (other than a p-value) is compared absolutely.
const FLOOR: f64 = 1e-9;

#[derive(Deserialize)]
struct Reference {
    group_sets: Vec<GroupSet>,
    trend_sets: Vec<TrendSet>,
    contingency_tables: Vec<ContingencyTable>,
}

#[derive(Deserialize)]
struct GroupSet {
    name: String,
    groups: Vec<Group>,
    summaries: Vec<Option<SummaryRef>>,
    anova: Option<AnovaRef>,
    welch: Option<WelchRef>,
    kruskal: Option<KruskalRef>,
}

#[derive(Deserialize)]
struct Group {
    values: Option<Vec<f64>>,
    counts: Option<Vec<(f64, u64)>>,
}

#[derive(Deserialize)]
struct SummaryRef {
    n: u64,
    mean: f64,
    sd: Option<f64>,
    median: f64,
    q1: f64,
    q3: f64,
    min: f64,
    max: f64,
    ci95: Option<(f64, f64)>,
}

#[derive(Deserialize)]
struct RowRef {
    ss: f64,
    df: u64,
    ms: f64,
}

#[derive(Deserialize)]
struct AnovaRef {
    between: RowRef,
    within: RowRef,
    total_ss: f64,
    total_df: u64,
    f: f64,
    p: f64,
    eta_squared: f64,
}

#[derive(Deserialize)]
struct WelchRef {
    f: f64,
    df1: f64,
    df2: f64,
    p: f64,
    groups_used: usize,
}

#[derive(Deserialize)]
struct KruskalRef {
    h: f64,
    df: u64,
    p: f64,
}

#[derive(Deserialize)]
struct TrendSet {
    name: String,
    points: Vec<(f64, f64, u64)>,
    fits: Vec<FitRef>,
}

#[derive(Deserialize)]
struct FitRef {
    degree: usize,
    coefficients: Vec<f64>,
    r_squared: f64,
    n: u64,
    eval: Vec<(f64, f64)>,
}

#[derive(Deserialize)]
struct ContingencyTable {
    name: String,
    table: Vec<Vec<u64>>,
    chi_square: ChiSquareRef,
}

#[derive(Deserialize)]
struct ChiSquareRef {
    rows: usize,
    columns: usize,
    dropped_rows: Vec<usize>,
    dropped_columns: Vec<usize>,
    result: Option<ChiSquareResultRef>,
}

#[derive(Deserialize)]
struct ChiSquareResultRef {
    statistic: f64,
    df: u64,
    p: f64,
    expected: Vec<Vec<f64>>,
    min_expected: f64,
    cells_below_one: usize,
    cells_below_five: usize,
    cochran_satisfied: bool,
    cramers_v: f64,
    n: u64,
}

fn reference() -> Reference {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/stats_reference.json");
    let text = std::fs::read_to_string(path).expect("read the reference file");
    serde_json::from_str(&text).expect("parse the reference file")
}

impl Group {
    fn tally(&self) -> Tally {
        match (&self.values, &self.counts) {
            (Some(v), None) => Tally::from_values(v),
            (None, Some(c)) => Tally::from_counts(c.iter().copied()),
            _ => panic!("a group has either values or counts"),
        }
    }
}

/// Collects every mismatch so one run shows them all.
#[derive(Default)]
struct Checker {
    failures: Vec<String>,
    checked: usize,
}

impl Checker {
    /// Relative error ≤ REL, absolute below `floor`.
    fn close(&mut self, what: &str, got: f64, want: f64, floor: f64) {
        self.checked += 1;
        let tol = REL * want.abs().max(floor);
        if !((got - want).abs() <= tol || got == want) {
            self.failures.push(format!(
                "{what}: got {got:e}, want {want:e} (rel err {:e})",
                (got - want).abs() / want.abs()
            ));
        }
    }

    fn value(&mut self, what: &str, got: f64, want: f64) {
        self.close(what, got, want, FLOOR);
    }

    /// p-values: purely relative, however small.
    fn p(&mut self, what: &str, got: f64, want: f64) {
        self.close(what, got, want, 0.0);
    }

    fn same<T: PartialEq + std::fmt::Debug>(&mut self, what: &str, got: T, want: T) {
        self.checked += 1;
        if got != want {
            self.failures.push(format!("{what}: got {got:?}, want {want:?}"));
        }
    }

    fn finish(self, min_checked: usize) {
        assert!(
            self.failures.is_empty(),
            "{} mismatches:\n{}",
            self.failures.len(),
            self.failures.join("\n")
        );
        assert!(self.checked >= min_checked, "only {} values checked", self.checked);
    }
}

fn group_sets() -> Vec<(GroupSet, Vec<Tally>)> {
    let r = reference();
    assert!(r.group_sets.len() >= 8);
    r.group_sets
        .into_iter()
        .map(|s| {
            let tallies = s.groups.iter().map(Group::tally).collect();
            (s, tallies)
        })
        .collect()
}

#[test]
fn summaries_match_numpy() {
    let mut c = Checker::default();
    for (set, tallies) in group_sets() {
        for (i, (t, want)) in tallies.iter().zip(&set.summaries).enumerate() {
            let ctx = format!("{} group {i}", set.name);
            let got = summarize(t);
            let (Some(got), Some(want)) = (&got, want) else {
                c.same(&format!("{ctx} defined"), got.is_some(), want.is_some());
                continue;
            };
            c.same(&format!("{ctx} n"), got.n, want.n);
            c.value(&format!("{ctx} mean"), got.mean, want.mean);
            c.value(&format!("{ctx} median"), got.median, want.median);
            c.value(&format!("{ctx} q1"), got.q1, want.q1);
            c.value(&format!("{ctx} q3"), got.q3, want.q3);
            c.value(&format!("{ctx} min"), got.min, want.min);
            c.value(&format!("{ctx} max"), got.max, want.max);
            match (got.sd, want.sd) {
                (Some(g), Some(w)) => c.value(&format!("{ctx} sd"), g, w),
                (g, w) => c.same(&format!("{ctx} sd"), g, w),
            }
            match (got.ci95, want.ci95) {
                (Some(g), Some(w)) => {
                    c.value(&format!("{ctx} ci95 low"), g.0, w.0);
                    c.value(&format!("{ctx} ci95 high"), g.1, w.1);
                }
                (g, w) => c.same(&format!("{ctx} ci95"), g, w),
            }
        }
    }
    c.finish(200);
}

#[test]
fn one_way_anova_matches_scipy_f_oneway() {
    let mut c = Checker::default();
    for (set, tallies) in group_sets() {
        let ctx = &set.name;
        let got = one_way_anova(&tallies);
        let (Some(got), Some(want)) = (got, &set.anova) else {
            c.same(&format!("{ctx} defined"), got.is_some(), set.anova.is_some());
            continue;
        };
        for (row, g, w) in [
            ("between", got.between, &want.between),
            ("within", got.within, &want.within),
        ] {
            c.value(&format!("{ctx} {row} ss"), g.ss, w.ss);
            c.same(&format!("{ctx} {row} df"), g.df, w.df);
            c.value(&format!("{ctx} {row} ms"), g.ms, w.ms);
        }
        c.value(&format!("{ctx} total ss"), got.total_ss, want.total_ss);
        c.same(&format!("{ctx} total df"), got.total_df, want.total_df);
        c.value(&format!("{ctx} F"), got.f, want.f);
        c.p(&format!("{ctx} p"), got.p, want.p);
        c.value(&format!("{ctx} eta²"), got.eta_squared, want.eta_squared);
    }
    c.finish(80);
}

#[test]
fn welch_anova_matches_the_textbook_formula() {
    let mut c = Checker::default();
    for (set, tallies) in group_sets() {
        let ctx = &set.name;
        let got = welch_anova(&tallies);
        let (Some(got), Some(want)) = (got, &set.welch) else {
            c.same(&format!("{ctx} defined"), got.is_some(), set.welch.is_some());
            continue;
        };
        c.value(&format!("{ctx} F"), got.f, want.f);
        c.value(&format!("{ctx} df1"), got.df1, want.df1);
        c.value(&format!("{ctx} df2"), got.df2, want.df2);
        c.p(&format!("{ctx} p"), got.p, want.p);
        c.same(&format!("{ctx} groups used"), got.groups_used, want.groups_used);
    }
    c.finish(40);
}

#[test]
fn kruskal_wallis_matches_scipy_kruskal() {
    let mut c = Checker::default();
    for (set, tallies) in group_sets() {
        let ctx = &set.name;
        let got = kruskal_wallis(&tallies);
        let (Some(got), Some(want)) = (got, &set.kruskal) else {
            c.same(&format!("{ctx} defined"), got.is_some(), set.kruskal.is_some());
            continue;
        };
        c.value(&format!("{ctx} H"), got.h, want.h);
        c.same(&format!("{ctx} df"), got.df, want.df);
        c.p(&format!("{ctx} p"), got.p, want.p);
    }
    c.finish(24);
}

#[test]
fn polynomial_fits_match_numpy_polyfit() {
    let mut c = Checker::default();
    let r = reference();
    assert!(r.trend_sets.len() >= 3);
    for set in &r.trend_sets {
        for want in &set.fits {
            let ctx = format!("{} degree {}", set.name, want.degree);
            let Some(got) = fit_polynomial(&set.points, want.degree) else {
                c.failures.push(format!("{ctx}: no fit"));
                continue;
            };
            c.same(&format!("{ctx} n"), got.n, want.n);
            c.same(
                &format!("{ctx} coefficient count"),
                got.coefficients.len(),
                want.coefficients.len(),
            );
            for (j, (g, w)) in got.coefficients.iter().zip(&want.coefficients).enumerate() {
                c.value(&format!("{ctx} coefficient {j}"), *g, *w);
            }
            c.value(&format!("{ctx} R²"), got.r_squared, want.r_squared);
            for &(x, y) in &want.eval {
                c.value(&format!("{ctx} eval({x})"), got.eval(x), y);
            }
        }
    }
    c.finish(50);
}

#[test]
fn chi_square_matches_scipy_chi2_contingency() {
    let mut c = Checker::default();
    let r = reference();
    assert!(r.contingency_tables.len() >= 6);
    for set in &r.contingency_tables {
        let ctx = &set.name;
        let want = &set.chi_square;
        let got = match (chi_square_independence(&set.table), &want.result) {
            (Ok(got), Some(_)) => got,
            (Err(e), None) => {
                let too_small = ContingencyError::TooSmall {
                    rows: want.rows,
                    columns: want.columns,
                };
                c.same(&format!("{ctx} error"), e, too_small);
                continue;
            }
            (got, want) => {
                c.same(&format!("{ctx} testable"), got.is_ok(), want.is_some());
                continue;
            }
        };
        let w = want.result.as_ref().expect("matched above");
        c.same(&format!("{ctx} rows"), got.rows, want.rows);
        c.same(&format!("{ctx} columns"), got.columns, want.columns);
        c.same(&format!("{ctx} dropped rows"), &got.dropped_rows, &want.dropped_rows);
        c.same(
            &format!("{ctx} dropped columns"),
            &got.dropped_columns,
            &want.dropped_columns,
        );
        c.value(&format!("{ctx} statistic"), got.statistic, w.statistic);
        c.same(&format!("{ctx} df"), got.df, w.df);
        c.p(&format!("{ctx} p"), got.p, w.p);
        c.same(&format!("{ctx} n"), got.n, w.n);
        c.same(&format!("{ctx} expected rows"), got.expected.len(), w.expected.len());
        for (i, (g, w)) in got.expected.iter().zip(&w.expected).enumerate() {
            c.same(&format!("{ctx} expected row {i} length"), g.len(), w.len());
            for (j, (g, w)) in g.iter().zip(w).enumerate() {
                c.value(&format!("{ctx} expected[{i}][{j}]"), *g, *w);
            }
        }
        c.value(&format!("{ctx} min expected"), got.min_expected, w.min_expected);
        c.same(&format!("{ctx} cells below 1"), got.cells_below_one, w.cells_below_one);
        c.same(
            &format!("{ctx} cells below 5"),
            got.cells_below_five,
            w.cells_below_five,
        );
        c.same(
            &format!("{ctx} Cochran"),
            got.cochran,
            if w.cochran_satisfied {
                Cochran::Satisfied
            } else {
                Cochran::Violated
            },
        );
        c.value(&format!("{ctx} Cramér's V"), got.cramers_v, w.cramers_v);
    }
    c.finish(150);
}
