//! Why a trial operation ([`super::start`], [`super::submit`], [`super::read`]) did not do
//! what it was asked, in its own words; the API answers each kind with its status
//! (`crate::routes::api`).

/// A refused or failed trial operation.
#[derive(Debug)]
pub enum TrialError {
    /// The request asks for what cannot be (an unknown game, a record that is not the
    /// trial's): the sentence says what.
    Refused(String),
    /// A trial id that is no id at all.
    Malformed(String),
    /// No such trial of the asking participant (someone else's is as absent as a made-up id).
    NotFound(String),
    /// The trial already has another record.
    Conflict(String),
    /// Our fault, not the request's: the cause is for the log, never for the client.
    Internal(String),
    /// The store failed (or is overloaded).
    Store(sqlx::Error),
}

impl From<sqlx::Error> for TrialError {
    fn from(e: sqlx::Error) -> Self {
        Self::Store(e)
    }
}

impl TrialError {
    pub fn refused(why: impl std::fmt::Display) -> Self {
        Self::Refused(why.to_string())
    }
}
