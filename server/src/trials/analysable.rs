//! The analysable trials: verified by replay (live, and the automatic controller's under
//! `source=ai`) and imported. What anyone but a trial's sender sees of the site's trials
//! goes through here: the results pages and their JSON (by SQL for a filter the in-memory
//! tables do not keep, and the tables' own reads), the results index, the trials toward a
//! completion code. Pending trials wait for their verdict; rejected ones never count.
//!
//! Everything is aggregated in the database (counts per outcome, and per parameter value
//! the number of trials at each completion time), so a million trials come back as at most
//! a few thousand rows and never as a million values.

use sqlx::{AnyPool, AssertSqlSafe};
use swarm_core::game::{Measure, ParameterValue};
use swarm_core::input::InputLog;

use super::columns::JsonText;
use super::filters::{Counted, ResultsFilter, SourceFilter};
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
/// participant's own live trials, through the participant index (a participant has few);
/// with `trials=first` the analysable ones of `game` ranked per participant ([`firsts`]), of
/// which the `WHERE` clause ([`counted`]) keeps each participant's first per level.
fn from_clause(filter: &ResultsFilter, game: &str, participant: &str) -> (String, Vec<Bind>) {
    let (base, mut binds) = if filter.mine {
        (
            format!("{} AS mine", own_trials("?")),
            vec![Bind::Text(participant.to_owned())],
        )
    } else {
        ("analysis_trials".to_owned(), Vec::new())
    };
    match filter.counted {
        Counted::All => (base, binds),
        Counted::FirstPerParticipant => {
            let mut source = format!("SELECT * FROM {base} WHERE game = ?");
            binds.push(Bind::Text(game.to_owned()));
            if filter.from.is_some() || filter.to.is_some() {
                // Only the participants with a trial in the days (and the trials of none,
                // each a first), each with all their trials: a first is the first of all.
                source.push_str(" AND (participant IS NULL OR participant IN (SELECT participant FROM analysis_trials WHERE game = ?");
                binds.push(Bind::Text(game.to_owned()));
                push_days(&mut source, &mut binds, filter);
                source.push_str("))");
            }
            (format!("({}) AS ranked", firsts(&source)), binds)
        }
    }
}

/// One participant's trials (live and AI, the participant named by `placeholder`) in the
/// columns of `analysis_trials` that the statistics and [`ranked`] read, through the
/// participant index.
fn own_trials(placeholder: &str) -> String {
    format!("({})", live_trials(&format!("participant_id = {placeholder}")))
}

/// The live and AI trials of `trials` that meet `condition`, in the columns of
/// `analysis_trials` that the statistics and [`ranked`] read: for a query that needs no
/// imported trial, without the view's union (whose trials SQLite would read one by one).
fn live_trials(condition: &str) -> String {
    format!(
        "SELECT id, {ORIGIN_OF_SOURCE} AS origin, status, participant_id AS participant, game, variant, \
         parameter, outcome, end_reason, completion_ticks, score, created_at, started_at FROM trials WHERE {condition}"
    )
}

/// The condition that keeps the trials `filter` counts (after [`where_clause`]'s).
fn counted(filter: &ResultsFilter) -> &'static str {
    match filter.counted {
        Counted::All => "",
        Counted::FirstPerParticipant => " AND first_at_level = 1",
    }
}

/// The order of a participant's trials: the trial's start (its `started_at`, its
/// assignment's time; an imported trial has only its stored time), then id. "First" is the
/// first played, however late its verdict came. (The start and the stored time are two
/// keys, not one COALESCE: their columns have different collations in PostgreSQL.) A
/// missing start (a trial stored before starts were kept, without an assignment) sorts
/// first in both stores, as SQLite sorts NULL by default, so both rank alike and the
/// downloads' [`place_columns`] can compare with `COALESCE(started_at, '')`.
const PLAYED_ORDER: &str = "ORDER BY r.started_at NULLS FIRST, r.created_at, r.id";

/// The first-at-level flag of a row `r` among the rows ranked with it: 1 for the first
/// analysable trial of its participant at its variant and parameter, else 0. A trial with
/// no participant (an imported one whose participant is unknown) is a first: it cannot be
/// matched with anyone's.
fn first_at_level() -> String {
    format!(
        "CAST(CASE WHEN r.analysable = 0 THEN 0 WHEN r.participant IS NULL THEN 1 \
         WHEN ROW_NUMBER() OVER (PARTITION BY r.origin, r.participant, r.game, r.variant, r.parameter, r.analysable \
         {PLAYED_ORDER}) = 1 THEN 1 ELSE 0 END AS BIGINT) AS first_at_level"
    )
}

