//! Maximum bipartite matching for the small sets of the win tests (six goals, six blocks):
//! Kuhn's augmenting paths, O(V·E), deterministic (candidates are tried in index order).

/// Matches each left item to a distinct right item for which `allowed(left, right)` holds,
/// as many as possible. Returns, for every left item, its right item if it got one.
pub fn maximum_matching(left: usize, right: usize, allowed: impl Fn(usize, usize) -> bool) -> Vec<Option<usize>> {
    let mut owner: Vec<Option<usize>> = vec![None; right];
    for l in 0..left {
        let mut visited = vec![false; right];
        augment(l, &allowed, &mut owner, &mut visited);
    }
    let mut result = vec![None; left];
    for (r, l) in owner.iter().enumerate() {
        if let Some(l) = l {
            result[*l] = Some(r);
        }
    }
    result
}

/// Tries to give `l` a right item, re-seating earlier owners along an augmenting path.
fn augment(
    l: usize,
    allowed: &impl Fn(usize, usize) -> bool,
    owner: &mut [Option<usize>],
    visited: &mut [bool],
) -> bool {
    for r in 0..owner.len() {
        if visited[r] || !allowed(l, r) {
            continue;
        }
        visited[r] = true;
        if owner[r].is_none_or(|other| augment(other, allowed, owner, visited)) {
            owner[r] = Some(l);
            return true;
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn re_seats_a_greedy_choice_to_match_everyone() {
        // Goal 0 could use block 0 or 1, goal 1 only block 0: greedy would strand goal 1.
        let allowed = |l: usize, r: usize| matches!((l, r), (0, 0) | (0, 1) | (1, 0));
        assert_eq!(maximum_matching(2, 2, allowed), vec![Some(1), Some(0)]);
    }

    #[test]
    fn one_block_spanning_two_goals_counts_once() {
        let allowed = |_l: usize, r: usize| r == 0;
        let m = maximum_matching(2, 3, allowed);
        assert_eq!(m.iter().filter(|x| x.is_some()).count(), 1);
    }

    #[test]
    fn nothing_allowed_matches_nothing() {
        assert_eq!(maximum_matching(3, 3, |_, _| false), vec![None; 3]);
        assert!(maximum_matching(0, 3, |_, _| true).is_empty());
    }
}
