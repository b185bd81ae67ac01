//! Crowdsourcing (issue 9): participants sent by a recruiting service (Prolific, Mechanical
//! Turk) arrive with the service's ids in the study link. The pages a link can point to
//! (`/`, `/consent`, `/play/<game>`) read them ([`referral`]), hold them in a cookie until
//! consent ([`held`]), then store them with the participant ([`store`]), every trial started afterwards carries them (downloads show
//! them to researchers only, see `crate::researcher`), and the end screen gives the
//! recruiter's completion code or link once the study's trials are played ([`completion`]).

pub mod code;
pub mod completion;
pub mod held;
pub mod referral;
pub mod store;

use axum::http::HeaderValue;
use sqlx::AnyPool;

use crate::error::PageError;
use crate::participant::Participant;
use referral::Arrival;

impl Arrival {
    /// Stores the arrival's referral, if any, with `participant` once they have consented;
    /// before, nothing is stored and the answer must carry the returned cookie that holds
    /// it ([`held`]) until the consent form is accepted.
    pub async fn record(
        &self,
        pool: &AnyPool,
        participant: &Participant,
        secure_cookies: bool,
    ) -> Result<Option<HeaderValue>, PageError> {
        let Some(referral) = &self.0 else {
            return Ok(None);
        };
        if !participant.consented {
            return Ok(Some(held::hold(referral, secure_cookies)));
        }
        store_referral(pool, participant, referral).await.map(|()| None)
    }
}

/// Stores `referral` with `participant` (who has consented).
pub async fn store_referral(
    pool: &AnyPool,
    participant: &Participant,
    referral: &referral::Referral,
) -> Result<(), PageError> {
    match store::record(pool, participant.id, referral).await? {
        store::Recorded::Stored => Ok(()),
        store::Recorded::TooMany => Err(PageError::BadRequest(format!(
            "This browser has already arrived with {} different study links; no more are stored. \
             Please take part from another browser, or contact the researchers.",
            store::MAX_PER_PARTICIPANT
        ))),
    }
}
