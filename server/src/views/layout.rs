//! The page shell every page shares: head, site header and navigation, footer.

use maud::{html, Markup, DOCTYPE};

/// A complete page titled `title` (plain text) around `body`.
pub fn page(title: &str, body: Markup) -> Markup {
    html! {
        (DOCTYPE)
        html lang="en" {
            head {
                meta charset="utf-8";
                meta name="viewport" content="width=device-width, initial-scale=1";
                title { (title) " – SwarmControl" }
                link rel="stylesheet" href="/static/css/site.css";
                link rel="icon" href="/static/favicon.svg" type="image/svg+xml";
            }
            body {
                header class="site-header" {
                    a class="site-name" href="/" { "SwarmControl" }
                    nav class="site-nav" {
                        a href="/" { "Games" } " "
                        a href="/watch" { "Watch the AI" } " "
                        a href="/results" { "Results" }
                    }
                }
                main { (body) }
                footer class="site-footer" { "SwarmControl: a research platform for controlling robot swarms." }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn page_escapes_the_title() {
        assert!(page("<script>", html! {})
            .into_string()
            .contains("<title>&lt;script&gt; – SwarmControl</title>"));
    }
}
