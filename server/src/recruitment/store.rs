//! The `recruitments` table: which recruiting service's ids a participant arrived with (how
//! many trials were played under each is `crate::trials::analysable`'s to count). A trial is tied to its recruitment when it is
//! started (`trial_assignments.recruitment_id`, see crate::trials::assignments), so a person who takes
//! part in two studies from one browser has each study's trials apart.

use sqlx::AnyPool;
use uuid::Uuid;

use super::referral::{Referral, Service};
use crate::timestamp;

/// Distinct recruitments one participant (one browser) may have. Real ones have one or a
/// few; the bound keeps a script from growing the table through one cookie.
pub const MAX_PER_PARTICIPANT: i64 = 20;

#[derive(Debug, PartialEq, Eq)]
pub enum Recorded {
    Stored,
    /// [`MAX_PER_PARTICIPANT`] other recruitments exist already; nothing was stored.
    TooMany,
}

/// Records that `participant` arrived with `referral`: a new row, or the time it was seen
/// last, which makes it the recruitment the participant's next trials belong to.
pub async fn record(pool: &AnyPool, participant: Uuid, referral: &Referral) -> sqlx::Result<Recorded> {
    let participant = participant.hyphenated().to_string();
    let study = referral.study.as_deref().unwrap_or("");
    let session = referral.session.as_deref().unwrap_or("");
    let now = timestamp::now();
    let seen_again = sqlx::query(
        "UPDATE recruitments SET last_seen_at = $1 WHERE participant_id = $2 AND service = $3 \
         AND external_id = $4 AND study_id = $5 AND session_id = $6",
    )
    .bind(&now)
    .bind(&participant)
    .bind(referral.service.name())
    .bind(&referral.participant)
    .bind(study)
    .bind(session)
    .execute(pool)
    .await?
    .rows_affected();
    if seen_again > 0 {
        return Ok(Recorded::Stored);
    }
    let (others,): (i64,) = sqlx::query_as("SELECT COUNT(*) FROM recruitments WHERE participant_id = $1")
        .bind(&participant)
        .fetch_one(pool)
        .await?;
    if others >= MAX_PER_PARTICIPANT {
        return Ok(Recorded::TooMany);
    }
    // ON CONFLICT: two first page loads of one link can race (a few rows past the bound
    // under such races are harmless).
    sqlx::query(
        "INSERT INTO recruitments (id, participant_id, service, external_id, study_id, session_id, first_seen_at, last_seen_at) \
         VALUES ($1, $2, $3, $4, $5, $6, $7, $7) \
         ON CONFLICT (participant_id, service, external_id, study_id, session_id) \
         DO UPDATE SET last_seen_at = excluded.last_seen_at",
    )
    .bind(Uuid::new_v4().hyphenated().to_string())
    .bind(&participant)
    .bind(referral.service.name())
    .bind(&referral.participant)
    .bind(study)
    .bind(session)
    .bind(&now)
    .execute(pool)
    .await?;
    Ok(Recorded::Stored)
}

/// Whether `participant` arrived before with another recruiter participant id than
/// `referral`'s (another service, or another id at the service): then the link is another
/// person's. Another study or session of the same id is the same person.
pub async fn names_someone_else(pool: &AnyPool, participant: Uuid, referral: &Referral) -> sqlx::Result<bool> {
    let row: Option<(i64,)> = sqlx::query_as(
        "SELECT 1 FROM recruitments WHERE participant_id = $1 AND NOT (service = $2 AND external_id = $3) LIMIT 1",
    )
    .bind(participant.hyphenated().to_string())
    .bind(referral.service.name())
    .bind(&referral.participant)
    .fetch_optional(pool)
    .await?;
    Ok(row.is_some())
}

/// The service of the participant's current recruitment (the one seen last), if any.
pub async fn current_service(pool: &AnyPool, participant: Uuid) -> sqlx::Result<Option<Service>> {
    let row: Option<(String,)> = sqlx::query_as(
        "SELECT service FROM recruitments WHERE participant_id = $1 ORDER BY last_seen_at DESC, id DESC LIMIT 1",
    )
    .bind(participant.hyphenated().to_string())
    .fetch_optional(pool)
    .await?;
    Ok(row.and_then(|(s,)| Service::from_name(&s)))
}

/// A stored recruitment, as the researcher's completions list shows it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Recruitment {
    pub id: String,
    pub service: String,
    /// The service's participant id (PROLIFIC_PID, workerId).
    pub participant: String,
    /// The study's and the submission's ids ('' when the link had none).
    pub study: String,
    pub session: String,
    pub first_seen_at: String,
}

/// Every recruitment, first arrivals first.
pub async fn all(pool: &AnyPool) -> sqlx::Result<Vec<Recruitment>> {
    let rows: Vec<(String, String, String, String, String, String)> = sqlx::query_as(
        "SELECT id, service, external_id, study_id, session_id, first_seen_at FROM recruitments \
         ORDER BY first_seen_at, id",
    )
    .fetch_all(pool)
    .await?;
    Ok(rows
        .into_iter()
        .map(
            |(id, service, participant, study, session, first_seen_at)| Recruitment {
                id,
                service,
                participant,
                study,
                session,
                first_seen_at,
            },
        )
        .collect())
}
