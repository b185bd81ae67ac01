//! MDP value iteration, exactly as `policy_MDP` and the loop in `init()` of the original
//! coded it (docs/original.md C3.2), so that the remake's policy is the original's cell for cell.
//!
//! Semantics kept on purpose, quirks included:
//! * values start at −100 (obstacle), −1 (free), +100 (goal); rewards −1 free, +100 goal;
//! * a cell is skipped while its value equals −100 (that is how obstacles are told apart);
//! * 9 moves, evaluated in the order [`EVAL_ORDER`] (straight, diagonal, stay); a later move
//!   replaces the best only if strictly better;
//! * the intended move succeeds with 0.5, each ±45° neighbour move gets 0.25; for "stay" the
//!   original's `move == [0, 0]` test never held, so its neighbours are moves 0 and 7;
//! * V(s) ← γ·(R(s) + best payoff), γ = 0.97, exactly 200 in-place (Gauss–Seidel) sweeps in
//!   the order i outer, j inner; the goal cell is updated like any other;
//! * the stored policy is −(best move), pointing *behind* the object; D(b) = −policy.
//!
//! In f64, as JavaScript computed. A neighbour off the grid (only on grids without a border
//! of obstacles; the original would have thrown) counts as an obstacle.

use crate::controller::grid::{cell_of, Cell, Grid, SIZE};
use crate::Vec2;

/// Discount factor.
pub const GAMMA: f64 = 0.97;
/// Number of sweeps (the original had no convergence test).
pub const SWEEPS: usize = 200;
/// Probability that the intended move happens.
pub const PROB_STRAIGHT: f64 = 0.5;
/// The original's `moves`: +x, +x+y, +y, −x+y, −x, −x−y, −y, +x−y, stay (+y is down).
pub const MOVES: [(i32, i32); 9] = [
    (1, 0),
    (1, 1),
    (0, 1),
    (-1, 1),
    (-1, 0),
    (-1, -1),
    (0, -1),
    (1, -1),
    (0, 0),
];
/// The order the moves are tried in (`k`).
pub const EVAL_ORDER: [usize; 9] = [0, 2, 4, 6, 1, 3, 5, 7, 8];

const OBSTACLE_VALUE: f64 = -100.0;
const FREE_VALUE: f64 = -1.0;
const GOAL_VALUE: f64 = 100.0;

/// The value of every cell after the sweeps and the policy of the last sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct ValueIteration {
    values: [[f64; SIZE]; SIZE],
    /// −(best move) per cell, (0, 0) on obstacles (the original left those unset).
    policy: [[(i32, i32); SIZE]; SIZE],
}

impl ValueIteration {
    /// Runs the original's value iteration on `grid`.
    pub fn solve(grid: &Grid) -> Self {
        let mut values = [[FREE_VALUE; SIZE]; SIZE];
        let mut reward = [[FREE_VALUE; SIZE]; SIZE];
        for (i, column) in values.iter_mut().enumerate() {
            for (j, v) in column.iter_mut().enumerate() {
                if grid.is_obstacle((i, j)) {
                    *v = OBSTACLE_VALUE;
                }
            }
        }
        let (gi, gj) = grid.goal();
        values[gi][gj] = GOAL_VALUE;
        reward[gi][gj] = GOAL_VALUE;
        let mut policy = [[(0, 0); SIZE]; SIZE];
        for _ in 0..SWEEPS {
            for i in 0..SIZE {
                for j in 0..SIZE {
                    if values[i][j] == OBSTACLE_VALUE {
                        continue;
                    }
                    let (payoff, (dx, dy)) = best_move(&values, i, j);
                    values[i][j] = GAMMA * (reward[i][j] + payoff);
                    policy[i][j] = (-dx, -dy);
                }
            }
        }
        Self { values, policy }
    }

    pub fn value(&self, (i, j): Cell) -> f64 {
        self.values[i][j]
    }

    /// The stored policy of a cell: −(best move), unnormalised.
    pub fn policy(&self, (i, j): Cell) -> (i32, i32) {
        self.policy[i][j]
    }

    /// D(b) for an object in `cell`: the best move, diagonals unnormalised (±1, ±1).
    pub fn forward(&self, cell: Cell) -> Vec2 {
        let (px, py) = self.policy(cell);
        Vec2::new(-px as f32, -py as f32)
    }

    /// D(b) at a position (the cell containing it, no interpolation); zero off the field.
    pub fn forward_at(&self, p: Vec2) -> Vec2 {
        cell_of(p).map_or(Vec2::ZERO, |c| self.forward(c))
    }

