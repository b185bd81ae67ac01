//! Writing imported rows to `imported_trials` (migrations/sqlite/20261213000001_imported_trials.sql, migrations/postgres/).

use sqlx::AnyPool;
use uuid::Uuid;

use super::mapping::MappedTrial;
use super::parse::LegacyRow;

/// The namespace of imported trial ids: the UUID v5 of the original site's URL. A trial's id
/// is the UUID v5 of its row hash in it, so every import of the same row agrees on it.
pub fn id_namespace() -> Uuid {
    Uuid::new_v5(&Uuid::NAMESPACE_URL, b"https://swarmcontrol.net/")
}

/// The id of the imported trial with this row hash.
pub fn trial_id(row_hash: &str) -> Uuid {
    Uuid::new_v5(&id_namespace(), row_hash.as_bytes())
}

/// One row to store.
pub struct Insert<'a> {
    pub row: &'a LegacyRow,
    pub row_hash: &'a str,
    pub trial: &'a MappedTrial,
}

/// Inserts the rows in one transaction (all or none), skipping those whose row hash is
/// already stored. For each row, whether it was inserted.
pub async fn insert_all(
    pool: &AnyPool,
    source: &str,
    rows: &[Insert<'_>],
    imported_at: &str,
) -> Result<Vec<bool>, sqlx::Error> {
    let mut tx = pool.begin().await?;
    let mut inserted = Vec::with_capacity(rows.len());
    for Insert { row, row_hash, trial } in rows {
        let user_agent = Some(row.user_agent.as_str()).filter(|ua| !ua.is_empty());
        let done = sqlx::query(
            "INSERT INTO imported_trials (id, source, row_hash, source_line, game, variant, parameter, \
             original_task, original_mode, original_participant, original_run_time, original_created_at, \
             original_robot_count, user_agent, completion_ticks, created_at, imported_at) \
             VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14, $15, $16, $17) \
             ON CONFLICT (row_hash) DO NOTHING",
        )
        .bind(trial_id(row_hash).hyphenated().to_string())
        .bind(source)
        .bind(*row_hash)
        .bind(i64::try_from(row.line).unwrap_or(i64::MAX))
        .bind(trial.game.name)
        .bind(trial.variant)
        .bind(trial.parameter_json())
        .bind(&row.task)
        .bind(&row.mode)
        .bind(&row.participant)
        .bind(&row.run_time)
        .bind(&row.created_at)
        .bind(&row.robot_count)
        .bind(user_agent)
        .bind(trial.completion_ticks)
        .bind(&trial.created_at)
        .bind(imported_at)
        .execute(&mut *tx)
        .await?;
        inserted.push(done.rows_affected() == 1);
    }
    tx.commit().await?;
    Ok(inserted)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_deterministic_v5_uuids() {
        let hash = "ab".repeat(32);
        assert_eq!(trial_id(&hash), trial_id(&hash));
        assert_ne!(trial_id(&hash), trial_id(&"cd".repeat(32)));
        assert_eq!(trial_id(&hash).get_version_num(), 5);
    }
}
