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
pub mod my_data;
pub mod play;
pub mod replay;
pub mod results;
pub mod stars;
mod touch_arrows;
pub mod watch;

/// The definitions of the experiments this server loaded from files, for the page's client
/// (which knows only the built-in games): a JSON array of their canonical sources in a
/// `<script type="application/json">`, read by `client/src/page/experiments.rs`.
pub fn loaded_experiments() -> maud::Markup {
    let sources: Vec<&str> = swarm_core::games::registered()
        .iter()
        .filter_map(|g| g.source)
        .collect();
    json_script("experiment-definitions", &sources)
}

/// `value` as JSON in a `<script type="application/json" id=ID>`, a data block the page's
/// scripts read (no code: the Content-Security-Policy allows it). `</` cannot end the
/// element early: JSON allows `<\/` for `</`.
pub fn json_script(id: &str, value: &impl serde::Serialize) -> maud::Markup {
    let json = serde_json::to_string(value)
        .expect("the pages' data serialises")
        .replace("</", "<\\/");
    maud::html! {
        script type="application/json" id=(id) { (maud::PreEscaped(json)) }
    }
}
