//! Each game's frequency table of the analysable trials' results (completion times, or the
//! shares saved where the game measures that), kept in memory so
//! a results page or an end screen over a million trials does not re-read a million rows.
//! It is derived data, never the only copy: every request first asks the database what
//! changed (one cheap query), reads only the trials verified since (by `verified_seq`, given
//! out at verification) and the imported rows inserted since (by their insertion number,
//! `Backend::imported_seq`), and rebuilds from scratch when anything else was updated or
//! deleted (the `results_epoch` counter, bumped by triggers). So several servers on one
//! database each stay exact. Trials pending or rejected by replay verification never enter.
//! The reads are `crate::trials::analysable`'s.
//!
//! Each table is kept twice: every verified trial, and each participant's first verified
//! trial per level (`trials=first`, the default; `crate::trials::filters::Counted`).
//! "First" is by start, not by verdict: a trial verified after a later one of the same
//! participant at the same level replaces it. So each read of new verdicts also reads the
//! verified trials of the participants they belong to (a few each), finds per level which
//! trial was first before and which is first now, and moves the count from the one to the
//! other where they differ ([`first_changes`]). A rebuild ranks in the database and reads
//! the firsts' tallies; imported trials, inserted only by an import, are ranked again
//! whenever one adds rows.
//!
//! Requests with a date range or "only mine" select subsets the table does not keep; they
//! are answered by SQL directly.

use std::collections::HashMap;
use std::sync::Arc;

use swarm_core::game::{GameDefinition, Measure, ParameterValue};
use swarm_core::rng::SimRng;
use tokio::sync::Mutex;

use super::exemplar::Exemplar;
use crate::db::Store;
use crate::trials::analysable::{self, cutoff_key, Counts, Firsts, ParticipantLevel, Played, Tally, Versions};
use crate::trials::attrition::Fate;
use crate::trials::filters::{Counted, ResultsFilter};
use crate::trials::kinds::{EndReason, Origin, Outcome, Status};
use crate::trials::start::PlayedLevels;

/// Trials of one origin at one parameter value: result key (`Measure::key_scale`: the
/// completion ticks of a win, or the share saved) → how many, how many won, how many
/// abandoned (and by how they ended), all of them, and the largest result key (0: none).
#[derive(Debug, Default)]
pub struct OriginCounts {
    pub results: HashMap<i64, u64>,
    pub won: u64,
    pub abandoned: u64,
    /// The abandoned trials by end reason (`None`: verified before end reasons were stored).
    pub abandoned_by: HashMap<Option<EndReason>, u64>,
    /// The abandoned trials by how long they ran (completion ticks) → how many: the typical
    /// abandoned trial's replay (`crate::analysis::exemplars`).
    pub abandoned_ticks: HashMap<i64, u64>,
    pub trials: u64,
    pub max_result: i64,
}

impl OriginCounts {
    /// Counts `t` in, or out again when `remove` (the largest result stays: a bound).
    fn count(&mut self, t: &Tally, remove: bool) {
        fn step(n: &mut u64, by: u64, remove: bool) {
            *n = if remove { n.saturating_sub(by) } else { *n + by };
        }
        if let Some(key) = t.result {
            let at = self.results.entry(key).or_default();
            step(at, t.n, remove);
            if *at == 0 {
                self.results.remove(&key);
            }
            self.max_result = self.max_result.max(key);
        }
        match t.outcome {
            Outcome::Won => step(&mut self.won, t.n, remove),
            Outcome::Abandoned => {
                step(&mut self.abandoned, t.n, remove);
                step(self.abandoned_by.entry(t.end_reason).or_default(), t.n, remove);
                let at = self.abandoned_ticks.entry(t.ticks).or_default();
                step(at, t.n, remove);
                if *at == 0 {
                    self.abandoned_ticks.remove(&t.ticks);
                }
            }
        }
        step(&mut self.trials, t.n, remove);
    }

    /// Trials whose page went away while they ran.
    pub fn left(&self) -> u64 {
        self.abandoned_by.get(&Some(EndReason::Left)).copied().unwrap_or(0)
    }
}

/// Trials of one parameter value, by origin.
#[derive(Debug, Default)]
pub struct ParameterCounts {
    live: OriginCounts,
    imported: OriginCounts,
    ai: OriginCounts,
}

impl ParameterCounts {
    pub fn of(&self, origin: Origin) -> &OriginCounts {
        match origin {
            Origin::Live => &self.live,
            Origin::Imported => &self.imported,
            Origin::Ai => &self.ai,
        }
    }

