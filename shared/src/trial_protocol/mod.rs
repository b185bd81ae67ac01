//! The trial API's contract, written once for the browser client and the server: the
//! messages of `POST /api/trials/start`, `POST /api/trials` and `GET /api/trials/{id}`
//! ([`messages`]), the paths they live at ([`paths`]) and the page attributes and start
//! script settings that hand a game page its trial ([`page`]). Both ends use these types and
//! nothing else, so a field renamed here is renamed on both sides by the compiler; the tests
//! hold a sample of each message to its JSON, byte for byte.

pub mod messages;
pub mod page;
pub mod paths;

pub use messages::{
    ErrorBody, FrameReport, Receipt, StartRequest, Started, StatusView, Submission, TrialStatus, TrialView,
};

#[cfg(test)]
mod samples;
