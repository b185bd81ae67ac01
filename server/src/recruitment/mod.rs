//! Crowdsourcing (issue 9): participants sent by a recruiting service (Prolific, Mechanical
//! Turk) arrive with the service's ids in the study link. The pages a link can point to
//! (`/`, `/consent`, `/play/<game>`) read them ([`referral`]), store them with the
//! participant ([`store`]), every trial started afterwards carries them (downloads show
//! them to researchers only, see `crate::researcher`), and the end screen gives the
//! recruiter's completion code or link once the study's trials are played ([`completion`]).

pub mod code;
pub mod completion;
pub mod referral;
pub mod store;

use sqlx::AnyPool;

use crate::error::PageError;
use crate::participant::Participant;
use referral::Arrival;

impl Arrival {
    /// Stores the arrival's referral, if any, with `participant`. Stored on arrival, before
    /// consent: the consent page is a step of its own and the link's query would be lost
    /// on the way from the landing page; the consent page then says what is kept.
    pub async fn record(&self, pool: &AnyPool, participant: &Participant) -> Result<(), PageError> {
        let Some(referral) = &self.0 else {
            return Ok(());
        };
        match store::record(pool, participant.id, referral).await? {
            store::Recorded::Stored => Ok(()),
            store::Recorded::TooMany => Err(PageError::BadRequest(format!(
                "This browser has already arrived with {} different study links; no more are stored. \
                 Please take part from another browser, or contact the researchers.",
                store::MAX_PER_PARTICIPANT
            ))),
        }
    }
}