    fn of_mut(&mut self, origin: Origin) -> &mut OriginCounts {
        match origin {
            Origin::Live => &mut self.live,
            Origin::Imported => &mut self.imported,
            Origin::Ai => &mut self.ai,
        }
    }
}

/// One variant's trials, by parameter value (values that do not parse are in no tally).
pub type Levels = HashMap<ParameterValue, ParameterCounts>;

/// Trials by variant (the force scaling of "Varying number"; the others have one).
pub type Variants = HashMap<String, Levels>;

/// One game's table, as of the versions it has read.
#[derive(Debug, Default)]
pub struct GameCounts {
    read: Versions,
    /// Every verified (and imported) trial.
    pub by_variant: Variants,
    /// Each participant's first verified (or imported) trial per level.
    pub first_by_variant: Variants,
    /// The exemplar replays found for the filters asked since the table last changed
    /// (`exemplars::memo_key`), so a page over an unchanged table looks none up again.
    pub exemplars: HashMap<String, Vec<Vec<Exemplar>>>,
}

/// Exemplar memos a table keeps at most (a cutoff is any number: each is a key); more, and
/// the memo starts again.
pub const EXEMPLAR_MEMOS: usize = 64;

fn count_in(variants: &mut Variants, t: &Tally, remove: bool) {
    let levels = variants.entry(t.variant.clone()).or_default();
    levels
        .entry(t.parameter.clone())
        .or_default()
        .of_mut(t.origin)
        .count(t, remove);
}

impl GameCounts {
    /// Counts a tally in (the table's reads, and tests building a table).
    pub(crate) fn add(&mut self, t: Tally) {
        count_in(&mut self.by_variant, &t, false);
    }

    /// A table of `tallies` alone, counted as trials `counted` selects: a filter's the
    /// in-memory tables cannot answer (dates, "only mine"), which `select` counts alike.
    pub fn of_tallies(tallies: Vec<Tally>, counted: Counted) -> Self {
        let mut table = Self::default();
        for t in tallies {
            match counted {
                Counted::All => table.add(t),
                Counted::FirstPerParticipant => table.count_first(&t, false),
            }
        }
        table
    }

    /// Counts a participant's first trial at a level in, or out again.
    pub(crate) fn count_first(&mut self, t: &Tally, remove: bool) {
        count_in(&mut self.first_by_variant, t, remove);
    }

    /// The trials `counted` selects, by variant.
    pub fn counted(&self, counted: Counted) -> &Variants {
        match counted {
            Counted::All => &self.by_variant,
            Counted::FirstPerParticipant => &self.first_by_variant,
        }
    }

    /// The levels of one variant among the trials `counted` selects.
    pub fn variant_of(&self, counted: Counted, variant: &str) -> Option<&Levels> {
        self.counted(counted).get(variant)
    }

    /// The verification number the table has read up to.
    pub fn verified_upto(&self) -> i64 {
        self.read.verified_seq
    }

    /// Every level of every variant.
    pub fn levels(&self) -> impl Iterator<Item = (&ParameterValue, &ParameterCounts)> {
        self.by_variant.values().flat_map(HashMap::iter)
    }

    /// Whether the table holds the trial verified as number `verified_seq` (`None`: not
    /// verified, so not held).
    pub fn holds(&self, verified_seq: Option<i64>) -> bool {
        verified_seq.is_some_and(|seq| seq <= self.read.verified_seq)
    }

    /// How many analysable trials people played here at `level` (won or abandoned, every
    /// variant): what the balanced assignment evens out. Trials whose page went away while
    /// they ran do not count: a level that players leave must not look played.
    pub fn live_trials_at(&self, level: &ParameterValue) -> u64 {
        self.levels()
            .filter(|(value, _)| *value == level)
            .map(|(_, c)| {
                let live = c.of(Origin::Live);
                live.trials - live.left()
            })
            .sum()
    }

    /// People's verified trials played here, by parameter value and how they ended (every
    /// variant): the verified part of the attrition table (`crate::trials::attrition`).
    pub fn live_fates(&self) -> impl Iterator<Item = (&ParameterValue, Fate, u64)> + '_ {
        self.levels().flat_map(|(value, c)| {
            let live = c.of(Origin::Live);
            let won = (Fate::Won, live.won);
            let abandoned = live.abandoned_by.iter().filter_map(|(reason, n)| {
                let fate = Fate::of_record(Status::Verified, Outcome::Abandoned, *reason)?;
                Some((fate, *n))
            });
            std::iter::once(won)
                .chain(abandoned)
                .filter(|(_, n)| *n > 0)
                .map(move |(fate, n)| (value, fate, n))
        })
    }
}

