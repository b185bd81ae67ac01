//! The BFS planner of `ObjectManipulation_BFSGradient` (docs/original.md C3.2, "BFS alternative"):
//! the 4-connected distance map from the goal cell and its finite-difference gradient, exactly as
//! coded, so the BFS+PF+OR row can be replayed.
//!
//! Kept as coded:
//! * obstacles hold −1, cells never reached hold `infinity` = 400 (and enter the gradient
//!   as 400);
//! * the original's recursive relaxation never stepped into column 0 or row 0 (`x − 1 > 0`,
//!   `y − 1 > 0`); on a bordered grid those are obstacles anyway, and the breadth-first
//!   queue here reaches the same fixed point;
//! * gradient: central difference, one-sided where one neighbour is an obstacle, 0 where both
//!   are, and **gy = 0 whenever the cell above (y − 1) is an obstacle**, a leftover of the
//!   original; obstacles have gradient 0;
//! * D(b) = −∇M, not normalised (magnitudes 1, 0.5, √2 … occur).
//!
//! A neighbour off the grid counts as an obstacle (the original would have thrown).

use std::collections::VecDeque;

use crate::controller::grid::{cell_of, Cell, Grid, SIZE};
use crate::Vec2;

/// Distance of an obstacle cell.
pub const OBSTACLE: i32 = -1;
/// Distance of a free cell the search never reached (`mapXSize · mapYSize`).
pub const UNREACHED: i32 = (SIZE * SIZE) as i32;

/// The distance map M and its gradient.
#[derive(Clone, Debug, PartialEq)]
pub struct DistanceMap {
    /// `distance[i][j]`, column-major like the original's `map[x][y]`.
    distance: [[i32; SIZE]; SIZE],
    gradient: [[Vec2; SIZE]; SIZE],
}

impl DistanceMap {
    /// Distances from `grid`'s goal and the gradient of every cell.
    pub fn solve(grid: &Grid) -> Self {
        let distance = distances(grid);
        let mut gradient = [[Vec2::ZERO; SIZE]; SIZE];
        for (i, column) in gradient.iter_mut().enumerate() {
            for (j, g) in column.iter_mut().enumerate() {
                *g = gradient_at(&distance, i, j);
            }
        }
        Self { distance, gradient }
    }

    /// M of a cell: steps to the goal, [`OBSTACLE`] or [`UNREACHED`].
    pub fn distance(&self, (i, j): Cell) -> i32 {
        self.distance[i][j]
    }

    /// ∇M of a cell as the original computed it.
    pub fn gradient(&self, (i, j): Cell) -> Vec2 {
        self.gradient[i][j]
    }

    /// D(b) = −∇M for an object in `cell`, unnormalised.
    pub fn forward(&self, cell: Cell) -> Vec2 {
        -self.gradient(cell)
    }

    /// D(b) at a position (the cell containing it); zero off the field.
    pub fn forward_at(&self, p: Vec2) -> Vec2 {
        cell_of(p).map_or(Vec2::ZERO, |c| self.forward(c))
    }
}

fn distances(grid: &Grid) -> [[i32; SIZE]; SIZE] {
    let mut map = [[UNREACHED; SIZE]; SIZE];
    for (i, column) in map.iter_mut().enumerate() {
        for (j, d) in column.iter_mut().enumerate() {
            if grid.is_obstacle((i, j)) {
                *d = OBSTACLE;
            }
        }
    }
    let goal = grid.goal();
    map[goal.0][goal.1] = 0;
    let mut queue = VecDeque::from([goal]);
    while let Some((x, y)) = queue.pop_front() {
        let next = map[x][y] + 1;
        // The original's neighbour tests, in its order: x − 1 > 0, y + 1 < size, y − 1 > 0,
        // x + 1 < size.
        let neighbours = [
            (x > 1).then(|| (x - 1, y)),
            (y + 1 < SIZE).then(|| (x, y + 1)),
            (y > 1).then(|| (x, y - 1)),
            (x + 1 < SIZE).then(|| (x + 1, y)),
        ];
        for (nx, ny) in neighbours.into_iter().flatten() {
            if map[nx][ny] > next {
                map[nx][ny] = next;
                queue.push_back((nx, ny));
            }
        }
    }
    map
}

