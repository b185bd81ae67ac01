//! The attrition table of a results page: every trial people started here, per level group
//! (the groups of the ANOVA on the same page), by how it ended; and Pearson's chi-square
//! test of whether finishing depends on the group. If it does, the completion times compare
//! the players who stayed at each level, who are not the same kind of player at every level.
//! The counts are `crate::trials::attrition`'s.

use serde::Serialize;
use swarm_core::game::ParameterValue;
use swarm_core::stats::{self, Cochran};

use super::levels::Levels;
use crate::trials::attrition::{Fate, NEVER_REPORTED_AFTER_MINUTES};

/// Below this p-value (with Cochran's rule holding) finishing depends on the level.
pub const SIGNIFICANCE: f64 = 0.05;

/// The starts of one level group (or of all of them), by how they ended.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct AttritionRow {
    pub label: String,
    /// Every start: the sum of the columns that follow.
    pub assigned: u64,
    pub won: u64,
    pub time_limit: u64,
    pub idle: u64,
    pub left: u64,
    /// Abandoned, verified before records stated an end reason.
    pub reason_not_recorded: u64,
    pub rejected: u64,
    pub pending: u64,
    /// No record [`NEVER_REPORTED_AFTER_MINUTES`] after the start.
    pub never_reported: u64,
    /// No record yet, younger than that.
    pub running: u64,
    /// Started by participants who later withdrew (their trials deleted): neither finished
    /// nor not, but still starts, so a withdrawal does not silently change a level's figures.
    pub withdrawn: u64,
}

impl AttritionRow {
    fn labelled(label: String) -> Self {
        Self {
            label,
            ..Self::default()
        }
    }

    fn add(&mut self, fate: Fate, n: u64) {
        self.assigned += n;
        let column = match fate {
            Fate::Won => &mut self.won,
            Fate::TimeLimit => &mut self.time_limit,
            Fate::Idle => &mut self.idle,
            Fate::Left => &mut self.left,
            Fate::ReasonNotRecorded => &mut self.reason_not_recorded,
            Fate::Rejected => &mut self.rejected,
            Fate::Pending => &mut self.pending,
            Fate::NeverReported => &mut self.never_reported,
            Fate::Running => &mut self.running,
            Fate::Withdrawn => &mut self.withdrawn,
        };
        *column += n;
    }

    fn add_row(&mut self, other: &Self) {
        self.assigned += other.assigned;
        self.won += other.won;
        self.time_limit += other.time_limit;
        self.idle += other.idle;
        self.left += other.left;
        self.reason_not_recorded += other.reason_not_recorded;
        self.rejected += other.rejected;
        self.pending += other.pending;
        self.never_reported += other.never_reported;
        self.running += other.running;
        self.withdrawn += other.withdrawn;
    }

    /// Finished: won (and verified).
    pub fn finished(&self) -> u64 {
        self.won
    }

    /// Not finished: abandoned for any reason, or never reported. Pending, running,
    /// rejected and withdrawn starts are neither (their end is unknown, untrue or deleted).
    pub fn not_finished(&self) -> u64 {
        self.time_limit + self.idle + self.left + self.reason_not_recorded + self.never_reported
    }
}

/// Pearson's chi-square test of independence on the groups × (finished, not finished) table.
#[derive(Debug, Serialize)]
pub struct FinishingTest {
    pub statistic: f64,
    pub df: u64,
    pub p: f64,
    pub cramers_v: f64,
    /// The starts tested (finished and not finished).
    pub n: u64,
    /// Groups with any such start (the others are left out of the test).
    pub groups_used: usize,
    pub min_expected: f64,
    pub cells: usize,
    pub cells_below_five: usize,
    pub cells_below_one: usize,
    /// Cochran's rule: no expected count below 1, at most 20 % of the cells below 5.
    pub cochran_satisfied: bool,
}

/// What the test says about finishing and the level.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Finishing {
    /// p < [`SIGNIFICANCE`] and Cochran's rule holds.
    Depends,
    /// p ≥ [`SIGNIFICANCE`] and Cochran's rule holds.
    NoDependenceFound,
    /// Cochran's rule is broken: the p-value is only indicative.
    ExpectedCountsTooSmall,
    /// Fewer than two groups with starts, or every tested start finished (or none did).
    NotTestable,
}

#[derive(Debug, Serialize)]
pub struct AttritionReport {
    pub never_reported_after_minutes: i64,
    /// One row per group, in the game's order (groups without starts are all zero).
    pub levels: Vec<AttritionRow>,
    pub total: AttritionRow,
    pub finishing_test: Option<FinishingTest>,
    pub finishing: Finishing,
}

