//! Each game's frequency table of completion times, kept in memory so a results page over a
//! million trials does not re-read a million rows. It is derived data, never the only copy:
//! every request first asks the database what changed (one cheap query), reads only the
//! trials verified since (by `verified_seq`, given out at verification) and the imported rows
//! inserted since (by their insertion number, `Backend::imported_seq`), and rebuilds from
//! scratch when anything else was updated or deleted (the `results_epoch` counter, bumped by
//! triggers). So several servers on one
//! database each stay exact. Trials pending or rejected by replay verification never enter.
//!
//! Requests with a date range or "only mine" select subsets the table does not keep; they
//! are answered by SQL directly (see [`super::query`]).

use std::collections::HashMap;
use std::sync::Arc;

use sqlx::AssertSqlSafe;

use crate::db::Store;
use swarm_core::game::ParameterValue;
use tokio::sync::Mutex;

use super::filters::ResultsFilter;
use super::query::Counts;

/// Trials of one parameter value: completion ticks → how many, by origin and outcome.
#[derive(Debug, Default)]
pub struct ParameterCounts {
    pub live_won: HashMap<i64, u64>,
    pub imported_won: HashMap<i64, u64>,
    pub ai_won: HashMap<i64, u64>,
    pub live_abandoned: u64,
    pub imported_abandoned: u64,
    pub ai_abandoned: u64,
}

/// Where a trial of the table came from (`analysis_trials.origin`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum RowOrigin {
    Live,
    Imported,
    Ai,
}

/// One game's table, as of `epoch`, the last verification and the last imported trial (by
/// insertion number) it has read.
#[derive(Debug, Default)]
pub struct GameCounts {
    epoch: i64,
    verified_seq: i64,
    imported_seq: i64,
    /// Keyed by the parameter as stored (JSON text); values that do not parse are left out.
    pub by_parameter: HashMap<String, (ParameterValue, ParameterCounts)>,
}

impl GameCounts {
    fn add(&mut self, parameter: String, from: RowOrigin, won: bool, ticks: i64, n: u64) {
        let entry = match self.by_parameter.get_mut(&parameter) {
            Some(e) => e,
            None => {
                let Ok(value) = serde_json::from_str::<ParameterValue>(&parameter) else {
                    return;
                };
                self.by_parameter
                    .entry(parameter)
                    .or_insert((value, ParameterCounts::default()))
            }
        };
        let counts = &mut entry.1;
        let (won_counts, abandoned) = match from {
            RowOrigin::Live => (&mut counts.live_won, &mut counts.live_abandoned),
            RowOrigin::Imported => (&mut counts.imported_won, &mut counts.imported_abandoned),
            RowOrigin::Ai => (&mut counts.ai_won, &mut counts.ai_abandoned),
        };
        if won {
            *won_counts.entry(ticks).or_default() += n;
        } else {
            *abandoned += n;
        }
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

type Row = (String, String, i64, i64, i64);

impl ResultsCache {
    pub async fn game(&self, store: &Store, game: &'static str) -> sqlx::Result<Locked> {
        let pool = &store.pool;
        // Imported trials are numbered in insertion order by a column each store has its own way.
        let seq = store.backend.imported_seq();
        let slot = Arc::clone(self.games.lock().await.entry(game).or_default());
        let mut counts = slot.lock_owned().await;
        // `verified_seq IS NOT NULL`: the maximum comes off the partial index (without it,
        // SQLite scans every trial).
        let (epoch, verified_seq, imported_seq): (i64, i64, i64) = sqlx::query_as(AssertSqlSafe(format!(
            "SELECT (SELECT epoch FROM results_epoch WHERE id = 1), \
             (SELECT COALESCE(MAX(verified_seq), 0) FROM trials WHERE verified_seq IS NOT NULL), \
             (SELECT COALESCE(MAX({seq}), 0) FROM imported_trials)",
        )))
        .fetch_one(pool)
        .await?;
        let fresh = counts.epoch != epoch || counts.verified_seq > verified_seq || counts.imported_seq > imported_seq;
        if fresh {
            *counts = GameCounts {
                epoch,
                ..GameCounts::default()
            };
        }
        if counts.verified_seq < verified_seq {
            let rows: Vec<Row> = sqlx::query_as(
                "SELECT parameter, outcome, completion_ticks, CASE WHEN source = 'ai' THEN 1 ELSE 0 END AS ai, COUNT(*) FROM trials \
                 WHERE game = $1 AND status = 'verified' AND verified_seq > $2 AND verified_seq <= $3 \
                 GROUP BY parameter, outcome, completion_ticks, ai",
            )
            .bind(game)
            .bind(counts.verified_seq)
            .bind(verified_seq)
            .fetch_all(pool)
            .await?;
            for (parameter, outcome, ticks, ai, n) in rows {
                let from = if ai == 1 { RowOrigin::Ai } else { RowOrigin::Live };
                counts.add(parameter, from, outcome == "won", ticks, n.max(0) as u64);
            }
            counts.verified_seq = verified_seq;
        }
        if counts.imported_seq < imported_seq {
            let rows: Vec<(String, i64, i64)> = sqlx::query_as(AssertSqlSafe(format!(
                "SELECT parameter, completion_ticks, COUNT(*) FROM imported_trials \
                 WHERE game = $1 AND {seq} > $2 AND {seq} <= $3 GROUP BY parameter, completion_ticks",
            )))
            .bind(game)
            .bind(counts.imported_seq)
            .bind(imported_seq)
            .fetch_all(pool)
            .await?;
            for (parameter, ticks, n) in rows {
                counts.add(parameter, RowOrigin::Imported, true, ticks, n.max(0) as u64);
            }
            counts.imported_seq = imported_seq;
        }
        Ok(counts)
    }
}

/// The counts of `filter` (its origin and cutoff; no dates, not "mine") and its won trials
/// within the cutoff as (value, ticks, how many).
pub fn select<'a>(
    table: &'a GameCounts,
    filter: &ResultsFilter,
) -> (Counts, impl Iterator<Item = (&'a ParameterValue, i64, u64)> + 'a) {
    let wanted = |origin: &str| filter.origin.selects(origin);
    let (live, imported, ai) = (wanted("live"), wanted("imported"), wanted("ai"));
    let cutoff = filter.cutoff_ticks();
    let mut counts = Counts::default();
    for (_, c) in table.by_parameter.values() {
        for (wanted, won, abandoned, total) in [
            (live, &c.live_won, c.live_abandoned, &mut counts.live),
            (imported, &c.imported_won, c.imported_abandoned, &mut counts.imported),
            (ai, &c.ai_won, c.ai_abandoned, &mut counts.ai),
        ] {
            if !wanted {
                continue;
            }
            for (ticks, n) in won {
                if *ticks <= cutoff {
                    counts.analysed += n;
                } else {
                    counts.excluded += n;
                }
                *total += n;
            }
            counts.abandoned += abandoned;
            *total += abandoned;
        }
    }
    let won = table.by_parameter.values().flat_map(move |(value, c)| {
        let live_won = c.live_won.iter().filter(move |_| live);
        let imported_won = c.imported_won.iter().filter(move |_| imported);
        let ai_won = c.ai_won.iter().filter(move |_| ai);
        live_won
            .chain(imported_won)
            .chain(ai_won)
            .filter(move |(ticks, _)| **ticks <= cutoff)
            .map(move |(ticks, n)| (value, *ticks, *n))
    });
    (counts, won)
}
