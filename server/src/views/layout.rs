//! The page shell every page shares: head, site header and navigation, footer.

use maud::{html, Markup, DOCTYPE};

use crate::static_names::url;

/// A complete page titled `title` (plain text) around `body`.
pub fn page(title: &str, body: Markup) -> Markup {
    shell(title, html! {}, html! {}, body)
}

/// Which build of the wasm client a page runs (scripts/lib/toolchain.sh builds both).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bundle {
    /// The play, sandbox and landing pages': the client without the automatic controller
    /// and the lab, 5 % smaller.
    Play,
    /// `/watch`'s: the whole client.
    Watch,
}

impl Bundle {
    fn dir(self) -> &'static str {
        match self {
            Bundle::Play => "/static/pkg",
            Bundle::Watch => "/static/watch-pkg",
        }
    }
}

/// A page whose script loads the wasm client (play, sandbox, /watch). Its head asks for the
/// scripts and the module at once, beside the HTML, where the scripts' imports would find
/// them one after another: four round trips fewer on a slow link (docs/performance.md).
/// `static/js/boot.js` loads the glue and the module these links name (`client-glue`,
/// `client-module`), so the bundle is named here only; every name is the file's hashed one
/// (`crate::static_names`), so a repeat visit finds them all in the browser's cache; the module's preload matches its
/// fetch (same URL, CORS mode, same-origin credentials), so it is downloaded once.
/// `first` opens the head, before the stylesheet (which holds back every script after it):
/// the play page's trial request (`play::trial_request`).
pub fn game_page(title: &str, bundle: Bundle, first: Markup, body: Markup) -> Markup {
    let dir = bundle.dir();
    let scripts: &[&str] = match bundle {
        Bundle::Play => &[
            "/static/js/boot.js",
            "/static/js/load-progress.js",
            "/static/js/early-keys.js",
        ],
        Bundle::Watch => &["/static/js/boot.js", "/static/js/load-progress.js"],
    };
    let head = html! {
        @for script in scripts {
            link rel="modulepreload" href=(url(script));
        }
        (client_glue(bundle))
        link rel="preload" id="client-module" href=(url(&format!("{dir}/swarm_client_bg.wasm"))) as="fetch" crossorigin="anonymous";
    };
    shell(title, first, head, body)
}

/// The preload link of `bundle`'s glue, whose `href` `boot.js` (and the landing page's
/// `previews.js`) import.
pub fn client_glue(bundle: Bundle) -> Markup {
    html! {
        link rel="modulepreload" id="client-glue" href=(url(&format!("{}/swarm_client.js", bundle.dir())));
    }
}

fn shell(title: &str, first: Markup, head: Markup, body: Markup) -> Markup {
    html! {
        (DOCTYPE)
        html lang="en" {
            head {
                meta charset="utf-8";
                (first)
                meta name="viewport" content="width=device-width, initial-scale=1";
                title { (title) " – SwarmControl" }
                link rel="stylesheet" href=(url("/static/css/site.css"));
                link rel="icon" href=(url("/static/favicon.svg")) type="image/svg+xml";
                (head)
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
                footer class="site-footer" {
                    "SwarmControl: a research platform for controlling robot swarms. "
                    a href="/my-data" { "Your data" }
                }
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
