//! The page of a failed page request (`crate::error::PageError`).

use maud::{html, Markup};

use super::layout::page;

/// "Not found", "Bad request" …: `title` and the sentence saying what went wrong.
pub fn error_page(title: &str, text: &str) -> Markup {
    page(
        title,
        html! {
            h1 { (title) }
            p { (text) }
            p { a href="/" { "Back to the games" } }
        },
    )
}
