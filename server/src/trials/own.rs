//! One participant's own trials, any status, each marked with it: what the sender sees of
//! their trials (the end screen, `GET /api/trials/{id}`, the stars, their marks on the
//! results plots). Read through the participant indexes: a participant has few trials.

use std::collections::HashMap;

use sqlx::{AnyPool, AssertSqlSafe};

use swarm_core::game::{Measure, ParameterValue};

use super::analysable::{has_result, push_days, result_key, trials_source};
use super::columns::JsonText;
use super::filters::ResultsFilter;
use super::kinds::{Outcome, Status, HUMAN_SOURCE, WON};
use super::rows::{StoredTrial, STORED_COLUMNS};
use super::sql::{bind_all, Bind};

/// The trial `id` if `participant` sent it (someone else's is as absent as a made-up id).
pub async fn trial(pool: &AnyPool, id: &str, participant: &str) -> sqlx::Result<Option<StoredTrial>> {
    let row = sqlx::query(AssertSqlSafe(format!(
        "SELECT {STORED_COLUMNS} FROM trials WHERE id = $1 AND participant_id = $2"
    )))
    .bind(id)
    .bind(participant)
    .fetch_optional(pool)
    .await?;
    // A row that does not read back was changed behind the server's back.
    row.map(|r| StoredTrial::from_row(&r).map_err(|e| sqlx::Error::Decode(e.into())))
        .transpose()
}

/// The browsers `participant`'s trials were sent from (their User-Agent headers as stored),
/// for `/my-data`.
pub async fn user_agents(pool: &AnyPool, participant: &str) -> sqlx::Result<Vec<String>> {
    let rows: Vec<(String,)> = sqlx::query_as(
        "SELECT DISTINCT user_agent FROM trials WHERE participant_id = $1 AND user_agent IS NOT NULL ORDER BY user_agent",
    )
    .bind(participant)
    .fetch_all(pool)
    .await?;
    Ok(rows.into_iter().map(|(ua,)| ua).collect())
}

/// Where the trial `id` of `participant` is in its verification, and why it was rejected
/// if it was (the end screen asks this while its verdict is pending; a read of three
/// columns, not the record).
pub async fn status(pool: &AnyPool, id: &str, participant: &str) -> sqlx::Result<Option<(Status, Option<String>)>> {
    let row: Option<(String, Option<String>)> =
        sqlx::query_as("SELECT status, rejection_reason FROM trials WHERE id = $1 AND participant_id = $2")
            .bind(id)
            .bind(participant)
            .fetch_optional(pool)
            .await?;
    row.map(|(status, reason)| {
        let status = Status::from_name(&status)
            .ok_or_else(|| sqlx::Error::Decode(format!("unknown status {status:?}").into()))?;
        Ok((status, reason))
    })
    .transpose()
}

/// One of the participant's trials with a result (a win, for a time measure).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OwnResult {
    pub id: String,
    pub variant: String,
    pub parameter: ParameterValue,
    /// As the game's measure keys it (`analysable::result_key`).
    pub result: i64,
    pub status: Status,
    /// Its number in the order of verifications, once verified.
    pub verified_seq: Option<i64>,
}

/// The participant's trials of `game` with a result within the filter (its origin, days
/// and cutoff), newest first, at most `limit`, every status (those whose parameter does
/// not read are left out, as everywhere in the results).
pub async fn results(
    pool: &AnyPool,
    game: &str,
    measure: Measure,
    filter: &ResultsFilter,
    participant: &str,
    limit: i64,
) -> sqlx::Result<Vec<OwnResult>> {
    let Some(source) = trials_source(filter) else {
        return Ok(Vec::new());
    };
    let has = has_result(measure);
    let mut sql =
        format!("SELECT {OWN_COLUMNS} FROM trials WHERE participant_id = ? AND game = ? AND {has} AND {source}");
    let mut binds = vec![Bind::Text(participant.to_owned()), Bind::Text(game.to_owned())];
    // The cutoff is a time: a share saved is never beyond it.
    if measure.is_time() {
        sql.push_str(" AND completion_ticks <= ?");
        binds.push(Bind::Int(filter.cutoff_ticks()));
    }
    push_days(&mut sql, &mut binds, filter);
    sql.push_str(" ORDER BY created_at DESC, id LIMIT ?");
    binds.push(Bind::Int(limit));
    let rows: Vec<OwnRow> = bind_all!(sqlx::query_as(AssertSqlSafe(crate::db::numbered(&sql))), binds)
        .fetch_all(pool)
        .await?;
    Ok(rows.into_iter().filter_map(|r| own_result(measure, r)).collect())
}

