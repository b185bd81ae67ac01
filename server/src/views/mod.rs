//! Every page and HTML fragment the server sends, rendered with maud: a value spliced into
//! a template is escaped unless it is [`maud::Markup`] already, so no call site has to
//! remember to escape, or decide whether a value is safe. Handlers extract, query and call
//! one of these; the views only arrange what they are given.
//!
//! No inline scripts or styles (the Content-Security-Policy forbids them): pages load
//! their scripts from `/static/js/` and are styled by `/static/css/site.css`.

pub mod completion;
pub mod consent;
pub mod end_screen;
pub mod error;
mod form;
pub mod landing;
pub mod layout;
pub mod play;
pub mod results;
pub mod stars;
pub mod watch;