/// Which of the two tables behind `analysis_trials` a download's rows come from: the live
/// and AI trials (`trials`) or the imported ones (`imported_trials`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Table {
    Trials,
    Imported,
}

impl Table {
    /// The table, its participant column (an imported one as stored: the view's NULL for
    /// an unknown one is the outer row's, which is never matched), its origin's SQL and the
    /// condition of its analysable trials (each imported one is), over its row `p`.
    fn parts(self) -> (&'static str, &'static str, &'static str, String) {
        match self {
            Table::Trials => ("trials", "participant_id", ORIGIN_OF_SOURCE, format!("p.{ANALYSABLE}")),
            Table::Imported => (
                "imported_trials",
                "original_participant",
                "'imported'",
                "1 = 1".to_owned(),
            ),
        }
    }
}

/// Whether the trial `p` of `table` was played before the row `a` ([`PLAYED_ORDER`]; with
/// `or_same`, or is `a`). An imported trial has no start (NULL for all): its stored time
/// alone orders it. A start that is NULL sorts first, as `NULLS FIRST` does.
fn played_before(table: Table, or_same: bool) -> String {
    let id = if or_same { "<=" } else { "<" };
    let stored = format!("(p.created_at < a.created_at OR (p.created_at = a.created_at AND p.id {id} a.id))");
    match table {
        Table::Imported => stored,
        Table::Trials => format!(
            "(COALESCE(p.started_at, '') < COALESCE(a.started_at, '') OR \
             (COALESCE(p.started_at, '') = COALESCE(a.started_at, '') AND {stored}))"
        ),
    }
}

/// A row `a` of `table` (in `analysis_trials`'s columns, with its `started_at`) with its
/// place among its participant's trials, the columns a window over every trial gave: its
/// `participant_trial_index`, its 1-based order among the participant's trials of its game
/// (any status; none for a trial with no participant), and [`first_at_level`]'s flag. Each
/// is a correlated subquery over the participant's own trials through an index
/// (`trials_played`, `imported_trials_played`, migration 20261224000011), not a window over
/// every trial: a download streams in its own order without sorting a million rows first
/// (docs/results.md "Speed over a million trials"). The same values as the window's: the
/// trials counted are those of the window's partition (origin, participant, game, and for
/// the flag variant, parameter and analysable), the order [`PLAYED_ORDER`]'s.
pub(super) fn place_columns(table: Table) -> String {
    let (from, participant, origin, analysable) = table.parts();
    let same = format!("p.{participant} = a.participant AND p.game = a.game AND {origin} = a.origin");
    format!(
        "CASE WHEN a.participant IS NULL THEN NULL ELSE \
         (SELECT COUNT(*) FROM {from} p WHERE {same} AND {}) END AS participant_trial_index, \
         CAST(CASE WHEN NOT (a.{ANALYSABLE}) THEN 0 WHEN a.participant IS NULL THEN 1 \
         WHEN EXISTS (SELECT 1 FROM {from} p WHERE {same} AND p.variant = a.variant AND p.parameter = a.parameter \
         AND {analysable} AND {}) THEN 0 ELSE 1 END AS BIGINT) AS first_at_level",
        played_before(table, true),
        played_before(table, false),
    )
}

