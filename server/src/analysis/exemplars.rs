//! The exemplar replays of a results page: per group, links to the replay page
//! (`/trials/{id}/replay`) of the fastest, the median and the slowest win (for a share
//! saved: the most saved, the median and the fewest), and of a typical abandoned trial, the
//! one of median length. They are chosen among the trials the page counts (its origin,
//! cutoff, days, "only mine" and `trials=first|all`), of those that can be replayed:
//! verified by replay and played here (an imported trial has no input log; a pending or
//! rejected one is shown to its sender only).
//!
//! Two steps, so the choice costs no scan of the trials: the counted table (the in-memory
//! one, or a filter's own read by SQL, counted alike: `crate::analysis::cache`) gives each
//! exemplar's result (or length) and the parameter values that have a trial there; then
//! `crate::trials::analysable::exemplar` finds one such trial by index, through the same
//! rule of which trials a view counts. The median is the lower median: the trial at rank
//! ⌈n/2⌉ in order of result, a trial that was played (n even has no middle trial).

use swarm_core::game::{Measure, ParameterValue};
use swarm_core::trial_protocol::paths;

use super::cache::{GameCounts, ParameterCounts};
pub use super::exemplar::{Exemplar, Kind};
use super::levels::Levels;
use crate::trials::analysable::{self, cutoff_key, ExemplarOf};
use crate::trials::filters::ResultsFilter;
use crate::trials::kinds::Origin;

/// A group's keys (results, or abandoned trials' lengths) with how many trials have each,
/// sorted ascending: a frequency table, one entry per distinct key and value.
fn sorted(mut keys: Vec<(i64, u64)>) -> Vec<(i64, u64)> {
    keys.sort_unstable();
    keys
}

/// The key at 1-based rank `rank` of sorted `keys`.
fn at_rank(keys: &[(i64, u64)], rank: u64) -> Option<i64> {
    let mut seen = 0;
    keys.iter().find_map(|(key, n)| {
        seen += n;
        (seen >= rank).then_some(*key)
    })
}

/// The lower median's key: rank ⌈n/2⌉.
fn median(keys: &[(i64, u64)]) -> Option<i64> {
    let n: u64 = keys.iter().map(|(_, n)| n).sum();
    at_rank(keys, n.div_ceil(2))
}

/// What to look up in one group: the exemplars' keys, with their kinds, and the values
/// that have trials there.
#[derive(Debug, PartialEq)]
pub struct Wanted {
    pub group: usize,
    pub kinds: Vec<Kind>,
    pub of: ExemplarOf,
    pub values: Vec<ParameterValue>,
}

