//! The analysable trials: verified by replay (live, and the automatic controller's under
//! `source=ai`) and imported. What anyone but a trial's sender sees of the site's trials
//! goes through here: the results pages and their JSON (by SQL for a filter the in-memory
//! tables do not keep, and the tables' own reads), the results index, the trials toward a
//! completion code. Pending trials wait for their verdict; rejected ones never count.
//!
//! Everything is aggregated in the database (counts per outcome, and per parameter value
//! the number of trials at each completion time), so a million trials come back as at most
//! a few thousand rows and never as a million values.

use sqlx::{AnyPool, AssertSqlSafe, Row};
use swarm_core::game::{Measure, ParameterValue};
use swarm_core::input::InputLog;

use super::columns::JsonText;
use super::filters::{ResultsFilter, SourceFilter};
use super::kinds::{
    EndReason, Origin, Outcome, Status, AI_SOURCE, ANALYSABLE, HUMAN_SOURCE, NOT_LEFT, ORIGIN_OF_SOURCE, PENDING,
    UNVERIFIED, VERIFIED, WON,
};
use super::sql::{bind_all, Bind};
use crate::db::Store;

/// The `WHERE` clause of a filter (over the `analysis_trials` view) and its values.
pub(super) struct Where {
    pub sql: String,
    pub binds: Vec<Bind>,
}

/// What the statistics read: every trial (`analysis_trials`), or for "only mine" the
/// participant's own live trials, through the participant index (a participant has few).
fn from_clause(filter: &ResultsFilter, participant: &str) -> (String, Vec<Bind>) {
    if filter.mine {
        (
            format!(
                "(SELECT {ORIGIN_OF_SOURCE} AS origin, status, participant_id AS participant, game, parameter, \
                 outcome, completion_ticks, score, created_at FROM trials WHERE participant_id = ?) AS mine"
            ),
            vec![Bind::Text(participant.to_owned())],
        )
    } else {
        ("analysis_trials".to_owned(), Vec::new())
    }
}

/// The filter's days, on `created_at` (the same column in `trials` and `analysis_trials`).
pub(super) fn push_days(sql: &mut String, binds: &mut Vec<Bind>, filter: &ResultsFilter) {
    push_days_of("created_at", sql, binds, filter);
}

/// The filter's days, on the timestamp column `column`.
pub(super) fn push_days_of(column: &str, sql: &mut String, binds: &mut Vec<Bind>, filter: &ResultsFilter) {
    if let Some(from) = &filter.from {
        sql.push_str(&format!(" AND {column} >= ?"));
        binds.push(Bind::Text(from.clone()));
    }
    if let Some(to) = &filter.to {
        // Timestamps are ISO 8601 text: every instant of day `to` sorts below `to` + "U"
        // ("2013-10-14T..." < "2013-10-14U"), the next day above it.
        sql.push_str(&format!(" AND {column} < ?"));
        binds.push(Bind::Text(format!("{to}U")));
    }
}

/// The filter's `WHERE` clause over trials of `statuses` (an SQL condition on `status`).
pub(super) fn where_clause(statuses: &str, game: Option<&str>, filter: &ResultsFilter, participant: &str) -> Where {
    let mut sql = String::from(statuses);
    let mut binds = vec![];
    if let Some(game) = game {
        sql.push_str(" AND game = ?");
        binds.push(Bind::Text(game.to_owned()));
    }
    push_days(&mut sql, &mut binds, filter);
    sql.push_str(" AND ");
    sql.push_str(&filter.origin.sql());
    if filter.mine {
        // Imported participant values are the original site's, never one of ours.
        sql.push_str(" AND origin <> ? AND participant = ?");
        binds.push(Bind::Text(Origin::Imported.as_str().to_owned()));
        binds.push(Bind::Text(participant.to_owned()));
    }
    Where { sql, binds }
}

/// The condition on `trials.source` of a filter's live or AI trials; `None` when it
/// selects imported trials only (which are not in `trials`).
pub(super) fn trials_source(filter: &ResultsFilter) -> Option<&'static str> {
    match filter.origin {
        SourceFilter::Imported => None,
        SourceFilter::Ai => Some(AI_SOURCE),
        SourceFilter::All | SourceFilter::Live => Some(HUMAN_SOURCE),
    }
}