/// The analysable rows of `source` with [`first_at_level`] alone: what the results, the
/// stars and the in-memory tables count by (half the sorting of [`ranked`], and only the
/// analysable trials to sort, which are all a first is chosen among). `source` may be
/// narrowed as [`ranked`]'s may.
pub(super) fn firsts(source: &str) -> String {
    format!(
        "SELECT r.*, {} FROM (SELECT v.*, 1 AS analysable FROM ({source}) v WHERE v.{ANALYSABLE}) r",
        first_at_level()
    )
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

/// The analysable trials of `game` that `filter` selects (its days, "only mine", its origin
/// and which trials it counts), tallied as the in-memory tables tally theirs, so the same
/// counting (`crate::analysis::cache::select`) gives the report of a filter the tables
/// cannot answer. One query: a participant's first trials are ranked once. The range
/// `completion_ticks >= 0` holds for every row (a CHECK of both tables) and is there for
/// SQLite's planner: without a bound on the ticks it reads "only mine" from the game's
/// index in parameter order, every trial of the game, instead of the participant's own.
pub async fn filtered_tallies(
    pool: &AnyPool,
    game: &str,
    measure: Measure,
    filter: &ResultsFilter,
    participant: &str,
) -> sqlx::Result<Vec<Tally>> {
    let w = where_clause(ANALYSABLE, Some(game), filter, participant);
    let (from, mut binds) = from_clause(filter, game, participant);
    let sql = format!(
        "SELECT variant, parameter, origin, outcome, end_reason, completion_ticks, score, COUNT(*) FROM {from} \
         WHERE {}{} AND completion_ticks >= 0 \
         GROUP BY variant, parameter, origin, outcome, end_reason, completion_ticks, score",
        w.sql,
        counted(filter),
    );
    binds.extend(w.binds);
    let rows: Vec<TallyRow> = bind_all!(sqlx::query_as(AssertSqlSafe(crate::db::numbered(&sql))), binds)
        .fetch_all(pool)
        .await?;
    Ok(tallies(rows, measure))
}

/// Which trial an exemplar replay of a results page is (`crate::analysis::exemplars`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ExemplarOf {
    /// A trial with this result key (a win of these completion ticks, or this share saved).
    Result(i64),
    /// An abandoned trial that ran this many ticks.
    Abandoned(i64),
}

/// One trial of `game` at one of `values` that `filter` counts (its origin, days, "only
/// mine", and which trials: with `trials=first` only a participant's first at its level,
/// ranked by [`firsts`] over every trial of the candidates' participants, so a first is the
/// first of all whatever the days) and that can be replayed: verified, played here (never
/// imported, which has no input log; never pending or rejected). The smallest id of those
/// `of` describes; `None` when there is none (any more). The candidates come off the index
/// `trials_results` (game, parameter, outcome, completion ticks, status, source), a few rows,
/// and their participants' trials off the participant index (under a millisecond each over
/// a million trials in SQLite).
pub async fn exemplar(
    pool: &AnyPool,
    game: &str,
    measure: Measure,
    filter: &ResultsFilter,
    participant: &str,
    values: &[ParameterValue],
    of: ExemplarOf,
) -> sqlx::Result<Option<String>> {
    let Some(source) = trials_source(filter) else {
        return Ok(None);
    };
    if values.is_empty() {
        return Ok(None);
    }
    let marks = vec!["?"; values.len()].join(", ");
    let mut candidate = format!("game = ? AND parameter IN ({marks}) AND {VERIFIED} AND {source} AND ");
    let mut binds = vec![Bind::Text(game.to_owned())];
    for value in values {
        binds.push(Bind::Text(serde_json::to_string(value).expect("a parameter is JSON")));
    }
    match of {
        ExemplarOf::Result(key) if measure.is_time() => {
            candidate.push_str("outcome = ? AND completion_ticks = ?");
            binds.extend([Bind::Text(Outcome::Won.as_str().to_owned()), Bind::Int(key)]);
        }
        ExemplarOf::Result(key) => {
            // The shares whose key (`Measure::key_of_score`, hundredths rounded) is `key`.
            candidate.push_str("score >= ? AND score < ?");
            let scale = measure.key_scale();
            binds.extend([
                Bind::Float((key as f64 - 0.5) / scale),
                Bind::Float((key as f64 + 0.5) / scale),
            ]);
        }
        ExemplarOf::Abandoned(ticks) => {
            candidate.push_str("outcome = ? AND completion_ticks = ?");
            binds.extend([Bind::Text(Outcome::Abandoned.as_str().to_owned()), Bind::Int(ticks)]);
        }
    }
    let candidates = || binds.iter().cloned();
    let mut all: Vec<Bind> = Vec::new();
    let inner = match filter.counted {
        Counted::All => {
            all.extend(candidates());
            live_trials(&candidate)
        }
        // Every trial of the candidates' participants, through the participant index (with a
        // condition on the game too, SQLite reads the game's every trial instead: 5 s over a
        // million); the ranking's partitions are per game, the outer query keeps `game`'s.
        Counted::FirstPerParticipant => {
            all.extend(candidates());
            firsts(&live_trials(&format!(
                "participant_id IN (SELECT participant_id FROM trials WHERE {candidate})"
            )))
        }
    };
    // The candidates are of `game` already; the condition on it again would lead SQLite to
    // the game's index, every trial of it, instead of the few candidates.
    let w = where_clause(ANALYSABLE, None, filter, participant);
    all.extend(w.binds);
    all.extend(candidates());
    let sql = format!(
        "SELECT id FROM ({inner}) f WHERE {}{} AND id IN (SELECT id FROM trials WHERE {candidate}) ORDER BY id LIMIT 1",
        w.sql,
        counted(filter),
    );
    let row: Option<(String,)> = bind_all!(sqlx::query_as(AssertSqlSafe(crate::db::numbered(&sql))), all)
        .fetch_optional(pool)
        .await?;
    Ok(row.map(|(id,)| id))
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
    /// Its completion ticks: a win's time, how long an abandoned trial ran.
    pub ticks: i64,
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
    let rows: Vec<TallyRow> = sqlx::query_as(AssertSqlSafe(format!(
        "SELECT variant, parameter, {ORIGIN_OF_SOURCE} AS origin, outcome, end_reason, completion_ticks, score, \
         COUNT(*) FROM trials WHERE game = $1 AND {VERIFIED} AND verified_seq > $2 AND verified_seq <= $3 \
         GROUP BY variant, parameter, origin, outcome, end_reason, completion_ticks, score"
    )))
    .bind(game)
    .bind(after)
    .bind(upto)
    .fetch_all(&store.pool)
    .await?;
    Ok(tallies(rows, measure))
}

