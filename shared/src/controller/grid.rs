//! The planners' 20 × 20 occupancy grid (docs/original.md C3.1), derived from a scene's walls so
//! that any maze, not only the hard-coded one of the original, can be planned on.
//!
//! Cell (i, j) covers [i, i+1) × [j, j+1); a position maps to (floor x, floor y). A cell is an
//! obstacle when its centre lies inside a wall, where a wall thinner than a cell first grows
//! to one cell (half-extent 0.5) about its centre line: thin walls (the S-maze's bars are
//! 0.4 thick) must still block the one row of cells they cross instead of slipping between
//! two cell centres. On the journal maze, whose walls are all at least a cell thick, this is
//! the plain centre rule and gives exactly the original's hard-coded obstacle cells.

use crate::game::{Scene, Wall};
use crate::Vec2;

/// Cells per side; the field is 20 × 20 world units of 1 × 1 cells.
pub const SIZE: usize = 20;

/// A cell index (i, j) = (column, row), both in `0..SIZE`.
pub type Cell = (usize, usize);

/// Which cells are blocked, and the goal cell the planners start from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Grid {
    /// `obstacle[i][j]`, column-major like the original's `map[x][y]`.
    obstacle: [[bool; SIZE]; SIZE],
    goal: Cell,
}

impl Grid {
    /// The grid of `walls` with the goal in the cell of `goal`. The goal cell is always free
    /// (the original wrote the goal after the obstacles). Panics if `goal` is off the field.
    pub fn from_walls(walls: &[Wall], goal: Vec2) -> Self {
        let goal = cell_of(goal).expect("the goal lies on the 20 × 20 field");
        let mut obstacle = [[false; SIZE]; SIZE];
        for (i, column) in obstacle.iter_mut().enumerate() {
            for (j, blocked) in column.iter_mut().enumerate() {
                let centre = Vec2::new(i as f32 + 0.5, j as f32 + 0.5);
                *blocked = (i, j) != goal && walls.iter().any(|w| covers(w, centre));
            }
        }
        Self { obstacle, goal }
    }

    /// The grid of a scene's walls, planning toward the centre of its first goal; `None` if
    /// the scene has no goal.
    pub fn for_scene(scene: &Scene) -> Option<Self> {
        scene.goals.first().map(|g| Self::from_walls(&scene.walls, g.position))
    }

    pub fn goal(&self) -> Cell {
        self.goal
    }

    pub fn is_obstacle(&self, (i, j): Cell) -> bool {
        self.obstacle[i][j]
    }

    /// The grid as 20 strings, row j = 0 (top) first: `#` obstacle, `G` goal, `.` free.
    pub fn rows(&self) -> Vec<String> {
        (0..SIZE)
            .map(|j| {
                (0..SIZE)
                    .map(|i| match (i, j) {
                        c if c == self.goal => 'G',
                        c if self.is_obstacle(c) => '#',
                        _ => '.',
                    })
                    .collect()
            })
            .collect()
    }
}

/// The cell containing `p`, or `None` off the field (the original indexed past its arrays).
pub fn cell_of(p: Vec2) -> Option<Cell> {
    let in_field = |v: f32| (0.0..SIZE as f32).contains(&v);
    (in_field(p.x) && in_field(p.y)).then(|| (libm::floorf(p.x) as usize, libm::floorf(p.y) as usize))
}

/// Whether the wall, grown to at least one cell thick, covers `p`. Half-open so that a grown
/// thin wall covers exactly one cell centre across its thickness.
fn covers(wall: &Wall, p: Vec2) -> bool {
    let half = wall.half.max(Vec2::splat(0.5));
    let lo = wall.center - half;
    let hi = wall.center + half;
    lo.x <= p.x && p.x < hi.x && lo.y <= p.y && p.y < hi.y
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::world;
    use crate::games::{journal_maze, maze};

    /// The obstacle cells of docs/original.md C3.1: the border, row 13 for i = 0..14, row 6 for i =
    /// 5..19.
    fn spec_obstacle(i: usize, j: usize) -> bool {
        i == 0 || i == 19 || j == 0 || j == 19 || (j == 13 && i <= 14) || (j == 6 && i >= 5)
    }

    #[test]
    fn journal_maze_gives_the_original_obstacle_cells_and_goal() {
        let grid = Grid::from_walls(&journal_maze::walls(), journal_maze::GOAL_CENTER);
        assert_eq!(grid.goal(), (16, 3));
        for i in 0..SIZE {
            for j in 0..SIZE {
                assert_eq!(grid.is_obstacle((i, j)), spec_obstacle(i, j), "cell ({i}, {j})");
            }
        }
        let scene = world::scene(journal_maze::DEFAULT_NOISE);
        assert_eq!(Grid::for_scene(&scene), Some(grid));
    }

    #[test]
    fn s_maze_thin_walls_block_one_row_each() {
        // Bars at y = 6.66 and 13.33 (0.4 thick), frame 0.4 thick: the same cells as the
        // journal maze; the goal circle's centre (17, 3.35) is cell (17, 3).
        let grid = Grid::from_walls(&maze::s_maze(), maze::maze_goal().position);
        assert_eq!(grid.goal(), (17, 3));
        for i in 0..SIZE {
            for j in 0..SIZE {
                assert_eq!(grid.is_obstacle((i, j)), spec_obstacle(i, j), "cell ({i}, {j})");
            }
        }
    }

    #[test]
    fn positions_map_to_floor_cells() {
        assert_eq!(cell_of(Vec2::new(7.0, 15.5)), Some((7, 15)));
        assert_eq!(cell_of(Vec2::new(19.99, 0.0)), Some((19, 0)));
        assert_eq!(cell_of(Vec2::new(20.0, 3.0)), None);
        assert_eq!(cell_of(Vec2::new(-0.01, 3.0)), None);
    }

    #[test]
    fn goal_cell_stays_free_inside_a_wall() {
        let wall = Wall {
            center: Vec2::new(10.0, 10.0),
            half: Vec2::new(3.0, 3.0),
        };
        let grid = Grid::from_walls(&[wall], Vec2::new(10.5, 10.5));
        assert!(!grid.is_obstacle((10, 10)));
        assert!(grid.is_obstacle((9, 10)));
        assert_eq!(grid.rows()[10].chars().nth(10), Some('G'));
    }
}
