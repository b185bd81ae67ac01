//! "You were faster than X of the Y other finished games" (or "saved more than"): exact,
//! from the in-memory table of analysable trials (people's here, verified, and the
//! original site's), at the trial's variant and level, within the results page's default
//! cutoff for a time.

use swarm_core::game::{Measure, ParameterValue};

use crate::analysis::cache::Levels;
use crate::trials::kinds::Origin;

/// Where a time stands among the other finished games of its level.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Ranking {
    /// Other finished games at the level, within the cutoff.
    pub others: u64,
    /// Of those, the original site's players'.
    pub imported: u64,
    /// Of those, strictly worse than this one (slower; fewer saved).
    pub worse: u64,
}

/// The ranking of a result (key `mine`, by `measure`) at the level `parameter` among
/// `levels` (one variant's), counting results of at most `cutoff`. `held`: the
/// trial itself is in the table (verified and read), so it is not one of the others.
pub fn rank(
    levels: Option<&Levels>,
    measure: Measure,
    parameter: &ParameterValue,
    mine: i64,
    cutoff: i64,
    held: bool,
) -> Ranking {
    let mut ranking = Ranking::default();
    let Some(counts) = levels.and_then(|l| l.get(parameter)) else {
        return ranking;
    };
    for origin in [Origin::Live, Origin::Imported] {
        for (t, n) in counts.of(origin).results.iter().filter(|(t, _)| **t <= cutoff) {
            ranking.others += n;
            if origin == Origin::Imported {
                ranking.imported += n;
            }
            if measure.better(mine, *t) {
                ranking.worse += n;
            }
        }
    }
    if held && mine <= cutoff {
        ranking.others = ranking.others.saturating_sub(1);
    }
    ranking
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::cache::GameCounts;
    use crate::trials::analysable::Tally;
    use crate::trials::filters::Counted;
    use crate::trials::kinds::Outcome;

    fn table(rows: &[(u32, Origin, Outcome, i64)]) -> GameCounts {
        let mut t = GameCounts::default();
        for (parameter, origin, outcome, ticks) in rows {
            t.add(Tally {
                variant: "v".into(),
                parameter: ParameterValue::Integer(*parameter),
                origin: *origin,
                outcome: *outcome,
                end_reason: None,
                result: (*outcome == Outcome::Won).then_some(*ticks),
                ticks: *ticks,
                n: 1,
            });
        }
        t
    }

    #[test]
    fn counts_the_level_within_the_cutoff_and_leaves_the_trial_itself_out() {
        let t = table(&[
            (30, Origin::Live, Outcome::Won, 1000),
            (30, Origin::Live, Outcome::Won, 2000),
            (30, Origin::Imported, Outcome::Won, 3000),
            (30, Origin::Live, Outcome::Won, 20_000), // above the cutoff
            (30, Origin::Ai, Outcome::Won, 5000),     // the controller's: not people's
            (30, Origin::Live, Outcome::Abandoned, 4000),
            (31, Origin::Live, Outcome::Won, 9000), // another level
        ]);
        let levels = t.variant_of(Counted::All, "v");
        let at = |level: u32, mine: i64, held: bool| {
            rank(
                levels,
                Measure::CompletionTime,
                &ParameterValue::Integer(level),
                mine,
                18_000,
                held,
            )
        };
        // A time of 2000 ticks held in the table: the others are 1000 and 3000.
        assert_eq!(
            at(30, 2000, true),
            Ranking {
                others: 2,
                imported: 1,
                worse: 1
            }
        );
        // The same time not yet verified (not in the table): all three are others.
        assert_eq!(at(30, 2000, false).others, 3);
        // Ties are not "worse".
        assert_eq!(at(30, 1000, false).worse, 2);
        assert_eq!(at(32, 1000, false), Ranking::default());
        assert_eq!(
            rank(
                None,
                Measure::CompletionTime,
                &ParameterValue::Integer(30),
                1000,
                18_000,
                false
            ),
            Ranking::default()
        );
    }
}