/// A tally's row: variant, parameter, origin, outcome, end reason, ticks, score, how many.
type TallyRow = (String, String, String, String, Option<String>, i64, Option<f64>, i64);

fn tallies(rows: Vec<TallyRow>, measure: Measure) -> Vec<Tally> {
    rows.into_iter().filter_map(|row| tally_of(row, measure)).collect()
}

/// A tally's row read (`None`: a name or parameter that does not parse).
fn tally_of(row: TallyRow, measure: Measure) -> Option<Tally> {
    let (variant, parameter, origin, outcome, end_reason, ticks, score, n) = row;
    let outcome = Outcome::from_name(&outcome)?;
    Some(Tally {
        variant,
        parameter: JsonText::parse(&parameter).ok()?,
        origin: Origin::from_name(&origin)?,
        outcome,
        end_reason: end_reason.as_deref().and_then(EndReason::from_name),
        result: result_key(measure, outcome, ticks, score),
        ticks,
        n: count(n),
    })
}

/// Which analysable trials of `game` to rank for the in-memory tables' first trials.
#[derive(Clone, Copy, Debug)]
pub enum Firsts {
    /// The verified ones up to verification number `upto`.
    Verified { upto: i64 },
    /// The imported ones up to insertion number `upto`.
    Imported { upto: i64 },
}

/// Each participant's first analysable trial per level among `which`, tallied ([`ranked`]).
pub async fn first_tallies(store: &Store, game: &str, measure: Measure, which: Firsts) -> sqlx::Result<Vec<Tally>> {
    let (source, upto) = match which {
        Firsts::Verified { upto } => (
            live_trials(&format!("game = $1 AND {VERIFIED} AND verified_seq <= $2")),
            upto,
        ),
        Firsts::Imported { upto } => {
            let seq = store.backend.imported_seq();
            let source = format!(
                "SELECT * FROM analysis_trials WHERE game = $1 AND origin = '{}' AND id IN \
                 (SELECT id FROM imported_trials WHERE game = $1 AND {seq} <= $2)",
                Origin::Imported.as_str()
            );
            (source, upto)
        }
    };
    let rows: Vec<TallyRow> = sqlx::query_as(AssertSqlSafe(format!(
        "SELECT variant, parameter, origin, outcome, end_reason, completion_ticks, score, COUNT(*) \
         FROM ({}) f WHERE first_at_level = 1 \
         GROUP BY variant, parameter, origin, outcome, end_reason, completion_ticks, score",
        firsts(&source)
    )))
    .bind(game)
    .bind(upto)
    .fetch_all(&store.pool)
    .await?;
    Ok(tallies(rows, measure))
}