/// The exemplars' keys per group of `table` (the trials `filter` counts) that can be
/// replayed: people's trials played here (the controller's with `source=ai`), wins within
/// the cutoff. Kinds that fall on one key are one lookup.
pub fn wanted(table: &GameCounts, measure: Measure, filter: &ResultsFilter, levels: &Levels) -> Vec<Wanted> {
    let origins: Vec<Origin> = [Origin::Live, Origin::Ai]
        .into_iter()
        .filter(|o| filter.origin.selects(*o))
        .collect();
    let cutoff = cutoff_key(measure, filter);
    // Every counted (value, its counts) with its group.
    let values: Vec<(usize, &ParameterValue, &ParameterCounts)> = table
        .counted(filter.counted)
        .values()
        .flat_map(|variant| variant.iter())
        .filter_map(|(value, counts)| Some((levels.index_of(value)?, value, counts)))
        .collect();
    let mut results: Vec<Vec<(i64, u64)>> = vec![Vec::new(); levels.len()];
    let mut abandoned: Vec<Vec<(i64, u64)>> = vec![Vec::new(); levels.len()];
    for (group, _, counts) in &values {
        for origin in &origins {
            let of = counts.of(*origin);
            results[*group].extend(
                of.results
                    .iter()
                    .filter(|(key, _)| **key <= cutoff)
                    .map(|(k, n)| (*k, *n)),
            );
            abandoned[*group].extend(of.abandoned_ticks.iter().map(|(k, n)| (*k, *n)));
        }
    }
    // The values of `group` with a trial at `key` (a result, or an abandoned trial's length).
    let at = |group: usize, key: i64, is_result: bool| -> Vec<ParameterValue> {
        let mut found: Vec<ParameterValue> = Vec::new();
        for (g, value, counts) in &values {
            let there = origins.iter().any(|o| {
                let of = counts.of(*o);
                let n = if is_result {
                    of.results.get(&key)
                } else {
                    of.abandoned_ticks.get(&key)
                };
                n.is_some_and(|n| *n > 0)
            });
            if *g == group && there && !found.contains(value) {
                found.push((*value).clone());
            }
        }
        found
    };
    let mut wanted = Vec::new();
    for (group, (results, abandoned)) in results.into_iter().zip(abandoned).enumerate() {
        let results = sorted(results);
        let (lowest, highest) = (results.first().map(|r| r.0), results.last().map(|r| r.0));
        let (best, worst) = if measure.is_time() {
            (lowest, highest)
        } else {
            (highest, lowest)
        };
        let mut keys: Vec<(i64, Vec<Kind>)> = Vec::new();
        for (key, kind) in [
            (best, Kind::Best),
            (median(&results), Kind::Median),
            (worst, Kind::Worst),
        ] {
            let Some(key) = key else { continue };
            match keys.iter_mut().find(|(k, _)| *k == key) {
                Some((_, kinds)) => kinds.push(kind),
                None => keys.push((key, vec![kind])),
            }
        }
        for (key, kinds) in keys {
            wanted.push(Wanted {
                group,
                kinds,
                of: ExemplarOf::Result(key),
                values: at(group, key, true),
            });
        }
        if let Some(ticks) = median(&sorted(abandoned)) {
            wanted.push(Wanted {
                group,
                kinds: vec![Kind::TypicalAbandoned],
                of: ExemplarOf::Abandoned(ticks),
                values: at(group, ticks, false),
            });
        }
    }
    wanted
}

/// The exemplars of each group (in `levels`' order) that `filter`, asked by `participant`,
/// counts in `table`. One indexed lookup per exemplar; an exemplar whose trial is gone
/// since the table was read (a withdrawal in between) is left out.
pub async fn find(
    pool: &sqlx::AnyPool,
    game: &str,
    measure: Measure,
    filter: &ResultsFilter,
    participant: &str,
    table: &GameCounts,
    levels: &Levels,
) -> sqlx::Result<Vec<Vec<Exemplar>>> {
    let mut found: Vec<Vec<Exemplar>> = vec![Vec::new(); levels.len()];
    for w in wanted(table, measure, filter, levels) {
        let Some(trial) = analysable::exemplar(pool, game, measure, filter, participant, &w.values, w.of).await? else {
            continue;
        };
        let (key, value) = match w.of {
            ExemplarOf::Result(key) => (key, measure.value_of(key)),
            ExemplarOf::Abandoned(ticks) => (ticks, Measure::CompletionTime.value_of(ticks)),
        };
        found[w.group].push(Exemplar {
            kinds: w.kinds,
            replay_url: paths::replay(&trial),
            trial,
            value,
            key,
        });
    }
    Ok(found)
}

