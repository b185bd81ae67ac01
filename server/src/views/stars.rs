//! The stars ("merit badges") as HTML, by the rules of `crate::stars`: a row of stars, as
//! many filled as verified wins, or one star "×N"; then how many wins are being checked.

use maud::{html, Markup};

use crate::stars::{end_of_game, landing};

fn row(total: u64, filled: u64, wins: u64) -> Markup {
    html! {
        span class="stars" role="img" aria-label=(wins_label(wins)) {
            @for i in 0..total {
                @if i < filled {
                    span class="star filled" { "★" }
                } @else {
                    span class="star" { "☆" }
                }
            }
        }
    }
}

fn wins_label(wins: u64) -> String {
    match wins {
        1 => "1 game won".to_owned(),
        n => format!("{n} games won"),
    }
}

/// The stars on the end screen.
pub fn end_of_game_stars(wins: u64) -> Markup {
    match end_of_game(wins) {
        Some((total, filled)) => row(total, filled, wins),
        None => html! {
            span class="stars" role="img" aria-label=(wins_label(wins)) {
                span class="star filled" { "★" } "×" (wins)
            }
        },
    }
}

/// The stars of `game` on the landing page.
pub fn landing_stars(wins: u64, base: u32) -> Markup {
    let (total, filled) = landing(wins, base);
    row(total, filled, wins)
}

/// After the stars: how many wins still await their verdict (nothing when none do).
pub fn checking(pending: u64) -> Markup {
    html! {
        @match pending {
            0 => {}
            1 => { " " span class="checking" { "(1 more win being checked)" } }
            n => { " " span class="checking" { "(" (n) " more wins being checked)" } }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn end_of_game_stars_are_filled_by_wins() {
        assert!(end_of_game_stars(7).into_string().contains("×7"));
        let two = end_of_game_stars(2).into_string();
        assert_eq!(two.matches("star filled").count(), 2);
        assert_eq!(two.matches("class=\"star\"").count(), 3);
    }

    #[test]
    fn landing_stars_are_labelled_and_checking_counted() {
        assert!(landing_stars(1, 3).into_string().contains("aria-label=\"1 game won\""));
        assert_eq!(checking(0).into_string(), "");
        assert!(checking(1).into_string().contains("1 more win being checked"));
        assert!(checking(3).into_string().contains("3 more wins being checked"));
    }
}
