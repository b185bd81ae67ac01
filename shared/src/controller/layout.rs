//! Where the S-maze's corners and regions are (docs/original.md C3.5, C3.8):
//! the journal maze's as coded, or derived from any S-maze's walls by the same rules, so the
//! controller runs on our "Varying number" maze (bars 0.4 thick at y 6.66 and 13.33, field
//! [0.4, 19.6]) as on the journal's (bars 1 thick at y 6.5 and 13.53, field [1, 19]).
//!
//! The rules, read off the journal's numbers: with the S-maze's measures ([`SMaze`]: the free
//! field [x0, x1] × [y0, y1], the upper bar's bottom `u` and the lower bar's top `l`, and the
//! openings x ≥ `xr` (bottom to middle, on the right) and x ≤ `xl` (middle to top, on the
//! left)):
//! * corners: (x0, y1), (x1, y1), (x1, u), (x0, l), (x0, y0), and the code's dummy far away;
//! * main regions, cells (floor x, floor y) inclusive up to 20: rows floor(l)..=20,
//!   ceil(u)..=floor(l) − 1, floor(y0)..=floor(upper bar's top); all from column floor(x0);
//! * transfer 0: columns floor(xr)..=20, rows ceil(u)..=20; transfer 1: columns
//!   floor(x0)..=ceil(xl) − 1, rows floor(y0)..=floor(l) − 1.
//!
//! On the journal walls these give exactly the spec's table, and its corners but for the
//! code's rounding of (1, 13.03) to (1, 13) (a test checks); the journal presets keep
//! [`MazeLayout::JOURNAL`].

use crate::game::{Scene, Wall};
use crate::s_maze::SMaze;
use crate::Vec2;

use super::hysteresis::Region;
use super::stats::cell_of;

/// An inclusive cell rectangle: (x cells, y cells).
pub type Mask = ((i32, i32), (i32, i32));

/// The corners and the region masks of one S-maze.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MazeLayout {
    /// In the code's order: k = 0 is the start corner, each next one further along the S
    /// toward the goal; k = 5 is the code's dummy (100, 100).
    pub corners: [Vec2; 6],
    /// Main 0..2: the bottom, middle and top corridors.
    pub main: [Mask; 3],
    /// Transfer 0: the right column joining bottom and middle; 1: the left one joining
    /// middle and top.
    pub transfer: [Mask; 2],
}

