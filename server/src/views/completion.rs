//! The end of a crowdsourced study on a recruited participant's end screen
//! (`crate::recruitment::completion`): how many trials are left, or the completion code
//! and the button back to the recruiting service.

use maud::{html, Markup, Render};

use crate::recruitment::completion::Progress;
use crate::recruitment::referral::Service;

/// The section for a participant recruited through `service`.
pub fn section(service: Service, progress: &Progress) -> Markup {
    let service = service.title();
    let games = |n: u64| if n == 1 { "game" } else { "games" };
    match *progress {
        Progress::Playing {
            played,
            needed,
            checking,
            gives_code,
        } => {
            let left = needed - played;
            html! {
                section class="completion notice" {
                    p {
                        "Study progress: " (played) " of " (needed) " " (games(needed)) " played"
                        @if checking >= left {
                            ", and " (checking) " more being checked: "
                            (if gives_code { "your completion code" } else { "the way back" })
                            " appears here once " (if checking == 1 { "it is" } else { "they are" }) " verified."
                        } @else {
                            @if checking > 0 { " (" (checking) " more being checked)" }
                            ". Play " (left) " more to complete the study"
                            @if gives_code { " and get your completion code" }
                            "."
                        }
                    }
                }
            }
        }
        Progress::Complete { ref code, ref link } => html! {
            section class="completion notice" aria-labelledby="completion-title" {
                h2 id="completion-title" { "You have completed the study. Thank you!" }
                @if let Some(code) = code {
                    p { "Your completion code for " (service) ": " strong class="completion-code" { (code) } }
                }
                @if let Some(link) = link {
                    p class="end-actions" {
                        a class="button completion-link" href=(Link(link)) {
                            "Return to " (service) " to confirm your participation"
                        }
                    }
                }
                p { "You may go on playing; further games are recorded too." }
            }
        },
    }
}

/// The completion URL in its `href`: escaped as every value is, and its single quotes
/// too (`&#39;`). It is the one operator-given URL on a page, of any printable ASCII, and
/// the end screen has always written it so; a check of the configured link (and the tests)
/// look for it that way.
struct Link<'a>(&'a str);

impl Render for Link<'_> {
    fn render_to(&self, buffer: &mut String) {
        for c in self.0.chars() {
            match c {
                '\'' => buffer.push_str("&#39;"),
                c => c.render_to(buffer),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn playing(played: u64, needed: u64, checking: u64) -> String {
        let progress = Progress::Playing {
            played,
            needed,
            checking,
            gives_code: true,
        };
        section(Service::Mturk, &progress).into_string()
    }

    #[test]
    fn progress_until_the_last_trial() {
        let html = playing(1, 3, 0);
        assert!(html.contains("1 of 3 games played. Play 2 more"), "{html}");
        assert!(!html.contains("completion-code"), "{html}");
        let html = playing(1, 3, 1);
        assert!(
            html.contains("1 of 3 games played (1 more being checked). Play 2 more"),
            "{html}"
        );
        let html = playing(2, 3, 1);
        assert!(
            html.contains("and 1 more being checked: your completion code appears here once it is verified"),
            "{html}"
        );
    }

    #[test]
    fn the_code_and_the_link_back() {
        let done = Progress::Complete {
            code: Some("C1A2B3C4".into()),
            link: Some("https://example.org/done?a=1&b=2&c=\"'><b>".into()),
        };
        let html = section(Service::Prolific, &done).into_string();
        assert!(
            html.contains("<strong class=\"completion-code\">C1A2B3C4</strong>"),
            "{html}"
        );
        assert!(
            html.contains(
                "href=\"https://example.org/done?a=1&amp;b=2&amp;c=&quot;&#39;&gt;&lt;b&gt;\">Return to Prolific"
            ),
            "{html}"
        );
        let link_only = Progress::Complete {
            code: None,
            link: Some("https://example.org/".into()),
        };
        assert!(!section(Service::Prolific, &link_only)
            .into_string()
            .contains("completion-code"));
    }
}
