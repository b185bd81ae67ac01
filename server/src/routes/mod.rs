//! Request handlers, by kind of response.

pub mod api;
pub mod completions;
pub mod health;
mod level_query;
pub mod my_data;
pub mod pages;
pub mod play;
pub mod preview;
pub mod replay;
pub mod results;
pub mod watch;
