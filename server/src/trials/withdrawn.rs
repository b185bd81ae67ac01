//! A withdrawn participant's trials (`crate::withdrawal`): their starts counted per level
//! and day into `withdrawn_starts`, then their trials (their own and the automatic
//! controller's runs they started on /watch) and their starts deleted, in the caller's
//! transaction. Deleting a trial bumps `results_epoch` (its trigger), so every server's
//! in-memory results tables are rebuilt without it at their next read. And the counts'
//! read back, for the attrition table: starts that were, whose fate nobody may know.

use sqlx::{AnyPool, AssertSqlSafe, Row};

use super::analysable::push_days_of;
use super::attrition::{Fate, FateCount};
use super::columns::JsonText;
use super::filters::ResultsFilter;
use super::kinds::PEOPLES_START;
use super::sql::{bind_all, Bind};
use super::writes::Tx;

/// What [`erase`] deleted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ErasedTrials {
    /// Trials the participant played (any status).
    pub trials: u64,
    /// The automatic controller's runs the participant started on /watch.
    pub ai_trials: u64,
    /// Trials handed out (started), with or without a record.
    pub starts: u64,
    /// Levels held in an experiment (each hold spans the starts it handed out again).
    pub held_levels: u64,
    /// People's starts counted into `withdrawn_starts` (the controller's are not in the
    /// attrition table, so not counted).
    pub counted: u64,
}

/// Counts then deletes `participant`'s trials and starts. Trials go before their
/// assignments (a trial's id references its assignment).
pub async fn erase(tx: &mut Tx, participant: &str) -> sqlx::Result<ErasedTrials> {
    let held: i64 = sqlx::query(
        "SELECT COUNT(DISTINCT hold_id) AS n FROM trial_assignments WHERE participant_id = $1 AND hold_id IS NOT NULL",
    )
    .bind(participant)
    .fetch_one(&mut **tx)
    .await?
    .try_get("n")?;
    // substr(…, 1, 10): the day of an ISO 8601 timestamp, on both stores. The WHERE keeps
    // SQLite from reading the upsert's ON as a join's.
    sqlx::query(AssertSqlSafe(format!(
        "INSERT INTO withdrawn_starts (game, variant, parameter, day, starts) \
         SELECT game, variant, parameter, substr(created_at, 1, 10), COUNT(*) FROM trial_assignments \
         WHERE participant_id = $1 AND {PEOPLES_START} GROUP BY game, variant, parameter, substr(created_at, 1, 10) \
         ON CONFLICT (game, variant, parameter, day) DO UPDATE SET starts = withdrawn_starts.starts + excluded.starts"
    )))
    .bind(participant)
    .execute(&mut **tx)
    .await?;
    let people = sqlx::query(AssertSqlSafe(format!(
        "DELETE FROM trials WHERE participant_id = $1 AND {PEOPLES_START}"
    )))
    .bind(participant)
    .execute(&mut **tx)
    .await?
    .rows_affected();
    let ai = sqlx::query("DELETE FROM trials WHERE participant_id = $1")
        .bind(participant)
        .execute(&mut **tx)
        .await?
        .rows_affected();
    let people_starts: i64 = sqlx::query(AssertSqlSafe(format!(
        "SELECT COUNT(*) AS n FROM trial_assignments WHERE participant_id = $1 AND {PEOPLES_START}"
    )))
    .bind(participant)
    .fetch_one(&mut **tx)
    .await?
    .try_get("n")?;
    let starts = sqlx::query("DELETE FROM trial_assignments WHERE participant_id = $1")
        .bind(participant)
        .execute(&mut **tx)
        .await?
        .rows_affected();
    Ok(ErasedTrials {
        trials: people,
        ai_trials: ai,
        starts,
        held_levels: u64::try_from(held).unwrap_or(0),
        counted: u64::try_from(people_starts).unwrap_or(0),
    })
}

/// Withdrawn starts of `game` on the filter's days (of the start), per parameter, as the
/// attrition table's [`Fate::Withdrawn`]; none for "only mine" (a withdrawn participant
/// is nobody's any more).
pub async fn starts(pool: &AnyPool, game: &str, filter: &ResultsFilter) -> sqlx::Result<Vec<FateCount>> {
    if filter.mine {
        return Ok(Vec::new());
    }
    let mut sql =
        String::from("SELECT parameter, CAST(SUM(starts) AS BIGINT) AS n FROM withdrawn_starts WHERE game = ?");
    let mut binds = vec![Bind::Text(game.to_owned())];
    push_days_of("day", &mut sql, &mut binds, filter);
    sql.push_str(" GROUP BY parameter");
    let rows = bind_all!(sqlx::query(AssertSqlSafe(crate::db::numbered(&sql))), binds)
        .fetch_all(pool)
        .await?;
    let mut out = Vec::with_capacity(rows.len());
    for row in rows {
        let Ok(parameter) = JsonText::parse(&row.try_get::<String, _>("parameter")?) else {
            continue;
        };
        out.push(FateCount {
            parameter,
            fate: Fate::Withdrawn,
            n: u64::try_from(row.try_get::<i64, _>("n")?).unwrap_or(0),
        });
    }
    Ok(out)
}
