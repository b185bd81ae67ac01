//! The consent page (`/consent`): what the study is and keeps, and the form that accepts.

use maud::{html, Markup};

use crate::stored_data::{Kept, REPLAYS_ARE_PUBLIC, STORED};

/// What the consent page says to one visitor.
pub struct Consent<'a> {
    /// They have agreed already.
    pub already: bool,
    /// The recruiting service they came from (its title), if any; its id for them is not
    /// shown: the page is anyone's who holds the cookie.
    pub recruited_through: Option<&'a str>,
    /// Who to ask about the study (`--contact`).
    pub contact: Option<&'a str>,
    /// Where to go after accepting (a checked local path).
    pub next: &'a str,
    /// How long the cookies last (`--participant-cookie-days`).
    pub cookie_days: u32,
    /// `--retention-days`, if set.
    pub retention_days: Option<u32>,
}

/// How long a field is kept, in the page's words.
fn kept(kept: Kept, retention_days: Option<u32>) -> String {
    match (kept, retention_days) {
        (Kept::WithTheData, _) => "Kept with the study's data, until you withdraw.".to_owned(),
        (Kept::RetentionDays, Some(days)) => format!("Deleted after {days} days, or when you withdraw."),
        (Kept::RetentionDays, None) => "Kept until the study's data are deleted, or until you withdraw.".to_owned(),
        (Kept::Minutes, _) => {
            let seconds =
                crate::shared_buckets::FORGET_AFTER_MS / 1000 + crate::forgetting::BUCKETS_EVERY.as_secs() as i64;
            format!("Deleted within {} minutes.", (seconds + 59) / 60)
        }
    }
}

pub fn consent_page(c: &Consent) -> Markup {
    super::layout::page(
        "Consent",
        html! {
            h1 { "Before you play" }
            @if c.already {
                p class="notice" { "You have already agreed; you can go straight on." }
            }
            section class="consent" {
                p {
                    "SwarmControl is a research study on how people control large groups (swarms) of robots \
                     that all receive the same command. By playing, you help us learn which ways of controlling \
                     and displaying a swarm work best."
                }
                ul {
                    li {
                        strong { "Pseudonymous." }
                        " We do not store your name, e-mail address or network (IP) address (only a keyed \
                         hash of it, for minutes, against floods of requests). What we store is listed below; \
                         the cookie with your browser's id lasts " (c.cookie_days) " days. You can see, download \
                         or delete everything stored about you on "
                        a href="/my-data" { "your data's page" } "."
                    }
                    li { strong { "Short." } " A game takes 1 to 10 minutes." }
                    li { strong { "Voluntary." } " You may stop at any time, for any reason, by closing the page." }
                    li { strong { "Age." } " You must be 18 years or older to take part." }
                    li {
                        strong { "Use of the data." }
                        " The game records, under your random id only, may be published for research."
                    }
                    li { strong { "Replays." } " " (REPLAYS_ARE_PUBLIC) }
                    @if let Some(service) = c.recruited_through {
                        li {
                            strong { "Recruited through " (service) "." }
                            " You came here from " (service) ", which passed us your " (service)
                            " ID; it is stored only once you accept, with your games, so the researchers can confirm \
                             your participation (and pay you). It is never published or shown on this site."
                        }
                    }
                }
                h2 { "What we store" }
                ul class="stored-data" {
                    @for field in STORED {
                        li data-columns=(field.columns.join(" ")) {
                            (field.what) " " em { (kept(field.kept, c.retention_days)) }
                        }
                    }
                }
                p {
                    "If you have questions about this study, "
                    @match c.contact {
                        Some(contact) => { "contact " strong { (contact) } }
                        None => { "contact the research team running this site" }
                    }
                    "."
                }
            }
            form method="post" action="/consent" class="consent-form" {
                input type="hidden" name="next" value=(c.next);
                button type="submit" { "I accept" }
            }
        },
    )
}
