//! `imported_trials`: trials of other platforms (the original site's export of 2013), a
//! table of their own: they have no assignment, seed or input log, their participants are
//! the original site's, and they can never be replayed. Read with the live ones through the
//! `analysis_trials` view (see [`super::analysable`]).

use sqlx::AnyPool;

/// One imported row, as stored: the original values kept verbatim beside what they mean here.
pub struct ImportedTrial<'a> {
    pub id: String,
    /// SHA-256 (hex) of the row's fields as read: the same row is never imported twice.
    pub row_hash: &'a str,
    /// Line of the file it came from (1 = the header).
    pub source_line: i64,
    pub game: &'static str,
    pub variant: &'static str,
    /// JSON, as in `trials.parameter`.
    pub parameter: String,
    pub original_task: &'a str,
    pub original_mode: &'a str,
    /// Verbatim, the unknown values (`#NAME?`, empty) too: `analysis_trials` gives those rows
    /// no participant (see `crate::legacy::UNKNOWN_PARTICIPANTS`).
    pub original_participant: &'a str,
    pub original_run_time: &'a str,
    pub original_created_at: &'a str,
    pub original_robot_count: &'a str,
    pub user_agent: Option<&'a str>,
    pub completion_ticks: i64,
    pub created_at: &'a str,
}

/// Inserts the rows of `source` in one transaction (all or none), skipping those whose row
/// hash is already stored. For each row, whether it was inserted.
pub async fn insert_all(
    pool: &AnyPool,
    source: &str,
    rows: &[ImportedTrial<'_>],
    imported_at: &str,
) -> Result<Vec<bool>, sqlx::Error> {
    let mut tx = pool.begin().await?;
    let mut inserted = Vec::with_capacity(rows.len());
    for t in rows {
        let done = sqlx::query(
            "INSERT INTO imported_trials (id, source, row_hash, source_line, game, variant, parameter, \
             original_task, original_mode, original_participant, original_run_time, original_created_at, \
             original_robot_count, user_agent, completion_ticks, created_at, imported_at) \
             VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14, $15, $16, $17) \
             ON CONFLICT (row_hash) DO NOTHING",
        )
        .bind(&t.id)
        .bind(source)
        .bind(t.row_hash)
        .bind(t.source_line)
        .bind(t.game)
        .bind(t.variant)
        .bind(&t.parameter)
        .bind(t.original_task)
        .bind(t.original_mode)
        .bind(t.original_participant)
        .bind(t.original_run_time)
        .bind(t.original_created_at)
        .bind(t.original_robot_count)
        .bind(t.user_agent)
        .bind(t.completion_ticks)
        .bind(t.created_at)
        .bind(imported_at)
        .execute(&mut *tx)
        .await?;
        let inserted_now = done.rows_affected() == 1;
        if inserted_now && crate::legacy::participant_known(t.original_participant) {
            // The import's own pseudonym, drawn once per original value (see
            // `crate::analysis::pseudonym`): what the downloads publish instead. A row
            // stored before has one already (its import's, or the migration's).
            sqlx::query("INSERT INTO imported_participants (original, pseudonym) VALUES ($1, $2) ON CONFLICT (original) DO NOTHING")
                .bind(t.original_participant)
                .bind(uuid::Uuid::new_v4().simple().to_string())
                .execute(&mut *tx)
                .await?;
        }
        inserted.push(inserted_now);
    }
    tx.commit().await?;
    Ok(inserted)
}