/// The table of `levels` from starts counted as (parameter value, fate, how many); values
/// in no group are left out, as in the ANOVA.
pub fn build<'a>(levels: &Levels, fates: impl IntoIterator<Item = (&'a ParameterValue, Fate, u64)>) -> AttritionReport {
    let mut rows: Vec<AttritionRow> = (0..levels.len())
        .map(|i| AttritionRow::labelled(levels.label(i)))
        .collect();
    for (value, fate, n) in fates {
        if let Some(i) = levels.index_of(value) {
            rows[i].add(fate, n);
        }
    }
    let mut total = AttritionRow::labelled("all".to_owned());
    for row in &rows {
        total.add_row(row);
    }
    let table: Vec<[u64; 2]> = rows.iter().map(|r| [r.finished(), r.not_finished()]).collect();
    let finishing_test = stats::chi_square_independence(&table).ok().map(|c| FinishingTest {
        statistic: c.statistic,
        df: c.df,
        p: c.p,
        cramers_v: c.cramers_v,
        n: c.n,
        groups_used: c.rows,
        min_expected: c.min_expected,
        cells: c.rows * c.columns,
        cells_below_five: c.cells_below_five,
        cells_below_one: c.cells_below_one,
        cochran_satisfied: c.cochran == Cochran::Satisfied,
    });
    let finishing = match &finishing_test {
        None => Finishing::NotTestable,
        Some(t) if !t.cochran_satisfied => Finishing::ExpectedCountsTooSmall,
        Some(t) if t.p < SIGNIFICANCE => Finishing::Depends,
        Some(_) => Finishing::NoDependenceFound,
    };
    AttritionReport {
        never_reported_after_minutes: NEVER_REPORTED_AFTER_MINUTES,
        levels: rows,
        total,
        finishing_test,
        finishing,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarm_core::games::varying_visualization;

    fn views() -> (Levels, Vec<ParameterValue>) {
        let levels = Levels::of(&varying_visualization::GAME, None);
        let values = (0..levels.len())
            .map(|i| ParameterValue::Choice(levels.label(i)))
            .collect();
        (levels, values)
    }

    /// The report of per-view (won, left, never reported, running) counts.
    fn report(counts: &[(u64, u64, u64, u64)]) -> AttritionReport {
        let (levels, values) = views();
        let fates: Vec<(&ParameterValue, Fate, u64)> = values
            .iter()
            .zip(counts)
            .flat_map(|(v, (won, left, never, running))| {
                [
                    (v, Fate::Won, *won),
                    (v, Fate::Left, *left),
                    (v, Fate::NeverReported, *never),
                    (v, Fate::Running, *running),
                ]
            })
            .collect();
        build(&levels, fates)
    }

    #[test]
    fn every_start_is_in_one_column_and_the_total_adds_them_up() {
        let (levels, values) = views();
        let other = ParameterValue::Choice("retired-view".into());
        let fates = [
            (&values[0], Fate::Won, 3),
            (&values[0], Fate::TimeLimit, 1),
            (&values[0], Fate::Idle, 2),
            (&values[1], Fate::Left, 4),
            (&values[1], Fate::ReasonNotRecorded, 1),
            (&values[1], Fate::Rejected, 1),
            (&values[2], Fate::Pending, 1),
            (&values[2], Fate::NeverReported, 5),
            (&values[2], Fate::Running, 2),
            (&other, Fate::Won, 100),
        ];
        let r = build(&levels, fates);
        assert_eq!(r.levels.len(), 4);
        assert_eq!(
            [
                r.levels[0].assigned,
                r.levels[1].assigned,
                r.levels[2].assigned,
                r.levels[3].assigned
            ],
            [6, 6, 8, 0]
        );
        assert_eq!((r.levels[1].finished(), r.levels[1].not_finished()), (0, 5));
        assert_eq!((r.levels[2].finished(), r.levels[2].not_finished()), (0, 5));
        assert_eq!(r.total.assigned, 20, "the retired view is in no group");
        assert_eq!(
            (r.total.won, r.total.rejected, r.total.pending, r.total.running),
            (3, 1, 1, 2)
        );
        assert_eq!(r.total.label, "all");
        assert_eq!(r.never_reported_after_minutes, 60);
    }

    #[test]
    fn finishing_that_differs_by_level_is_a_dependence() {
        // 40 of 50 finish at two views, 10 of 50 at the two others.
        let r = report(&[(40, 5, 5, 3), (40, 10, 0, 0), (10, 30, 10, 1), (10, 40, 0, 0)]);
        let t = r.finishing_test.as_ref().unwrap();
        assert!(t.cochran_satisfied && t.p < 1e-6, "{t:?}");
        assert_eq!((t.df, t.n, t.groups_used, t.cells), (3, 200, 4, 8));
        assert_eq!(r.finishing, Finishing::Depends);
    }

    #[test]
    fn equal_shares_are_no_dependence() {
        let r = report(&[(30, 10, 10, 0), (31, 9, 10, 5), (29, 11, 10, 0), (30, 10, 10, 0)]);
        let t = r.finishing_test.as_ref().unwrap();
        assert!(t.cochran_satisfied && t.p > 0.5, "{t:?}");
        assert_eq!(r.finishing, Finishing::NoDependenceFound);
    }

    #[test]
    fn sparse_tables_say_so_and_trivial_ones_are_not_tested() {
        let r = report(&[(3, 0, 0, 0), (0, 2, 0, 0), (1, 0, 1, 0), (0, 0, 0, 9)]);
        let t = r.finishing_test.as_ref().unwrap();
        assert!(!t.cochran_satisfied, "{t:?}");
        assert_eq!(t.groups_used, 3, "the view with running starts only is left out");
        assert_eq!(r.finishing, Finishing::ExpectedCountsTooSmall);
        let one_group = report(&[(3, 2, 0, 0), (0, 0, 0, 4), (0, 0, 0, 0), (0, 0, 0, 0)]);
        assert!(one_group.finishing_test.is_none());
        assert_eq!(one_group.finishing, Finishing::NotTestable);
        let all_finished = report(&[(3, 0, 0, 0), (5, 0, 0, 0), (0, 0, 0, 0), (0, 0, 0, 0)]);
        assert_eq!(all_finished.finishing, Finishing::NotTestable);
    }
}