    /// The forward directions as 20 strings, row j = 0 first, in numpad digits (6 = +x,
    /// 2 = +y down, 9 = up-right, 5 = stay), `#` on obstacles: the spec's notation.
    pub fn numpad_rows(&self, grid: &Grid) -> Vec<String> {
        (0..SIZE)
            .map(|j| {
                (0..SIZE)
                    .map(|i| {
                        if grid.is_obstacle((i, j)) {
                            return '#';
                        }
                        let (px, py) = self.policy((i, j));
                        let (dx, dy) = (-px, -py);
                        // Row of the numpad from dy (−1 up: 7 8 9), column from dx.
                        let digit = 5 + dx - 3 * dy;
                        char::from_digit(digit as u32, 10).expect("a numpad digit")
                    })
                    .collect()
            })
            .collect()
    }
}

/// The best expected next value at (i, j) and its move, as `policy_MDP` chose it.
fn best_move(values: &[[f64; SIZE]; SIZE], i: usize, j: usize) -> (f64, (i32, i32)) {
    let at = |(dx, dy): (i32, i32)| -> f64 {
        let (x, y) = (i as i32 + dx, j as i32 + dy);
        if (0..SIZE as i32).contains(&x) && (0..SIZE as i32).contains(&y) {
            values[x as usize][y as usize]
        } else {
            OBSTACLE_VALUE
        }
    };
    let side = (1.0 - PROB_STRAIGHT) / 2.0;
    let mut best = (-200.0, MOVES[8]);
    for k in EVAL_ORDER {
        // `moveR`/`moveL` of the original: k + 1 (or 0 from k ≥ 7) and k − 1 (or 7 from 0),
        // so the stay move (k = 8) mixes in moves 0 and 7.
        let right = MOVES[if k < 7 { k + 1 } else { 0 }];
        let left = MOVES[if k > 0 { k - 1 } else { 7 }];
        let payoff = PROB_STRAIGHT * at(MOVES[k]) + side * at(right) + side * at(left);
        if payoff > best.0 {
            best = (payoff, MOVES[k]);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::games::journal_maze;

    /// The derived policy of docs/original.md C3.2, rows y = 0..19, numpad digits of D(b).
    const SPEC_POLICY: [&str; SIZE] = [
        "####################",
        "#333333333333333211#",
        "#666666666666633211#",
        "#666666666666666544#",
        "#666666666666699877#",
        "#669999999999999877#",
        "#9998###############",
        "#999741111111111111#",
        "#998877444444444444#",
        "#988877744444444444#",
        "#988877777444444444#",
        "#988887777774444444#",
        "#988887777777777774#",
        "###############8777#",
        "#333333333333369777#",
        "#666666666666998877#",
        "#666666666669998887#",
        "#666666666999998887#",
        "#999999999999988887#",
        "####################",
    ];

    fn journal() -> (Grid, ValueIteration) {
        let grid = Grid::from_walls(&journal_maze::walls(), journal_maze::GOAL_CENTER);
        let vi = ValueIteration::solve(&grid);
        (grid, vi)
    }

    #[test]
    fn policy_on_the_journal_maze_is_the_spec_grid() {
        let (grid, vi) = journal();
        let rows = vi.numpad_rows(&grid);
        for (j, (got, want)) in rows.iter().zip(SPEC_POLICY).enumerate() {
            assert_eq!(got, want, "row y = {j}\nwhole grid:\n{}", rows.join("\n"));
        }
    }

    #[test]
    fn goal_value_is_about_1649_and_not_absorbing() {
        let (_, vi) = journal();
        let v = vi.value((16, 3));
        assert!((v - 1649.0).abs() < 1.0, "V(goal) = {v}");
        assert_eq!(vi.value((0, 0)), OBSTACLE_VALUE);
    }

    #[test]
    fn forward_is_minus_the_stored_policy_unnormalised() {
        let (_, vi) = journal();
        // Start cell (7, 15): '6', +x; cell (2, 18): '9', up-right (+1, −1).
        assert_eq!(vi.policy((7, 15)), (-1, 0));
        assert_eq!(vi.forward_at(Vec2::new(7.0, 15.5)), Vec2::new(1.0, 0.0));
        assert_eq!(vi.forward((2, 18)), Vec2::new(1.0, -1.0));
        assert_eq!(vi.forward((0, 5)), Vec2::ZERO);
        assert_eq!(vi.forward_at(Vec2::new(25.0, 5.0)), Vec2::ZERO);
    }
}