/// How many trials the filter selects, by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct Counts {
    /// Trials with a result within the cutoff: the ones analysed (wins, for a time; trials
    /// that ran to their end, for a share saved).
    pub analysed: u64,
    /// Wins slower than the cutoff (a time measure's only).
    pub excluded: u64,
    /// Trials without a result (given up: paused too long, or left; for a time measure
    /// also the time limit).
    pub abandoned: u64,
    /// Of all of the above: played on this site, imported, and the automatic controller's.
    pub live: u64,
    pub imported: u64,
    pub ai: u64,
    /// Trials of the filter not (or not yet) analysed: awaiting replay verification, and
    /// rejected by it. Not part of any of the above.
    pub pending: u64,
    pub rejected: u64,
}

impl Counts {
    /// Won trials, analysed or not.
    pub fn completed(&self) -> u64 {
        self.analysed + self.excluded
    }

    /// Adds `n` trials of `origin`: with a result or not, beyond the cutoff or not.
    pub fn add(&mut self, origin: Origin, has_result: bool, slow: bool, n: u64) {
        match (has_result, slow) {
            (true, false) => self.analysed += n,
            (true, true) => self.excluded += n,
            (false, _) => self.abandoned += n,
        }
        match origin {
            Origin::Live => self.live += n,
            Origin::Ai => self.ai += n,
            Origin::Imported => self.imported += n,
        }
    }
}

fn count(n: i64) -> u64 {
    u64::try_from(n).unwrap_or(0)
}

/// The SQL condition of a trial with a result under `measure` (see [`result_key`]).
pub(super) fn has_result(measure: Measure) -> &'static str {
    match measure {
        Measure::CompletionTime => WON,
        Measure::PercentSaved => "score IS NOT NULL",
    }
}

/// A trial's result as `measure` keys it (`Measure::key_scale`), from its row's completion
/// ticks and score; `None`: the trial has no result under it. The one place the two
/// columns become a result, for the SQL paths and the in-memory tables alike.
pub fn result_key(measure: Measure, outcome: Outcome, ticks: i64, score: Option<f64>) -> Option<i64> {
    match measure {
        Measure::CompletionTime => (outcome == Outcome::Won).then_some(ticks),
        Measure::PercentSaved => score.map(Measure::key_of_score),
    }
}

/// The largest key the filter's cutoff lets in: its time for a time measure, anything for
/// a share (the cutoff is on time only).
pub fn cutoff_key(measure: Measure, filter: &ResultsFilter) -> i64 {
    if measure.is_time() {
        filter.cutoff_ticks()
    } else {
        i64::MAX
    }
}

/// The analysable trials of the filter, counted by kind.
pub async fn counts(
    pool: &AnyPool,
    game: &str,
    measure: Measure,
    filter: &ResultsFilter,
    participant: &str,
) -> sqlx::Result<Counts> {
    let w = where_clause(ANALYSABLE, Some(game), filter, participant);
    let (from, from_binds) = from_clause(filter, participant);
    // The cutoff is a time: a share saved is never beyond it.
    let (slow, mut binds) = if measure.is_time() {
        ("completion_ticks > ?", vec![Bind::Int(filter.cutoff_ticks())])
    } else {
        ("1 = 0", Vec::new())
    };
    let has = has_result(measure);
    let sql = format!(
        "SELECT origin, CASE WHEN {has} THEN 1 ELSE 0 END AS has_result, \
         CASE WHEN {slow} THEN 1 ELSE 0 END AS slow, COUNT(*) AS n \
         FROM {from} WHERE {} GROUP BY origin, has_result, slow",
        w.sql
    );
    binds.extend(from_binds);
    binds.extend(w.binds);
    let rows = bind_all!(sqlx::query(AssertSqlSafe(crate::db::numbered(&sql))), binds)
        .fetch_all(pool)
        .await?;
    let mut counts = Counts::default();
    for row in rows {
        let origin: String = row.try_get("origin")?;
        let Some(origin) = Origin::from_name(&origin) else {
            continue;
        };
        counts.add(
            origin,
            row.try_get::<i64, _>("has_result")? == 1,
            row.try_get::<i64, _>("slow")? == 1,
            count(row.try_get("n")?),
        );
    }
    Ok(counts)
}