/// How the first trials change with the verdicts after number `after`, given every verified
/// trial of the participants those belong to: per level, the first trial before them is
/// counted out (`true`) and the first now counted in (`false`), where the two differ.
fn first_changes(played: &[Played], after: i64) -> Vec<(&Tally, bool)> {
    // Per level: the first among the trials read before, and the first of all.
    let mut firsts: HashMap<&ParticipantLevel, (Option<&Played>, &Played)> = HashMap::new();
    for p in played {
        let earlier = |other: &Played| p.order < other.order;
        let entry = firsts.entry(&p.level).or_insert((None, p));
        if p.order < entry.1.order {
            entry.1 = p;
        }
        if p.verified_seq <= after && entry.0.is_none_or(earlier) {
            entry.0 = Some(p);
        }
    }
    let mut changes = Vec::new();
    for (before, now) in firsts.into_values() {
        if before.is_some_and(|b| b.order == now.order) {
            continue;
        }
        if let Some(before) = before {
            changes.push((&before.tally, true));
        }
        changes.push((&now.tally, false));
    }
    changes
}

/// The tables of every game, shared by the requests of one server.
#[derive(Default)]
pub struct ResultsCache {
    games: Mutex<HashMap<&'static str, Arc<Mutex<GameCounts>>>>,
}

/// A game's table brought up to date, locked for the caller while it computes its report
/// (requests for one game wait for each other rather than read the database twice).
pub type Locked = tokio::sync::OwnedMutexGuard<GameCounts>;

impl ResultsCache {
    pub async fn game(&self, store: &Store, game: &'static str) -> sqlx::Result<Locked> {
        let measure = swarm_core::games::find(game).map(|g| g.measure).unwrap_or_default();
        let slot = Arc::clone(self.games.lock().await.entry(game).or_default());
        let mut counts = slot.lock_owned().await;
        let now = analysable::versions(store).await?;
        let fresh = counts.read.epoch != now.epoch
            || counts.read.verified_seq > now.verified_seq
            || counts.read.imported_seq > now.imported_seq;
        if fresh {
            *counts = GameCounts {
                read: Versions {
                    epoch: now.epoch,
                    ..Versions::default()
                },
                ..GameCounts::default()
            };
        }
        let after = counts.read.verified_seq;
        let read = counts.read;
        if after < now.verified_seq {
            for tally in analysable::verified_between(store, game, measure, after, now.verified_seq).await? {
                counts.add(tally);
            }
            if after == 0 {
                let which = Firsts::Verified { upto: now.verified_seq };
                for tally in analysable::first_tallies(store, game, measure, which).await? {
                    counts.count_first(&tally, false);
                }
            } else {
                let played =
                    analysable::verified_of_new_participants(store, game, measure, after, now.verified_seq).await?;
                for (tally, remove) in first_changes(&played, after) {
                    counts.count_first(tally, remove);
                }
            }
            counts.read.verified_seq = now.verified_seq;
        }
        if counts.read.imported_seq < now.imported_seq {
            for tally in analysable::imported_between(store, game, counts.read.imported_seq, now.imported_seq).await? {
                counts.add(tally);
            }
            for levels in counts.first_by_variant.values_mut() {
                for c in levels.values_mut() {
                    c.imported = OriginCounts::default();
                }
            }
            let which = Firsts::Imported { upto: now.imported_seq };
            for tally in analysable::first_tallies(store, game, measure, which).await? {
                counts.count_first(&tally, false);
            }
            counts.read.imported_seq = now.imported_seq;
        }
        if counts.read != read {
            counts.exemplars.clear();
        }
        Ok(counts)
    }
}

/// The balanced assignment's draw (`crate::trials::start`): the analysable trials people
/// played here at each level (the controller's trials, those awaiting or failing
/// verification and those left while running do not steer the assignment).
impl PlayedLevels for ResultsCache {
    async fn draw_balanced(
        &self,
        store: &Store,
        game: &'static GameDefinition,
        rng: &mut SimRng,
    ) -> sqlx::Result<ParameterValue> {
        let table = self.game(store, game.name).await?;
        Ok(game.domain.draw_balanced(|level| table.live_trials_at(level), rng))
    }
}

