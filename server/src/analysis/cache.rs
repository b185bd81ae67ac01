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
//! Requests with a date range or "only mine" select subsets the table does not keep; they
//! are answered by SQL directly.

use std::collections::HashMap;
use std::sync::Arc;

use swarm_core::game::{GameDefinition, Measure, ParameterValue};
use swarm_core::rng::SimRng;
use tokio::sync::Mutex;

use crate::db::Store;
use crate::trials::analysable::{self, cutoff_key, Counts, Tally, Versions};
use crate::trials::attrition::Fate;
use crate::trials::filters::ResultsFilter;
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
    pub trials: u64,
    pub max_result: i64,
}

impl OriginCounts {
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

/// One game's table, as of the versions it has read.
#[derive(Debug, Default)]
pub struct GameCounts {
    read: Versions,
    /// Keyed by the game's variant (the force scaling of "Varying number"; the others have one).
    pub by_variant: HashMap<String, Levels>,
}

impl GameCounts {
    /// Counts a tally in (the table's reads, and tests building a table).
    pub(crate) fn add(&mut self, t: Tally) {
        let levels = self.by_variant.entry(t.variant).or_default();
        let counts = levels.entry(t.parameter).or_default().of_mut(t.origin);
        if let Some(key) = t.result {
            *counts.results.entry(key).or_default() += t.n;
            counts.max_result = counts.max_result.max(key);
        }
        match t.outcome {
            Outcome::Won => counts.won += t.n,
            Outcome::Abandoned => {
                counts.abandoned += t.n;
                *counts.abandoned_by.entry(t.end_reason).or_default() += t.n;
            }
        }
        counts.trials += t.n;
    }

    /// Every level of every variant.
    pub fn levels(&self) -> impl Iterator<Item = (&ParameterValue, &ParameterCounts)> {
        self.by_variant.values().flat_map(HashMap::iter)
    }

    /// The levels of one variant.
    pub fn variant(&self, variant: &str) -> Option<&Levels> {
        self.by_variant.get(variant)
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
        if counts.read.verified_seq < now.verified_seq {
            for tally in
                analysable::verified_between(store, game, measure, counts.read.verified_seq, now.verified_seq).await?
            {
                counts.add(tally);
            }
            counts.read.verified_seq = now.verified_seq;
        }
        if counts.read.imported_seq < now.imported_seq {
            for tally in analysable::imported_between(store, game, counts.read.imported_seq, now.imported_seq).await? {
                counts.add(tally);
            }
            counts.read.imported_seq = now.imported_seq;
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

/// The counts of `filter` (its origin and cutoff; no dates, not "mine") and its trials with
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
    for (_, c) in table.levels() {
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
    let results = table.levels().flat_map(move |(value, c)| {
        let origins = origins.clone();
        origins
            .into_iter()
            .flat_map(move |origin| c.of(origin).results.iter().map(move |(key, n)| (value, *key, *n)))
    });
    (counts, results)
}
