//! The page of a failed page request: a [`PageError`] answers with its status and this page
//! of its words.

use axum::response::{IntoResponse, Response};
use maud::{html, Markup};

use super::layout::page;
use crate::error::PageError;

impl IntoResponse for PageError {
    fn into_response(self) -> Response {
        let (status, title, text) = self.described();
        (status, error_page(title, text)).into_response()
    }
}

/// "Not found", "Bad request" …: `title` and the sentence saying what went wrong.
fn error_page(title: &str, text: &str) -> Markup {
    page(
        title,
        html! {
            h1 { (title) }
            p { (text) }
            p { a href="/" { "Back to the games" } }
        },
    )
}
