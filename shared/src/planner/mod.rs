//! The planner: the best time a search can find for a trial, with full knowledge of the
//! simulation. A beam search over the inputs the game's input kind allows
//! ([`actions`]), each held for a few ticks, simulating every candidate with the real
//! simulation through a person's [`TrialRun`] (the game's time limit; never an idle tick, so
//! the idle pause never opens), ranked by the win test's progress measure ([`progress`],
//! with [`grid`]'s geodesic distances), a fixed number of candidates per search: the same
//! trial and budget give the same log on any number of threads (children are reduced in a
//! fixed order). Its log verifies as a person's (docs/planner.md).

pub mod actions;
mod approach;
mod field_cache;
mod fit;
mod food;
pub mod grid;
pub mod progress;
mod search;

pub use search::{plan, Found, Options};