/// Builds every game's table in the background, so that no player's end screen or results
/// page after a start waits for it (seconds over a million trials). A request that comes
/// first builds its game's table itself; the other waits for it, never reads twice.
pub fn warm(cache: Arc<ResultsCache>, store: Store) {
    tokio::spawn(async move {
        let games = swarm_core::games::all()
            .into_iter()
            .chain(swarm_core::games::controller_worlds().iter().copied());
        for game in games {
            if let Err(e) = cache.game(&store, game.name).await {
                tracing::warn!(game = game.name, "results table not built ahead: {e}");
            }
        }
    });
}

/// The counts of `filter` (its origin, cutoff and trials counted; no dates, not "mine") and its trials with
/// a result as (value, result key, how many), wins slower than the cutoff too (the report
/// counts them per group and leaves them out).
pub fn select<'a>(
    table: &'a GameCounts,
    measure: Measure,
    filter: &ResultsFilter,
) -> (Counts, impl Iterator<Item = (&'a ParameterValue, i64, u64)> + 'a) {
    let cutoff = cutoff_key(measure, filter);
    let origins: Vec<Origin> = Origin::ALL.into_iter().filter(|o| filter.origin.selects(*o)).collect();
    let mut counts = Counts::default();
    let variants = table.counted(filter.counted);
    let levels = move || variants.values().flat_map(HashMap::iter);
    for (_, c) in levels() {
        for origin in &origins {
            let of = c.of(*origin);
            let mut with_result = 0;
            for (key, n) in &of.results {
                counts.add(*origin, true, *key > cutoff, *n);
                with_result += n;
            }
            counts.add(*origin, false, false, of.trials - with_result);
        }
    }
    let results = levels().flat_map(move |(value, c)| {
        let origins = origins.clone();
        origins
            .into_iter()
            .flat_map(move |origin| c.of(origin).results.iter().map(move |(key, n)| (value, *key, *n)))
    });
    (counts, results)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn played(participant: &str, parameter: u32, start: &str, seq: i64, ticks: i64) -> Played {
        Played {
            level: ("live".into(), participant.into(), "v".into(), parameter.to_string()),
            order: (Some(start.into()), start.into(), format!("{participant}-{start}")),
            verified_seq: seq,
            tally: Tally {
                variant: "v".into(),
                parameter: ParameterValue::Integer(parameter),
                origin: Origin::Live,
                outcome: Outcome::Won,
                end_reason: None,
                result: Some(ticks),
                ticks,
                n: 1,
            },
        }
    }

    fn first_results(table: &GameCounts) -> Vec<i64> {
        let mut keys: Vec<i64> = table
            .counted(Counted::FirstPerParticipant)
            .values()
            .flat_map(|l| l.values())
            .flat_map(|c| {
                c.of(Origin::Live)
                    .results
                    .iter()
                    .flat_map(|(k, n)| std::iter::repeat_n(*k, *n as usize))
            })
            .collect();
        keys.sort_unstable();
        keys
    }

    #[test]
    fn a_later_verdict_on_an_earlier_start_replaces_the_first() {
        let mut table = GameCounts::default();
        // Verdict 1: a's trial started at 2, the first a has at level 30.
        let read1 = [played("a", 30, "2", 1, 200)];
        for (t, remove) in first_changes(&read1, 0) {
            table.count_first(t, remove);
        }
        assert_eq!(first_results(&table), [200]);
        // Verdicts 2 and 3: a's trial started at 1 (earlier, verified later), another of a's
        // started at 3, and b's first.
        let read2 = [
            played("a", 30, "2", 1, 200),
            played("a", 30, "1", 2, 100),
            played("a", 30, "3", 3, 300),
            played("b", 30, "5", 3, 500),
        ];
        for (t, remove) in first_changes(&read2, 1) {
            table.count_first(t, remove);
        }
        assert_eq!(first_results(&table), [100, 500], "a once (the earliest start), b once");
        // Verdict 4: a later trial of a at another level is a first there; level 30 is unchanged.
        let read3 = [
            played("a", 30, "2", 1, 200),
            played("a", 30, "1", 2, 100),
            played("a", 30, "3", 3, 300),
            played("a", 31, "4", 4, 400),
        ];
        assert_eq!(first_changes(&read3, 3).len(), 1);
        for (t, remove) in first_changes(&read3, 3) {
            table.count_first(t, remove);
        }
        assert_eq!(first_results(&table), [100, 400, 500]);
        let level30 = &table.first_by_variant["v"][&ParameterValue::Integer(30)];
        assert_eq!((level30.of(Origin::Live).won, level30.of(Origin::Live).trials), (2, 2));
    }
}
