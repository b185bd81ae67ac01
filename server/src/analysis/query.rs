//! The SQL behind the results: everything is aggregated in the database (counts per
//! outcome, and per parameter value the number of trials at each completion time), so a
//! million trials come back as at most a few thousand rows and never as a million values.

// Queries are assembled at run time from constant fragments only (the filters choose which
// fragments); every value is a bound parameter, so `AssertSqlSafe` holds.
use sqlx::{AnyPool, AssertSqlSafe, Row};

use super::filters::{Origin, ResultsFilter};

/// A value bound into a query built at run time.
pub enum Bind {
    Text(String),
    Int(i64),
}

/// The `WHERE` clause of a filter (over the `analysis_trials` view) and its values.
struct Where {
    sql: String,
    binds: Vec<Bind>,
}

/// What the statistics read: every trial (`analysis_trials`), or for "only mine" the
/// participant's own live trials, through the participant index (a participant has few).
fn source(filter: &ResultsFilter, participant: &str) -> (&'static str, Vec<Bind>) {
    if filter.mine {
        (
            "(SELECT CASE WHEN source = 'ai' THEN 'ai' ELSE 'live' END AS origin, status, \
             participant_id AS participant, game, parameter, outcome, completion_ticks, created_at \
             FROM trials WHERE participant_id = ?) AS mine",
            vec![Bind::Text(participant.to_owned())],
        )
    } else {
        ("analysis_trials", Vec::new())
    }
}

/// The filter's days, on `created_at` (the same column in `trials` and `analysis_trials`).
fn push_days(sql: &mut String, binds: &mut Vec<Bind>, filter: &ResultsFilter) {
    if let Some(from) = &filter.from {
        sql.push_str(" AND created_at >= ?");
        binds.push(Bind::Text(from.clone()));
    }
    if let Some(to) = &filter.to {
        // Timestamps are ISO 8601 text: every instant of day `to` sorts below `to` + "U"
        // ("2013-10-14T..." < "2013-10-14U"), the next day above it.
        sql.push_str(" AND created_at < ?");
        binds.push(Bind::Text(format!("{to}U")));
    }
}

/// What the analysis reads: trials the server has replayed and verified, and imported ones
/// (their own labelled source, which cannot be replayed). Pending trials wait for their
/// verdict; rejected ones never count.
pub const ANALYSED_STATUS: &str = "status IN ('verified', 'imported')";

/// The filter's `WHERE` clause over trials of `statuses` (an SQL condition on `status`).
fn where_clause(statuses: &str, game: Option<&str>, filter: &ResultsFilter, participant: &str) -> Where {
    let mut sql = String::from(statuses);
    let mut binds = vec![];
    if let Some(game) = game {
        sql.push_str(" AND game = ?");
        binds.push(Bind::Text(game.to_owned()));
    }
    push_days(&mut sql, &mut binds, filter);
    sql.push_str(" AND ");
    sql.push_str(filter.origin.sql());
    if filter.mine {
        // Imported participant values are the original site's, never one of ours.
        sql.push_str(" AND origin <> 'imported' AND participant = ?");
        binds.push(Bind::Text(participant.to_owned()));
    }
    Where { sql, binds }
}

/// Binds every value of a run-time query, in order.
macro_rules! bind_all {
    ($query:expr, $binds:expr) => {{
        let mut q = $query;
        for b in $binds {
            q = match b {
                Bind::Text(t) => q.bind(t),
                Bind::Int(i) => q.bind(i),
            };
        }
        q
    }};
}
pub(crate) use bind_all;

/// How many trials the filter selects, by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct Counts {
    /// Won trials within the cutoff: the ones analysed.
    pub analysed: u64,
    /// Won trials slower than the cutoff.
    pub excluded: u64,
    /// Trials given up (paused too long, or left).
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
}

pub async fn counts(pool: &AnyPool, game: &str, filter: &ResultsFilter, participant: &str) -> sqlx::Result<Counts> {
    let w = where_clause(ANALYSED_STATUS, Some(game), filter, participant);
    let (from, from_binds) = source(filter, participant);
    let sql = format!(
        "SELECT origin, outcome, CASE WHEN completion_ticks > ? THEN 1 ELSE 0 END AS slow, COUNT(*) AS n \
         FROM {from} WHERE {} GROUP BY origin, outcome, slow",
        w.sql
    );
    let mut binds = vec![Bind::Int(filter.cutoff_ticks())];
    binds.extend(from_binds);
    binds.extend(w.binds);
    let rows = bind_all!(sqlx::query(AssertSqlSafe(crate::db::numbered(&sql))), binds)
        .fetch_all(pool)
        .await?;
    let mut counts = Counts::default();
    for row in rows {
        let origin: String = row.try_get("origin")?;
        let outcome: String = row.try_get("outcome")?;
        let slow = row.try_get::<i64, _>("slow")? == 1;
        let n = row.try_get::<i64, _>("n")?.max(0) as u64;
        match (outcome.as_str(), slow) {
            ("won", false) => counts.analysed += n,
            ("won", true) => counts.excluded += n,
            _ => counts.abandoned += n,
        }
        match origin.as_str() {
            "live" => counts.live += n,
            "ai" => counts.ai += n,
            _ => counts.imported += n,
        }
    }
    Ok(counts)
}