/// The analysable trials of the filter with a result, as (parameter, result key, how
/// many; values that do not parse are left out): wins slower than the cutoff too, which the report counts per group and leaves
/// out. The range `completion_ticks >= 0` holds for every row (a CHECK of both tables) and
/// is there for SQLite's planner: without a bound on the ticks it reads "only mine" from
/// the game's index in parameter order, every trial of the game, instead of the
/// participant's own.
pub async fn result_tallies(
    pool: &AnyPool,
    game: &str,
    measure: Measure,
    filter: &ResultsFilter,
    participant: &str,
) -> sqlx::Result<Vec<(ParameterValue, i64, u64)>> {
    let w = where_clause(ANALYSABLE, Some(game), filter, participant);
    let (from, mut binds) = from_clause(filter, participant);
    let sql = format!(
        "SELECT parameter, outcome, completion_ticks, score, COUNT(*) FROM {from} \
         WHERE {} AND {} AND completion_ticks >= 0 GROUP BY parameter, outcome, completion_ticks, score",
        w.sql,
        has_result(measure)
    );
    binds.extend(w.binds);
    type Row = (String, String, i64, Option<f64>, i64);
    let rows: Vec<Row> = bind_all!(sqlx::query_as(AssertSqlSafe(crate::db::numbered(&sql))), binds)
        .fetch_all(pool)
        .await?;
    Ok(rows
        .into_iter()
        .filter_map(|(p, outcome, ticks, score, n)| {
            let key = result_key(measure, Outcome::from_name(&outcome)?, ticks, score)?;
            Some((JsonText::parse(&p).ok()?, key, count(n)))
        })
        .collect())
}

/// How many of the filter's trials await verification and how many it rejected (counts
/// only: which trials they are is their senders' business). Read from `trials` (imported
/// trials are neither) through the partial index `trials_unverified`, whose condition the
/// query repeats word for word: they are few, the verified ones many.
pub async fn unverified(
    pool: &AnyPool,
    game: &str,
    filter: &ResultsFilter,
    participant: &str,
) -> sqlx::Result<(u64, u64)> {
    let Some(source) = trials_source(filter) else {
        return Ok((0, 0));
    };
    let mut sql = format!("SELECT status, COUNT(*) FROM trials WHERE game = ? AND {UNVERIFIED} AND {source}");
    let mut binds = vec![Bind::Text(game.to_owned())];
    push_days(&mut sql, &mut binds, filter);
    if filter.mine {
        sql.push_str(" AND participant_id = ?");
        binds.push(Bind::Text(participant.to_owned()));
    }
    sql.push_str(" GROUP BY status");
    let rows: Vec<(String, i64)> = bind_all!(sqlx::query_as(AssertSqlSafe(crate::db::numbered(&sql))), binds)
        .fetch_all(pool)
        .await?;
    let of = |status: Status| {
        rows.iter()
            .find(|(s, _)| s == status.as_str())
            .map_or(0, |(_, n)| count(*n))
    };
    Ok((of(Status::Pending), of(Status::Rejected)))
}

/// How many analysable trials each game has, by origin (the results index).
pub async fn trials_per_game(pool: &AnyPool) -> sqlx::Result<Vec<(String, Origin, u64)>> {
    let rows: Vec<(String, String, i64)> = sqlx::query_as(AssertSqlSafe(format!(
        "SELECT game, origin, COUNT(*) FROM analysis_trials WHERE {ANALYSABLE} GROUP BY game, origin"
    )))
    .fetch_all(pool)
    .await?;
    Ok(rows
        .into_iter()
        .filter_map(|(g, o, n)| Some((g, Origin::from_name(&o)?, count(n))))
        .collect())
}

/// A trial played under a recruitment, toward its completion code
/// (`crate::recruitment::completion` decides whether it counts).
#[derive(Clone, Debug)]
pub struct RecruitedTrial {
    pub recruitment_id: String,
    /// Verified or pending: a verified one counts, so a forged or implausible record earns
    /// nothing; a pending one counts once its verdict is in (its sender is told it is being
    /// checked).
    pub status: Status,
    pub outcome: Outcome,
    pub input: InputLog,
}

/// The trials played under the recruitment `recruitment_id` (every recruitment's for
/// `None`: the researcher's completions list), verified or pending, won or abandoned. A
/// trial whose page went away while it ran is not among them: leaving at once, again and
/// again, must not earn the code. Rows whose log does not read are left out.
pub async fn recruited_trials(pool: &AnyPool, recruitment_id: Option<&str>) -> sqlx::Result<Vec<RecruitedTrial>> {
    // `end_reason` is the trial's: assignments have none. One recruitment's through its
    // index; the statement is literal either way.
    let which = match recruitment_id {
        Some(_) => "a.recruitment_id = $1",
        None => "a.recruitment_id IS NOT NULL",
    };
    let sql = format!(
        "SELECT a.recruitment_id, t.status, t.outcome, t.input_log \
         FROM trial_assignments a JOIN trials t ON t.id = a.trial_id \
         WHERE {which} AND (t.{VERIFIED} OR t.{PENDING}) AND {NOT_LEFT}"
    );
    let mut query = sqlx::query_as(AssertSqlSafe(sql));
    if let Some(id) = recruitment_id {
        query = query.bind(id);
    }
    let rows: Vec<(String, String, String, String)> = query.fetch_all(pool).await?;
    Ok(rows
        .into_iter()
        .filter_map(|(recruitment_id, status, outcome, input)| {
            Some(RecruitedTrial {
                recruitment_id,
                status: Status::from_name(&status)?,
                outcome: Outcome::from_name(&outcome)?,
                input: JsonText::parse(&input).ok()?,
            })
        })
        .collect())
}

