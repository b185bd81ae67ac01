//! A participant's recruiter ids (`recruitments`, the ids a Prolific or MTurk study link
//! carried) as a withdrawal reads and deletes them.

use sqlx::AnyPool;

use crate::trials::writes::Tx;

/// One study link a participant arrived with.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Recruitment {
    pub service: String,
    pub participant: String,
    pub study: String,
    pub session: String,
    pub first_seen_at: String,
    pub last_seen_at: String,
}

/// Every study link the participant `id` arrived with, first seen first.
pub async fn of_participant(pool: &AnyPool, id: &str) -> sqlx::Result<Vec<Recruitment>> {
    let rows: Vec<(String, String, String, String, String, String)> = sqlx::query_as(
        "SELECT service, external_id, study_id, session_id, first_seen_at, last_seen_at FROM recruitments \
         WHERE participant_id = $1 ORDER BY first_seen_at, id",
    )
    .bind(id)
    .fetch_all(pool)
    .await?;
    Ok(rows
        .into_iter()
        .map(
            |(service, participant, study, session, first_seen_at, last_seen_at)| Recruitment {
                service,
                participant,
                study,
                session,
                first_seen_at,
                last_seen_at,
            },
        )
        .collect())
}

/// Our participants who arrived with the recruiting service's participant id `external`
/// (any service: a Prolific id and an MTurk worker id do not look alike).
pub async fn participants_with(pool: &AnyPool, external: &str) -> sqlx::Result<Vec<String>> {
    let rows: Vec<(String,)> = sqlx::query_as(
        "SELECT DISTINCT participant_id FROM recruitments WHERE external_id = $1 ORDER BY participant_id",
    )
    .bind(external)
    .fetch_all(pool)
    .await?;
    Ok(rows.into_iter().map(|(id,)| id).collect())
}

/// Deletes the participant's recruiter ids (after their starts, which reference them).
pub async fn erase(tx: &mut Tx, id: &str) -> sqlx::Result<u64> {
    Ok(sqlx::query("DELETE FROM recruitments WHERE participant_id = $1")
        .bind(id)
        .execute(&mut **tx)
        .await?
        .rows_affected())
}