/// Won trials within the cutoff as (parameter JSON, completion ticks, how many).
pub async fn won_tallies(
    pool: &AnyPool,
    game: &str,
    filter: &ResultsFilter,
    participant: &str,
) -> sqlx::Result<Vec<(String, i64, u64)>> {
    let w = where_clause(ANALYSED_STATUS, Some(game), filter, participant);
    let (from, mut binds) = source(filter, participant);
    let sql = format!(
        "SELECT parameter, completion_ticks, COUNT(*) FROM {from} \
         WHERE {} AND outcome = 'won' AND completion_ticks <= ? GROUP BY parameter, completion_ticks",
        w.sql
    );
    binds.extend(w.binds);
    binds.push(Bind::Int(filter.cutoff_ticks()));
    let rows: Vec<(String, i64, i64)> = bind_all!(sqlx::query_as(AssertSqlSafe(crate::db::numbered(&sql))), binds)
        .fetch_all(pool)
        .await?;
    Ok(rows.into_iter().map(|(p, t, n)| (p, t, n.max(0) as u64)).collect())
}

/// How many of the filter's trials await verification and how many it rejected. Read from
/// `trials` (imported trials are neither) through the partial index `trials_unverified`,
/// whose condition the query repeats word for word: they are few, the verified ones many.
pub async fn unverified(
    pool: &AnyPool,
    game: &str,
    filter: &ResultsFilter,
    participant: &str,
) -> sqlx::Result<(u64, u64)> {
    let source = match filter.origin {
        Origin::Imported => return Ok((0, 0)),
        Origin::Ai => "source = 'ai'",
        Origin::All | Origin::Live => "source <> 'ai'",
    };
    let mut sql = format!(
        "SELECT status, COUNT(*) FROM trials WHERE game = ? AND status IN ('pending', 'rejected') AND {source}"
    );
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
    let count = |status: &str| {
        rows.iter()
            .find(|(s, _)| s == status)
            .map_or(0, |(_, n)| u64::try_from(*n).unwrap_or(0))
    };
    Ok((count("pending"), count("rejected")))
}

/// The asking participant's own won trials within the filter and cutoff (parameter JSON,
/// completion ticks), newest first, at most `limit`: they are marked on the plots, pending
/// ones too (the end screen comes right after the submission, before the verdict; the player
/// sees their own time, which the statistics do not yet count). Read from
/// `trials` by participant (its index), since only live trials are anyone's own here.
pub async fn own_won(
    pool: &AnyPool,
    game: &str,
    filter: &ResultsFilter,
    participant: &str,
    limit: i64,
) -> sqlx::Result<Vec<(String, i64)>> {
    let source = match filter.origin {
        Origin::Imported => return Ok(Vec::new()),
        Origin::Ai => "source = 'ai'",
        Origin::All | Origin::Live => "source <> 'ai'",
    };
    let mut sql = format!(
        "SELECT parameter, completion_ticks FROM trials WHERE participant_id = ? AND game = ? \
         AND outcome = 'won' AND status NOT IN ('rejected') AND completion_ticks <= ? AND {source}"
    );
    let mut binds = vec![
        Bind::Text(participant.to_owned()),
        Bind::Text(game.to_owned()),
        Bind::Int(filter.cutoff_ticks()),
    ];
    push_days(&mut sql, &mut binds, filter);
    sql.push_str(" ORDER BY created_at DESC LIMIT ?");
    binds.push(Bind::Int(limit));
    bind_all!(sqlx::query_as(AssertSqlSafe(crate::db::numbered(&sql))), binds)
        .fetch_all(pool)
        .await
}

/// How many trials each game has, live, imported and ai (the results index).
pub async fn trials_per_game(pool: &AnyPool) -> sqlx::Result<Vec<(String, String, u64)>> {
    let rows: Vec<(String, String, i64)> = sqlx::query_as(AssertSqlSafe(format!(
        "SELECT game, origin, COUNT(*) FROM analysis_trials WHERE {ANALYSED_STATUS} GROUP BY game, origin"
    )))
    .fetch_all(pool)
    .await?;
    Ok(rows.into_iter().map(|(g, o, n)| (g, o, n.max(0) as u64)).collect())
}

/// The query of a download (run as a stream by the caller, never all in memory): the
/// columns of `analysis_trials`, oldest first, and the input log of live trials when asked.
/// The analysed trials, or with `status=all` every stored one with its rejection reason.
/// Each trial's recruiting service comes with it; the service's ids only when
/// `recruiting_ids` (the researcher key, see crate::researcher).
pub fn download_sql(
    game: Option<&str>,
    filter: &ResultsFilter,
    participant: &str,
    recruiting_ids: bool,
) -> (String, Vec<Bind>) {
    let statuses = if filter.all_statuses { "1 = 1" } else { ANALYSED_STATUS };
    let w = where_clause(statuses, game, filter, participant);
    let logs = if filter.input_logs {
        "(SELECT input_log FROM trials t WHERE t.id = a.id AND a.origin <> 'imported')"
    } else {
        "NULL"
    };
    let ids = if recruiting_ids {
        "r.external_id AS recruiter_participant, r.study_id AS recruiter_study, r.session_id AS recruiter_session"
    } else {
        "NULL AS recruiter_participant, NULL AS recruiter_study, NULL AS recruiter_session"
    };
    // The filter is applied inside the subquery, whose columns it names unqualified (the
    // joined tables have columns of the same names); the joins find a live trial's
    // assignment and its recruitment by primary key.
    let sql = format!(
        "SELECT a.id, a.origin, a.source, a.status, a.participant, a.game, a.variant, a.parameter, a.outcome, \
         a.completion_ticks, a.created_at, a.controller, \
         (SELECT rejection_reason FROM trials t WHERE t.id = a.id AND a.status = 'rejected') AS rejection_reason, \
         r.service AS recruiter, {ids}, \
         {logs} AS input_log FROM (SELECT * FROM analysis_trials WHERE {}) a \
         LEFT JOIN trial_assignments ta ON ta.trial_id = a.id AND a.origin <> 'imported' \
         LEFT JOIN recruitments r ON r.id = ta.recruitment_id \
         ORDER BY a.created_at, a.id",
        w.sql
    );
    (sql, w.binds)
}