/// Where the stored trials stand, for the in-memory tables (`crate::analysis::cache`): the
/// epoch bumped by any change but a verdict, the last verification's number and the last
/// imported trial's insertion number.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Versions {
    pub epoch: i64,
    pub verified_seq: i64,
    pub imported_seq: i64,
}

pub async fn versions(store: &Store) -> sqlx::Result<Versions> {
    // Imported trials are numbered in insertion order by a column each store has its own way.
    // `verified_seq IS NOT NULL`: the maximum comes off the partial index (without it,
    // SQLite scans every trial).
    let seq = store.backend.imported_seq();
    let (epoch, verified_seq, imported_seq): (i64, i64, i64) = sqlx::query_as(AssertSqlSafe(format!(
        "SELECT (SELECT epoch FROM results_epoch WHERE id = 1), \
         (SELECT COALESCE(MAX(verified_seq), 0) FROM trials WHERE verified_seq IS NOT NULL), \
         (SELECT COALESCE(MAX({seq}), 0) FROM imported_trials)",
    )))
    .fetch_one(&store.pool)
    .await?;
    Ok(Versions {
        epoch,
        verified_seq,
        imported_seq,
    })
}

/// Analysable trials of one kind at one completion time: how many (the trials whose
/// parameter does not parse are in none).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Tally {
    pub variant: String,
    pub parameter: ParameterValue,
    pub origin: Origin,
    pub outcome: Outcome,
    /// How an abandoned trial ended (`None`: won, or verified before end reasons).
    pub end_reason: Option<EndReason>,
    /// Its result under its game's measure ([`result_key`]).
    pub result: Option<i64>,
    pub n: u64,
}

/// The trials of `game` verified after verification number `after` up to `upto`, tallied.
pub async fn verified_between(
    store: &Store,
    game: &str,
    measure: Measure,
    after: i64,
    upto: i64,
) -> sqlx::Result<Vec<Tally>> {
    type Row = (String, String, String, String, Option<String>, i64, Option<f64>, i64);
    let rows: Vec<Row> = sqlx::query_as(AssertSqlSafe(format!(
        "SELECT variant, parameter, {ORIGIN_OF_SOURCE} AS origin, outcome, end_reason, completion_ticks, score, \
         COUNT(*) FROM trials WHERE game = $1 AND {VERIFIED} AND verified_seq > $2 AND verified_seq <= $3 \
         GROUP BY variant, parameter, origin, outcome, end_reason, completion_ticks, score"
    )))
    .bind(game)
    .bind(after)
    .bind(upto)
    .fetch_all(&store.pool)
    .await?;
    Ok(rows
        .into_iter()
        .filter_map(|(variant, parameter, origin, outcome, end_reason, ticks, score, n)| {
            let outcome = Outcome::from_name(&outcome)?;
            Some(Tally {
                variant,
                parameter: JsonText::parse(&parameter).ok()?,
                origin: Origin::from_name(&origin)?,
                outcome,
                end_reason: end_reason.as_deref().and_then(EndReason::from_name),
                result: result_key(measure, outcome, ticks, score),
                n: count(n),
            })
        })
        .collect())
}

/// The imported trials of `game` inserted after insertion number `after` up to `upto`,
/// tallied (all won: the original site stored finished games only).
pub async fn imported_between(store: &Store, game: &str, after: i64, upto: i64) -> sqlx::Result<Vec<Tally>> {
    let seq = store.backend.imported_seq();
    let rows: Vec<(String, String, i64, i64)> = sqlx::query_as(AssertSqlSafe(format!(
        "SELECT variant, parameter, completion_ticks, COUNT(*) FROM imported_trials \
         WHERE game = $1 AND {seq} > $2 AND {seq} <= $3 GROUP BY variant, parameter, completion_ticks",
    )))
    .bind(game)
    .bind(after)
    .bind(upto)
    .fetch_all(&store.pool)
    .await?;
    Ok(rows
        .into_iter()
        .filter_map(|(variant, parameter, ticks, n)| {
            Some(Tally {
                variant,
                parameter: JsonText::parse(&parameter).ok()?,
                origin: Origin::Imported,
                outcome: Outcome::Won,
                end_reason: None,
                result: Some(ticks),
                n: count(n),
            })
        })
        .collect())
}