/// The key of the exemplars a filter of the in-memory tables' kind (no dates, not "only
/// mine") has, for their memo in the table (`GameCounts::exemplars`).
pub fn memo_key(measure: Measure, filter: &ResultsFilter) -> String {
    format!(
        "{}|{}|{}|{:?}",
        filter.counted.name(),
        filter.origin.name(),
        cutoff_key(measure, filter),
        filter.bins
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trials::analysable::Tally;
    use crate::trials::filters::Counted;
    use crate::trials::kinds::{EndReason, Outcome};

    fn tally(parameter: u32, origin: Origin, outcome: Outcome, ticks: i64, n: u64) -> Tally {
        Tally {
            variant: "v".into(),
            parameter: ParameterValue::Integer(parameter),
            origin,
            outcome,
            end_reason: (outcome == Outcome::Abandoned).then_some(EndReason::Idle),
            result: (outcome == Outcome::Won).then_some(ticks),
            ticks,
            n,
        }
    }

    fn filter(query: &[(&str, &str)]) -> ResultsFilter {
        let pairs: Vec<(String, String)> = query.iter().map(|(k, v)| ((*k).into(), (*v).into())).collect();
        ResultsFilter::parse(&pairs, None).unwrap()
    }

    #[test]
    fn the_fastest_the_lower_median_the_slowest_and_the_typical_abandoned() {
        use Outcome::{Abandoned, Won};
        let table = GameCounts::of_tallies(
            vec![
                // Group 1–2: wins at 100, 200 (twice), 300, 400 ticks: n = 5, median 200.
                tally(1, Origin::Live, Won, 100, 1),
                tally(2, Origin::Live, Won, 200, 1),
                tally(1, Origin::Live, Won, 200, 1),
                tally(2, Origin::Live, Won, 300, 1),
                tally(1, Origin::Live, Won, 400, 1),
                // Slower than a 100 s cutoff: never an exemplar.
                tally(1, Origin::Live, Won, 7000, 1),
                // Imported: no input log to replay; they do not move the median either.
                tally(1, Origin::Imported, Won, 50, 9),
                // Abandoned after 30, 60, 90, 120 ticks: the lower median is 60.
                tally(2, Origin::Live, Abandoned, 30, 1),
                tally(2, Origin::Live, Abandoned, 60, 1),
                tally(1, Origin::Live, Abandoned, 90, 1),
                tally(1, Origin::Live, Abandoned, 120, 1),
                // Group 3–4: one win, the fastest, median and slowest at once.
                tally(3, Origin::Live, Won, 500, 1),
            ],
            Counted::All,
        );
        let levels = Levels::Bins(vec![1, 3, 4]);
        let f = filter(&[("trials", "all"), ("cutoff", "100")]);
        let wanted = wanted(&table, Measure::CompletionTime, &f, &levels);
        let brief: Vec<(usize, Vec<Kind>, ExemplarOf)> =
            wanted.iter().map(|w| (w.group, w.kinds.clone(), w.of)).collect();
        assert_eq!(
            brief,
            [
                (0, vec![Kind::Best], ExemplarOf::Result(100)),
                (0, vec![Kind::Median], ExemplarOf::Result(200)),
                (0, vec![Kind::Worst], ExemplarOf::Result(400)),
                (0, vec![Kind::TypicalAbandoned], ExemplarOf::Abandoned(60)),
                (1, vec![Kind::Best, Kind::Median, Kind::Worst], ExemplarOf::Result(500)),
            ]
        );
        let mut at_median = wanted[1].values.clone();
        at_median.sort_by_key(|v| v.to_string());
        assert_eq!(at_median, [ParameterValue::Integer(1), ParameterValue::Integer(2)]);
        // The default counts firsts only: this table has none.
        assert!(wanted_of(&table, &filter(&[])).is_empty());
        // `source=imported` has nothing to replay.
        assert!(wanted_of(&table, &filter(&[("trials", "all"), ("source", "imported")])).is_empty());
    }

    fn wanted_of(table: &GameCounts, f: &ResultsFilter) -> Vec<Wanted> {
        wanted(table, Measure::CompletionTime, f, &Levels::Bins(vec![1, 3, 4]))
    }

    #[test]
    fn exemplars_read_as_links_say() {
        let e = |kinds: Vec<Kind>, key| Exemplar {
            kinds,
            trial: "t".into(),
            replay_url: paths::replay("t"),
            value: 0.0,
            key,
        };
        assert_eq!(
            e(vec![Kind::Best], 738).text(Measure::CompletionTime),
            "fastest win, 12.3 s"
        );
        assert_eq!(
            e(vec![Kind::Best, Kind::Median], 738).text(Measure::CompletionTime),
            "fastest and median win, 12.3 s"
        );
        assert_eq!(
            e(vec![Kind::TypicalAbandoned], 2400).text(Measure::PercentSaved),
            "typical abandoned game, 40.0 s"
        );
        assert_eq!(
            e(vec![Kind::Worst], 8700).text(Measure::PercentSaved),
            "smallest share saved, 87 %"
        );
    }
}
