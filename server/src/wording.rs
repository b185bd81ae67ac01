//! Counts in words, one way for every page: "1 game", "2 games".

/// `n` with the noun `one` or `many` as it takes.
pub fn plural(n: u64, one: &str, many: &str) -> String {
    if n == 1 {
        format!("1 {one}")
    } else {
        format!("{n} {many}")
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn one_is_singular_and_every_other_count_plural() {
        assert_eq!(super::plural(1, "game", "games"), "1 game");
        assert_eq!(super::plural(0, "game", "games"), "0 games");
        assert_eq!(super::plural(2, "level held", "levels held"), "2 levels held");
    }
}
