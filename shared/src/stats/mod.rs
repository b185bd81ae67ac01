//! Statistics for the results pages: per-group summaries and the tests that compare
//! conditions (classical and Welch's one-way ANOVA, Kruskal–Wallis), polynomial trends
//! against a numeric condition, and the chi-square test of an attrition table.
//!
//! The server computes a frequency table per group in SQL (completion times come from
//! integer ticks, so ties are common) and hands it over as a [`Tally`]; everything here
//! works on the counts directly, exactly as on the expanded sample, so a group of a
//! million trials costs as much as its number of distinct values. Pure computation (no
//! I/O), so the same code runs on the server and, if ever needed, in the browser.
//!
//! Distributions (F, t, χ²) come from `statrs`; nothing here approximates a special
//! function by hand. Results are checked against scipy/numpy in
//! `shared/tests/stats_reference.rs`.
//!
//! * [`tally`]: the sample as sorted distinct values with counts.
//! * [`descriptive`]: [`summarize`] (mean, SD, median, quartiles, range, 95 % CI).
//! * [`anova`]: [`one_way_anova`], the classical F test with its table.
//! * [`welch`]: [`welch_anova`], the F test without equal variances.
//! * [`kruskal`]: [`kruskal_wallis`], the rank test, tie-corrected.
//! * [`trend`]: [`fit_polynomial`], weighted least-squares lines and parabolas.
//! * [`chi_square`]: [`chi_square_independence`], Pearson's test of independence for a
//!   contingency table, with Cramér's V and Cochran's rule.

pub mod anova;
pub mod chi_square;
pub mod descriptive;
pub mod kruskal;
mod moments;
pub mod tally;
pub mod trend;
pub mod welch;

pub use anova::{one_way_anova, AnovaRow, AnovaTable};
pub use chi_square::{chi_square_independence, ChiSquare, Cochran, ContingencyError};
pub use descriptive::{quantile, summarize, Summary};
pub use kruskal::{kruskal_wallis, KruskalWallis};
pub use tally::Tally;
pub use trend::{fit_polynomial, PolynomialFit};
pub use welch::{welch_anova, WelchAnova};