/// A participant's won games, by verification: verified wins earn stars, pending ones are
/// being checked, rejected ones earn nothing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Wins {
    pub verified: u64,
    pub pending: u64,
    pub rejected: u64,
}

/// How many games of each kind `participant` has won, by status (the original's stars
/// counted finished games, its only records); watching the AI win earns no stars. Verified:
/// the levels whose first verified trial they won, as the results count by default.
pub async fn wins_per_game(pool: &AnyPool, participant: &str) -> sqlx::Result<HashMap<String, Wins>> {
    let rows: Vec<(String, String, i64)> = sqlx::query_as(AssertSqlSafe(format!(
        "SELECT game, status, COUNT(*) FROM trials WHERE participant_id = $1 AND {WON} AND {HUMAN_SOURCE} \
         GROUP BY game, status"
    )))
    .bind(participant)
    .fetch_all(pool)
    .await?;
    let mut wins: HashMap<String, Wins> = HashMap::new();
    for (game, status, n) in rows {
        let n = u64::try_from(n).unwrap_or(0);
        let entry = wins.entry(game).or_default();
        match Status::from_name(&status) {
            Some(Status::Pending) => entry.pending += n,
            Some(Status::Rejected) => entry.rejected += n,
            // Verified wins earn stars as the results count them (below).
            Some(Status::Verified | Status::Imported) | None => {}
        }
    }
    for (game, n) in super::analysable::first_wins_per_game(pool, participant).await? {
        wins.entry(game).or_default().verified = n;
    }
    Ok(wins)
}

/// The participant's trials with a result of one variant of `game`, every status, newest
/// first, at most `limit` (the end screen's marks: every result of theirs, whatever the
/// cutoff).
pub async fn results_of_variant(
    pool: &AnyPool,
    game: &str,
    measure: Measure,
    variant: &str,
    participant: &str,
    limit: i64,
) -> sqlx::Result<Vec<OwnResult>> {
    let has = has_result(measure);
    let rows: Vec<OwnRow> = sqlx::query_as(AssertSqlSafe(format!(
        "SELECT {OWN_COLUMNS} FROM trials \
         WHERE participant_id = $1 AND game = $2 AND variant = $3 AND {has} AND {HUMAN_SOURCE} \
         ORDER BY created_at DESC, id LIMIT $4"
    )))
    .bind(participant)
    .bind(game)
    .bind(variant)
    .bind(limit)
    .fetch_all(pool)
    .await?;
    Ok(rows.into_iter().filter_map(|r| own_result(measure, r)).collect())
}

const OWN_COLUMNS: &str = "id, variant, parameter, outcome, completion_ticks, score, status, verified_seq";
type OwnRow = (String, String, String, String, i64, Option<f64>, String, Option<i64>);

fn own_result(
    measure: Measure,
    (id, variant, parameter, outcome, ticks, score, status, verified_seq): OwnRow,
) -> Option<OwnResult> {
    Some(OwnResult {
        id,
        variant,
        parameter: JsonText::parse(&parameter).ok()?,
        result: result_key(measure, Outcome::from_name(&outcome)?, ticks, score)?,
        status: Status::from_name(&status)?,
        verified_seq,
    })
}
