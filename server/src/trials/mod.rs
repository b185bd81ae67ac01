//! Trials, in one place: the server's domain of trials and their store. The operations on
//! a trial, over the trial API's types (`swarm_core::trial_protocol`), each a function the
//! routes call: [`start`] hands one out, [`submit`] stores its record, [`judge`] claims
//! pending trials and gives each its verdict by replay, [`read`] shows a participant their
//! own ([`error`]: why one did not do as asked).
//!
//! Below them the `trials`, `trial_assignments` and `imported_trials` tables and the
//! `analysis_trials` view. Every query on them is in this module, and every reader says by
//! name which trials it reads:
//!
//! * [`analysable`]: verified by replay, and imported (the results' rule). What anyone but a
//!   trial's sender sees: results pages and JSON, default downloads ([`export`]), the end
//!   screen's plot and ranking and the balanced assignment (both from the in-memory tables of
//!   `crate::analysis::cache`, which read through here), the completion code's count (those
//!   two leave out trials whose page went away while they ran).
//! * [`own`]: one participant's own trials, any status, each marked with it: the end
//!   screen, `GET /api/trials/{id}`, the stars, their marks on the results plots.
//! * [`replayable`]: one trial for its replay page: anyone's once verified, else its
//!   sender's only.
//! * [`writes`]: a submission (pending), the verification queue's claims and verdicts, all
//!   committed in groups by [`writer`].
//! * [`assignments`]: the trials handed out, and [`holds`]: the level each participant holds
//!   in an experiment; [`imported`]: the imported rows.
//! * [`attrition`]: every start by people and how it ended, records or none (the results'
//!   attrition table; its verified records come from `crate::analysis::cache`), and
//!   [`withdrawn`]: a withdrawn participant's trials deleted, their starts kept as counts.
//!
//! Status, origin and outcome are typed ([`kinds`]), the record ↔ row mapping is [`rows`]
//! (its typed columns: [`columns`]); [`filters`] is what a results request selects (its
//! query, checked), which every reader above takes.
//! docs/decisions.md ("One rule for which trials a view counts") says why.

pub mod analysable;
pub mod assignments;
pub mod attrition;
pub mod columns;
pub mod error;
pub mod export;
pub mod filters;
pub mod holds;
pub mod imported;
pub mod judge;
pub mod kinds;
pub mod own;
pub mod pending;
pub mod pending_addresses;
pub mod read;
pub mod replayable;
pub mod rows;
pub mod sql;
pub mod start;
pub mod submit;
#[cfg(test)]
pub mod testing;
pub mod withdrawn;
pub mod writer;
pub mod writes;
