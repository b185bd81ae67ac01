//! The original's "merit badges": a star per verified win, counted as the results count
//! trials by default: a star per level whose first verified trial the player won (winning a
//! level again adds none; `crate::trials::filters::Counted`). A win awaiting its replay
//! verification is shown as being checked and earns its star once verified; a rejected one
//! earns nothing. How many stars to draw, and how many filled; `crate::views::stars`
//! draws them.
//! - End of a game: more than five wins show one star "×N"; otherwise five stars, as many
//!   filled as wins.
//! - Landing page: max(base, wins) stars, base the definition's `landing_stars` (3; four for
//!   Varying visualization, one per mode), as
//!   many filled as wins, so the row grows past three.

/// How many stars to draw and how many of them filled, or `None` for the "×N" badge.
pub fn end_of_game(wins: u64) -> Option<(u64, u64)> {
    (wins <= 5).then_some((5, wins))
}

/// `base` is the game's own number (its definition's `landing_stars`).
pub fn landing(wins: u64, base: u32) -> (u64, u64) {
    (wins.max(u64::from(base)), wins)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn end_of_game_rule() {
        assert_eq!(end_of_game(0), Some((5, 0)));
        assert_eq!(end_of_game(5), Some((5, 5)));
        assert_eq!(end_of_game(6), None);
    }

    #[test]
    fn landing_rule_grows_past_three() {
        assert_eq!(landing(0, 3), (3, 0));
        assert_eq!(landing(2, 3), (3, 2));
        assert_eq!(landing(7, 3), (7, 7));
        let vv = swarm_core::games::find("varying-visualization").unwrap();
        assert_eq!(landing(1, vv.landing_stars), (4, 1), "four stars, one per mode");
    }
}