impl MazeLayout {
    /// The journal maze as coded (C3.5 corners, C3.8 table).
    pub const JOURNAL: Self = Self {
        corners: [
            Vec2::new(1.0, 19.0),
            Vec2::new(19.0, 19.0),
            Vec2::new(19.0, 7.0),
            Vec2::new(1.0, 13.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(100.0, 100.0),
        ],
        main: [((1, 20), (13, 20)), ((1, 20), (7, 12)), ((1, 20), (1, 6))],
        transfer: [((15, 20), (7, 20)), ((1, 4), (1, 12))],
    };

    /// The layout of a scene whose walls form an S-maze; `None` for any other scene.
    pub fn for_scene(scene: &Scene) -> Option<Self> {
        Self::for_walls(&scene.walls)
    }

    /// The layout of `scene` for a controller configured with `coded`: the coded layout
    /// itself when the scene's walls derive to it (the same masks, corners within the
    /// code's rounding: the journal maze keeps the code's (1, 13)), else the derived one.
    pub fn for_scene_as_coded(scene: &Scene, coded: &MazeLayout) -> Option<Self> {
        let derived = Self::for_scene(scene)?;
        let same_corners = derived
            .corners
            .iter()
            .zip(&coded.corners)
            .all(|(a, b)| (*a - *b).length() < 0.05);
        Some(
            if derived.main == coded.main && derived.transfer == coded.transfer && same_corners {
                *coded
            } else {
                derived
            },
        )
    }

    /// The layout of walls that form an S-maze ([`SMaze`]).
    pub fn for_walls(walls: &[Wall]) -> Option<Self> {
        let SMaze {
            x0,
            x1,
            y0,
            y1,
            upper_top,
            u,
            l,
            xl,
            xr,
        } = SMaze::of_walls(walls)?;
        let f = |v: f32| libm::floorf(v) as i32;
        let c = |v: f32| libm::ceilf(v) as i32;
        let col0 = f(x0);
        Some(Self {
            corners: [
                Vec2::new(x0, y1),
                Vec2::new(x1, y1),
                Vec2::new(x1, u),
                Vec2::new(x0, l),
                Vec2::new(x0, y0),
                Vec2::new(100.0, 100.0),
            ],
            main: [
                ((col0, 20), (f(l), 20)),
                ((col0, 20), (c(u), f(l) - 1)),
                ((col0, 20), (f(y0), f(upper_top))),
            ],
            transfer: [((f(xr), 20), (c(u), 20)), ((col0, c(xl) - 1), (f(y0), f(l) - 1))],
        })
    }

    /// The mask of a region; `None` for a stale index past the regions (see
    /// [`super::regions::RegionTracker::update_region`]).
    pub fn mask(&self, region: Region) -> Option<Mask> {
        match region {
            Region::Main(k) => self.main.get(k as usize).copied(),
            Region::Transfer(k) => self.transfer.get(k as usize).copied(),
        }
    }

    /// Whether `region`'s mask holds `cell`; a stale index holds no cell.
    pub fn contains(&self, region: Region, (i, j): (i32, i32)) -> bool {
        self.mask(region)
            .is_some_and(|((x0, x1), (y0, y1))| (x0..=x1).contains(&i) && (y0..=y1).contains(&j))
    }

    /// The first region of one kind (main or transfer) that holds `cell`.
    pub fn containing(&self, main: bool, cell: (i32, i32)) -> Option<Region> {
        let make = if main { Region::Main } else { Region::Transfer };
        let count = if main { self.main.len() } else { self.transfer.len() };
        (0..count as u8).map(make).find(|r| self.contains(*r, cell))
    }

    /// How many of `positions` lie in `region`.
    pub fn count_in(&self, region: Region, positions: &[Vec2]) -> usize {
        positions.iter().filter(|p| self.contains(region, cell_of(**p))).count()
    }

    /// A region's mask in world units, clipped to the 20 × 20 field (for drawing).
    pub fn world_rect(&self, region: Region) -> Option<(Vec2, Vec2)> {
        let ((x0, x1), (y0, y1)) = self.mask(region)?;
        let min = Vec2::new(x0 as f32, y0 as f32);
        let max = Vec2::new((x1 + 1).min(20) as f32, (y1 + 1).min(20) as f32);
        Some((min, max))
    }
}

impl Default for MazeLayout {
    fn default() -> Self {
        Self::JOURNAL
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::world;
    use crate::games::{journal_maze, maze};

    #[test]
    fn the_journal_walls_give_the_coded_table() {
        let l = MazeLayout::for_walls(&journal_maze::walls()).expect("the journal maze is an S-maze");
        let j = MazeLayout::JOURNAL;
        assert_eq!((l.main, l.transfer), (j.main, j.transfer));
        // The code rounded corner 3 to (1, 13); the lower bar's top is 13.03.
        for (k, (a, b)) in l.corners.iter().zip(j.corners).enumerate() {
            assert!((*a - b).length() < 0.034, "corner {k}: {a} vs {b}");
        }
    }

    #[test]
    fn our_maze_gets_the_same_shape_of_layout() {
        let l = MazeLayout::for_walls(&maze::s_maze()).expect("the S-maze is an S-maze");
        let near = |a: Vec2, b: Vec2| (a - b).length() < 1e-4;
        assert!(near(l.corners[0], Vec2::new(0.4, 19.6)));
        assert!(near(l.corners[2], Vec2::new(19.6, 6.86)));
        assert!(near(l.corners[3], Vec2::new(0.4, 13.13)));
        assert!(near(l.corners[4], Vec2::new(0.4, 0.4)));
        assert_eq!(l.main, [((0, 20), (13, 20)), ((0, 20), (7, 12)), ((0, 20), (0, 6))]);
        assert_eq!(l.transfer, [((15, 20), (7, 20)), ((0, 4), (0, 12))]);
    }

    #[test]
    fn a_coded_layout_is_kept_where_the_walls_give_it() {
        let journal = world::scene(journal_maze::DEFAULT_NOISE);
        let kept = MazeLayout::for_scene_as_coded(&journal, &MazeLayout::JOURNAL).unwrap();
        assert_eq!(kept, MazeLayout::JOURNAL, "corner 3 stays the code's (1, 13)");
        let ours = crate::games::varying_number::GAME
            .scene(&crate::game::ParameterValue::Integer(100), None, 1)
            .unwrap();
        let derived = MazeLayout::for_scene_as_coded(&ours, &MazeLayout::JOURNAL).unwrap();
        assert_eq!(Some(derived), MazeLayout::for_scene(&ours), "another maze gets its own");
    }

    #[test]
    fn other_walls_are_not_an_s_maze() {
        assert_eq!(MazeLayout::for_walls(&maze::outer_frame()), None);
        assert_eq!(MazeLayout::for_walls(&[]), None);
        // The bars the other way round (a Z): not the S the corners are ordered for.
        let mut z = maze::s_maze();
        for w in z.iter_mut().skip(4) {
            w.center.x = 20.0 - w.center.x;
        }
        assert_eq!(MazeLayout::for_walls(&z), None);
    }

    #[test]
    fn masks_and_world_rects() {
        let j = MazeLayout::JOURNAL;
        assert!(j.contains(Region::Main(0), (20, 20)) && !j.contains(Region::Main(0), (0, 15)));
        assert!(!j.contains(Region::Transfer(2), (10, 0)), "a stale index holds nothing");
        assert_eq!(j.containing(true, (17, 9)), Some(Region::Main(1)));
        assert_eq!(j.containing(false, (10, 9)), None);
        assert_eq!(
            j.world_rect(Region::Transfer(1)),
            Some((Vec2::new(1.0, 1.0), Vec2::new(5.0, 13.0)))
        );
    }
}