/// The original's `Gradient(x, y)`.
fn gradient_at(map: &[[i32; SIZE]; SIZE], i: usize, j: usize) -> Vec2 {
    let at = |dx: i32, dy: i32| -> i32 {
        let (x, y) = (i as i32 + dx, j as i32 + dy);
        if (0..SIZE as i32).contains(&x) && (0..SIZE as i32).contains(&y) {
            map[x as usize][y as usize]
        } else {
            OBSTACLE
        }
    };
    let here = at(0, 0);
    if here == OBSTACLE {
        return Vec2::ZERO;
    }
    let (left, right, up, down) = (at(-1, 0), at(1, 0), at(0, -1), at(0, 1));
    let gx = match (left == OBSTACLE, right == OBSTACLE) {
        (true, true) => 0.0,
        (true, false) => (right - here) as f32,
        (false, true) => (here - left) as f32,
        (false, false) => (right - left) as f32 / 2.0,
    };
    let gy = match (up == OBSTACLE, down == OBSTACLE) {
        // The original's leftover: the one-sided difference below was commented out.
        (true, _) => 0.0,
        (false, true) => (here - up) as f32,
        (false, false) => (down - up) as f32 / 2.0,
    };
    Vec2::new(gx, gy)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::games::journal_maze;

    fn journal() -> DistanceMap {
        DistanceMap::solve(&Grid::from_walls(&journal_maze::walls(), journal_maze::GOAL_CENTER))
    }

    #[test]
    fn distances_match_the_spec_and_corner_values() {
        let m = journal();
        assert_eq!(m.distance((16, 3)), 0);
        assert_eq!(m.distance((7, 15)), 43, "start cell");
        // CornerValuesD = [51, 41, 30, 24, 17]: cells (2,18), (18,18), (18,7), (1,12), (1,1).
        for (cell, d) in [
            ((2, 18), 51),
            ((18, 18), 41),
            ((18, 7), 30),
            ((1, 12), 24),
            ((1, 1), 17),
        ] {
            assert_eq!(m.distance(cell), d, "cell {cell:?}");
        }
        assert_eq!(m.distance((0, 5)), OBSTACLE);
        assert_eq!(m.distance((10, 13)), OBSTACLE);
        // Every free cell of the journal maze is reachable.
        for i in 1..SIZE - 1 {
            for j in 1..SIZE - 1 {
                assert_ne!(m.distance((i, j)), UNREACHED, "cell ({i}, {j})");
            }
        }
    }

    #[test]
    fn gradient_rules_as_coded() {
        let m = journal();
        // Start cell (7, 15): row 14 above is free, so central differences both ways.
        let d = |c| m.distance(c) as f32;
        let want = Vec2::new((d((8, 15)) - d((6, 15))) / 2.0, (d((7, 16)) - d((7, 14))) / 2.0);
        assert_eq!(m.gradient((7, 15)), want);
        // M = 42 right of and above it, 44 left of and below it: D = (+1, −1), up-right.
        assert_eq!(m.forward((7, 15)), Vec2::new(1.0, -1.0));
        // Cell (7, 14): the wall row 13 is above, so gy = 0 although the cell below differs.
        assert_eq!(m.gradient((7, 14)).y, 0.0);
        // Cell (1, 5): x − 1 is the border, so gx is one-sided: M(2, 5) − M(1, 5).
        assert_eq!(m.gradient((1, 5)).x, d((2, 5)) - d((1, 5)));
        // Cell (3, 18): the border is below, so gy = M(3, 18) − M(3, 17).
        assert_eq!(m.gradient((3, 18)).y, d((3, 18)) - d((3, 17)));
        assert_eq!(m.gradient((0, 0)), Vec2::ZERO);
        assert_eq!(m.forward_at(Vec2::new(7.2, 15.9)), m.forward((7, 15)));
    }

    #[test]
    fn unreached_cells_hold_400() {
        // A goal walled into a 3 × 3 block of obstacle cells: nothing else is reached.
        let block = crate::game::Wall {
            center: Vec2::new(16.5, 3.5),
            half: Vec2::new(1.5, 1.5),
        };
        let m = DistanceMap::solve(&Grid::from_walls(&[block], journal_maze::GOAL_CENTER));
        assert_eq!(m.distance((16, 3)), 0);
        assert_eq!(m.distance((15, 3)), OBSTACLE);
        assert_eq!(m.distance((10, 10)), UNREACHED);
        // Unreached cells are values like any other in the gradient.
        assert_eq!(m.gradient((10, 10)), Vec2::ZERO);
    }
}
