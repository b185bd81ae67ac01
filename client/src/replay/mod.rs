//! The replay page (`/trials/{id}/replay`): a stored trial played back from its input log
//! by the core's own replay, with play and pause, speeds from ¼× to 16×, single steps, a
//! scrub bar, the four views and the overlays, and the automatic controller racing beside.
//!
//! * [`track`]: one log with random access (snapshots every 5 s, the paths so far);
//! * [`session`]: the page's state (speed, view, overlays, the race) and what the replay
//!   found against the stored record;
//! * [`text`]: the strings;
//! * [`app`]: the browser wiring.
//!
//! All but `app` is pure and tested natively.

pub mod app;
pub mod session;
pub mod text;
pub mod track;

#[cfg(test)]
mod tests;