/// The ids of `participant`'s trials of `game` that are their first at a level among those
/// verified up to number `upto`: theirs in a table that has read that far
/// (`crate::analysis::cache`), for the end screen.
pub async fn firsts_of_participant(
    pool: &AnyPool,
    participant: &str,
    game: &str,
    upto: i64,
) -> sqlx::Result<std::collections::HashSet<String>> {
    let source = format!(
        "SELECT * FROM {} o WHERE game = $2 AND id IN \
         (SELECT id FROM trials WHERE participant_id = $1 AND game = $2 AND {VERIFIED} AND verified_seq <= $3)",
        own_trials("$1")
    );
    let ids: Vec<(String,)> = sqlx::query_as(AssertSqlSafe(format!(
        "SELECT id FROM ({}) f WHERE first_at_level = 1",
        firsts(&source)
    )))
    .bind(participant)
    .bind(game)
    .bind(upto)
    .fetch_all(pool)
    .await?;
    Ok(ids.into_iter().map(|(id,)| id).collect())
}

/// How many of `participant`'s levels of each game their first verified trial there won:
/// their stars, which follow the results' default (`crate::stars`).
pub async fn first_wins_per_game(pool: &AnyPool, participant: &str) -> sqlx::Result<Vec<(String, u64)>> {
    let source = format!(
        "SELECT * FROM {} o WHERE origin = '{}'",
        own_trials("$1"),
        Origin::Live.as_str()
    );
    let rows: Vec<(String, i64)> = sqlx::query_as(AssertSqlSafe(format!(
        "SELECT game, COUNT(*) FROM ({}) f WHERE first_at_level = 1 AND {WON} GROUP BY game",
        firsts(&source)
    )))
    .bind(participant)
    .fetch_all(pool)
    .await?;
    Ok(rows.into_iter().map(|(game, n)| (game, count(n))).collect())
}

/// Origin name, participant, variant and parameter (as stored): one participant's level.
pub type ParticipantLevel = (String, String, String, String);

/// A verified trial with what orders it among its participant's ([`ranked`]'s order).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Played {
    /// The trials one "first" is chosen among.
    pub level: ParticipantLevel,
    /// The start (its assignment's), stored time and id.
    pub order: (Option<String>, String, String),
    pub verified_seq: i64,
    pub tally: Tally,
}

/// Every trial of `game` verified up to number `upto` by the participants with one verified
/// after `after`: the trials among which a first per level may have changed.
pub async fn verified_of_new_participants(
    store: &Store,
    game: &str,
    measure: Measure,
    after: i64,
    upto: i64,
) -> sqlx::Result<Vec<Played>> {
    type Row = (
        String,
        String,
        String,
        String,
        String,
        String,
        Option<String>,
        i64,
        Option<f64>,
        Option<String>,
        String,
        i64,
    );
    let rows: Vec<Row> = sqlx::query_as(AssertSqlSafe(format!(
        "SELECT t.id, t.participant_id, t.variant, t.parameter, {ORIGIN_OF_SOURCE} AS origin, t.outcome, t.end_reason, \
         t.completion_ticks, t.score, t.started_at, t.created_at, t.verified_seq FROM trials t \
         WHERE t.game = $1 AND t.{VERIFIED} AND t.verified_seq <= $3 AND t.participant_id IN \
         (SELECT participant_id FROM trials WHERE game = $1 AND {VERIFIED} AND verified_seq > $2 AND verified_seq <= $3)"
    )))
    .bind(game)
    .bind(after)
    .bind(upto)
    .fetch_all(&store.pool)
    .await?;
    Ok(rows
        .into_iter()
        .filter_map(
            |(id, participant, variant, parameter, origin, outcome, end_reason, ticks, score, started, stored, seq)| {
                let row = (
                    variant.clone(),
                    parameter.clone(),
                    origin.clone(),
                    outcome,
                    end_reason,
                    ticks,
                    score,
                    1,
                );
                let tally = tally_of(row, measure)?;
                Some(Played {
                    level: (origin, participant, variant, parameter),
                    order: (started, stored, id),
                    verified_seq: seq,
                    tally,
                })
            },
        )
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
                ticks,
                n: count(n),
            })
        })
        .collect())
}
