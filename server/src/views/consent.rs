//! The consent page (`/consent`): what the study is and keeps, and the form that accepts.

use maud::{html, Markup};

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
                        strong { "Anonymous." }
                        " We give your browser a random ID, stored in a cookie, so we can \
                         tell your games apart from other people's. We do not store your name, e-mail address or IP \
                         address. With each game we store what you did in it and your browser's user-agent string \
                         (which browser and system you use)."
                    }
                    li { strong { "Short." } " A game takes 1 to 10 minutes." }
                    li { strong { "Voluntary." } " You may stop at any time, for any reason, by closing the page." }
                    li { strong { "Age." } " You must be 18 years or older to take part." }
                    li { strong { "Use of the data." } " The anonymous game records may be published for research." }
                    @if let Some(service) = c.recruited_through {
                        li {
                            strong { "Recruited through " (service) "." }
                            " You came here from " (service) ", which passed us your " (service)
                            " ID; we store it with your games so the researchers can confirm \
                             your participation (and pay you). It is never published or shown on this site."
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
