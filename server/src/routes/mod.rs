//! Request handlers, by kind of response.

pub mod api;
pub mod health;
pub mod pages;
pub mod play;
mod level_query;
pub mod preview;
pub mod results;
pub mod watch;
