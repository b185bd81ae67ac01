//! Outlier rejection on the S-maze (docs/original.md C3.8): over the main and transfer regions of a
//! [`MazeLayout`], the state machine that picks the active region from the object's cell, which
//! region holds "most robots", and the re-gather mode.
//!
//! Masks are over cells (floor x, floor y) with the code's inclusive index ranges 0..=20; the
//! main corridors overlap the transfer columns. Every OR preset ran the bugs below, and the
//! configuration has no switch for them, so they are reproduced and documented where they act:
//! * a stale region index when no region of the new kind holds the object
//!   ([`RegionTracker::update_region`]);
//! * the count-against-index comparison for one neighbour ([`RegionTracker::update_most`]);
//! * the undefined re-gather corner ([`RegatherStep::Undefined`]);
//! * the `robotCornerCount` latch that lets re-gather end on the count only once per trial
//!   ([`RegatherState::update`]).

use super::config::{ControllerConfig, Regather};
use super::hysteresis::{euclidean, nearest_corner, CornerStep, Region};
use super::layout::MazeLayout;
use super::regather_limit::EpisodeLimit;
use super::stats::cell_of;
use crate::Vec2;

/// `findAdjRegion` (C3.8): M0 → {T0}, M1 → {T0, T1}, M2 → {T1}, T0 → {M0, M1},
/// T1 → {M1, M2}; none for a stale index.
pub fn adjacent(region: Region) -> &'static [Region] {
    use Region::{Main, Transfer};
    match region {
        Main(0) => &[Transfer(0)],
        Main(1) => &[Transfer(0), Transfer(1)],
        Main(2) => &[Transfer(1)],
        Transfer(0) => &[Main(0), Main(1)],
        Transfer(1) => &[Main(1), Main(2)],
        _ => &[],
    }
}

fn index(region: Region) -> u8 {
    match region {
        Region::Main(k) | Region::Transfer(k) => k,
    }
}

/// The active region (`regionMain`, `regionNum`) and the region with most robots
/// (`robotMain`, `mostRobotRegion`). Both start at main 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RegionTracker {
    layout: MazeLayout,
    region: Region,
    most: Region,
}

impl Default for RegionTracker {
    fn default() -> Self {
        Self::new(MazeLayout::JOURNAL)
    }
}

impl RegionTracker {
    /// A tracker over `layout`'s regions, starting at main 0.
    pub fn new(layout: MazeLayout) -> Self {
        Self {
            layout,
            region: Region::Main(0),
            most: Region::Main(0),
        }
    }

    /// The active region: only robots in its mask enter the statistics (C3.3).
    pub fn region(&self) -> Region {
        self.region
    }

    /// The region holding most robots, as last computed.
    pub fn most_robots(&self) -> Region {
        self.most
    }

    /// One tick of the state machine for the object COM `object`: while the active region
    /// holds the object's cell nothing changes; otherwise the kind toggles main ↔ transfer
    /// and the index becomes that of the region of the new kind holding the object.
    ///
    /// Bug kept (C3.8, C5.3): if no region of the new kind holds the object, the index stays
    /// stale, e.g. main 2 → transfer 2, a region that does not exist; here its mask is empty,
    /// so the next tick toggles back (the JavaScript indexed an undefined array). On the S
    /// maze the object cannot reach such a cell, since every free cell is in a main region
    /// and each main corridor is left only through a transfer column.
    pub fn update_region(&mut self, object: Vec2) -> Region {
        let cell = cell_of(object);
        if !self.layout.contains(self.region, cell) {
            let to_main = matches!(self.region, Region::Transfer(_));
            let k = self.layout.containing(to_main, cell).map_or(index(self.region), index);
            self.region = if to_main { Region::Main(k) } else { Region::Transfer(k) };
        }
        self.region
    }

    /// Which of the active region and its neighbours holds most of `positions` (all robots).
    ///
    /// * Two neighbours: the strict maximum of the three counts; on a tie the previous value
    ///   stays (it may be a region not adjacent any more).
    /// * One neighbour, bug kept (C3.8): the code compares the active region's count with the
    ///   neighbour's *index* (`regionRobotCount > adj1`), so the active region wins unless it
    ///   holds no robot (M0 vs T0) or at most one (M2 vs T1).
    pub fn update_most(&mut self, positions: &[Vec2]) -> Region {
        let count_in = |r| self.layout.count_in(r, positions);
        let own = count_in(self.region);
        match *adjacent(self.region) {
            [adj] => {
                self.most = if own > index(adj) as usize { self.region } else { adj };
            }
            [a, b] => {
                let (ca, cb) = (count_in(a), count_in(b));
                if own > ca && own > cb {
                    self.most = self.region;
                } else if ca > own && ca > cb {
                    self.most = a;
                } else if cb > own && cb > ca {
                    self.most = b;
                }
            }
            _ => {}
        }
        self.most
    }
}

/// What re-gather mode steers toward this tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RegatherStep {
    /// Not re-gathering: the hysteresis decides.
    Off,
    /// Goal = region mean + unit vector toward corner k of the layout (C3.8).
    Toward(usize),
    /// Object in main 1 while the two most populated main regions are not {0, 1} or {1, 2}:
    /// the code's corner is undefined and its goal NaN, which the NaN guard ends as a failed
    /// trial (bug kept, C3.8). `prestep` is the corner the goal pointed to just before it was
    /// overwritten (none in RegionsOnly), a fallback for a caller that fixes the bug.
    Undefined { prestep: Option<usize> },
}

/// Re-gather mode (`robotVar`) and the latched `robotCornerCount`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RegatherState {
    active: bool,
    corner_count: usize,
    /// Our preset's episode cap ([`ControllerConfig::regather_limit_ticks`]).
    limit: EpisodeLimit,
}

impl RegatherState {
    pub fn is_active(&self) -> bool {
        self.active
    }

    /// One tick, in the code's order:
    /// 1. trigger: fewer than `regather_fraction` of all robots (`positions.len()`) in the
    ///    active region (`n_reg < 50` at n = 100);
    /// 2. exit test: `robotCornerCount ≥ regather_exit_count`, or the stuck flag is set;
    /// 3. while active: pick the corner and recount all robots within
    ///    `regather_exit_radius` of it.
    ///
    /// Bug kept (C3.8): the count is only recomputed in step 3 and never reset, so after an
    /// episode that ended on the count every later trigger is cancelled in the same tick;
    /// re-gather runs once per trial unless ended by the stuck flag. Off without OR.
    pub fn update(
        &mut self,
        n_reg: usize,
        stuck: bool,
        object: Vec2,
        positions: &[Vec2],
        cfg: &ControllerConfig,
    ) -> RegatherStep {
        let Some(variant) = cfg.regather.filter(|_| cfg.outlier_rejection) else {
            return RegatherStep::Off;
        };
        if (n_reg as f32) < cfg.regather_fraction * positions.len() as f32 {
            if cfg.fix_regather_latch && !self.active {
                // A new episode counts afresh (the code's count survived from the last).
                self.corner_count = 0;
            }
            self.active = true;
        }
        if self.corner_count >= cfg.regather_exit_count as usize || stuck {
            self.active = false;
        }
        if let Some(limit) = cfg.regather_limit_ticks {
            self.active = self.limit.allow(self.active, limit);
        }
        if !self.active {
            return RegatherStep::Off;
        }
        let layout = &cfg.layout;
        let main = layout.containing(true, cell_of(object)).map(index);
        let counts = [0, 1, 2].map(|k| layout.count_in(Region::Main(k), positions));
        let as_coded = regather_corner(variant, main, counts);
        let corner = if cfg.fix_undefined_corner {
            as_coded.or_else(|| fixed_corner(main, counts, object, &layout.corners))
        } else {
            as_coded
        };
        match corner {
            Some(k) => {
                let near = |p: &&Vec2| euclidean(**p, layout.corners[k]) < cfg.regather_exit_radius;
                self.corner_count = positions.iter().filter(near).count();
                RegatherStep::Toward(k)
            }
            None => {
                // NaN distances count no robot.
                self.corner_count = 0;
                RegatherStep::Undefined {
                    prestep: prestep_corner(variant, object, &layout.corners),
                }
            }
        }
    }
}

/// The re-gather corner from the object's main region and the robot counts per main region
/// (C3.8): main 0 → 1, main 2 → 4, main 1 → 2 if the two most populated are {0, 1}, 3 if
/// {1, 2}, else `None` (undefined). The ranking compares main 0 with main 2 and main 1 with
/// the other: Complete strictly, BFSGradient with ≥ (ties favour {0, 1}), RegionsOnly with
/// a +2 margin for the compared region (`a + 2 > b`). The exact RegionsOnly and BFSGradient
/// expressions are not in the spec; these are its words turned into comparisons.
pub fn regather_corner(variant: Regather, object_main: Option<u8>, counts: [usize; 3]) -> Option<usize> {
    let beats = |a: usize, b: usize| match variant {
        Regather::Complete => a > b,
        Regather::BfsGradient => a >= b,
        Regather::RegionsOnly => a + 2 > b,
    };
    let [c0, c1, c2] = counts;
    match object_main? {
        0 => Some(1),
        1 if beats(c0, c2) && beats(c1, c2) => Some(2),
        1 if beats(c2, c0) && beats(c1, c0) => Some(3),
        2 => Some(4),
        _ => None,
    }
}

/// Our fix of the undefined corner ([`ControllerConfig::fix_undefined_corner`]): ties in the
/// ranking favour {0, 1} (BFSGradient's ≥, so a swarm wholly in main 1 gathers at corner 2,
/// behind an object that travels left there), and what is still undefined (main 0 and
/// main 2 both outnumber main 1) takes the pre-step corner the code had just aimed at.
pub fn fixed_corner(object_main: Option<u8>, counts: [usize; 3], object: Vec2, corners: &[Vec2]) -> Option<usize> {
    regather_corner(Regather::BfsGradient, object_main, counts)
        .or_else(|| prestep_corner(Regather::Complete, object, corners))
}

/// The pre-step of C3.8/C3.10: the corner nearest to the object, k − 1 (0 → 1) in Complete,
/// without the − 1 in BFSGradient; RegionsOnly has none.
pub fn prestep_corner(variant: Regather, object: Vec2, corners: &[Vec2]) -> Option<usize> {
    let k = nearest_corner(corners, object, euclidean)?;
    match variant {
        Regather::Complete => Some(CornerStep::Previous.apply(k)),
        Regather::BfsGradient => Some(CornerStep::Nearest.apply(k)),
        Regather::RegionsOnly => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::config::Preset;
    use Region::{Main, Transfer};

    fn v(x: f32, y: f32) -> Vec2 {
        Vec2::new(x, y)
    }

    #[test]
    fn the_object_moving_along_the_s_gives_the_coded_region_sequence() {
        let path = [
            v(7.0, 15.5),
            v(12.0, 16.0),
            v(16.5, 15.0), // in T0's column but still in main 0
            v(17.0, 12.5),
            v(17.0, 9.0),
            v(12.0, 9.5),
            v(3.0, 9.0), // in T1's column but still in main 1
            v(3.0, 5.0),
            v(8.0, 3.0),
            v(16.0, 3.0),
        ];
        let mut t = RegionTracker::default();
        let mut seq = vec![t.region()];
        for p in path {
            let r = t.update_region(p);
            if seq.last() != Some(&r) {
                seq.push(r);
            }
        }
        assert_eq!(seq, [Main(0), Transfer(0), Main(1), Transfer(1), Main(2)]);
        // Backwards: main 2 → T1 → main 1 → T0 → main 0.
        let mut back = vec![t.region()];
        for p in path.iter().rev() {
            let r = t.update_region(*p);
            if back.last() != Some(&r) {
                back.push(r);
            }
        }
        assert_eq!(back, [Main(2), Transfer(1), Main(1), Transfer(0), Main(0)]);
    }

    #[test]
    fn transfers_are_entered_and_left_at_the_coded_cells() {
        let mut t = RegionTracker::default();
        assert_eq!(t.update_region(v(16.5, 13.0)), Main(0), "row 13 is main 0");
        assert_eq!(t.update_region(v(16.5, 12.99)), Transfer(0), "row 12 leaves main 0");
        assert_eq!(t.update_region(v(15.0, 10.0)), Transfer(0), "column 15 is T0");
        assert_eq!(t.update_region(v(14.99, 10.0)), Main(1), "column 14 leaves T0");
        assert_eq!(t.update_region(v(3.0, 7.0)), Main(1), "row 7 is main 1");
        assert_eq!(t.update_region(v(3.0, 6.99)), Transfer(1), "row 6 leaves main 1");
        assert_eq!(t.update_region(v(4.99, 3.0)), Transfer(1), "column 4 is T1");
        assert_eq!(t.update_region(v(5.0, 3.0)), Main(2), "column 5 leaves T1");
        // Stale index: from main 2 to a cell of no transfer region.
        assert_eq!(t.update_region(v(10.0, 0.5)), Transfer(2));
        assert!(!MazeLayout::JOURNAL.contains(Transfer(2), (10, 0)));
        assert_eq!(t.update_region(v(10.0, 3.0)), Main(2));
    }

    #[test]
    fn masks_and_adjacency() {
        let j = MazeLayout::JOURNAL;
        assert!(
            j.contains(Main(1), (17, 9)) && j.contains(Transfer(0), (17, 9)),
            "overlap"
        );
        assert_eq!(adjacent(Main(1)), [Transfer(0), Transfer(1)]);
        assert_eq!(adjacent(Transfer(1)), [Main(1), Main(2)]);
        assert_eq!(adjacent(Transfer(2)), []);
    }

    #[test]
    fn most_robots_with_the_index_bug_and_strict_maxima() {
        let many = |p: Vec2, n: usize| vec![p; n];
        // Main 0, one neighbour: 3 robots in main 0 against 40 in T0 only — "main 0" wins,
        // because 3 > index 0 (bug kept).
        let mut t = RegionTracker::default();
        let pos = [many(v(5.0, 16.0), 3), many(v(17.0, 10.0), 40)].concat();
        assert_eq!(t.update_most(&pos), Main(0));
        assert_eq!(t.update_most(&many(v(17.0, 10.0), 40)), Transfer(0), "0 > 0 fails");
        // T0, two neighbours: strict maximum, a tie keeps the previous value.
        t.update_region(v(17.0, 12.5));
        let pos = [many(v(5.0, 16.0), 10), many(v(10.0, 9.0), 20)].concat();
        assert_eq!(t.update_most(&pos), Main(1));
        let tie = [many(v(5.0, 16.0), 10), many(v(10.0, 9.0), 10)].concat();
        assert_eq!(t.update_most(&tie), Main(1));
        // Robots in the T0 ∩ main 1 overlap count for both.
        let pos = [many(v(17.0, 9.0), 10), many(v(17.0, 16.0), 2)].concat();
        assert_eq!(t.update_most(&pos), Transfer(0));
    }

    #[test]
    fn regather_picks_the_corner_and_latches_its_count() {
        let c = ControllerConfig {
            fix_regather_latch: false,
            ..Preset::ViPfOr.config()
        };
        let mut r = RegatherState::default();
        let object = v(8.0, 16.0); // main 0 → corner 1 (19, 19)
        let far = vec![v(5.0, 16.0); 100];
        assert_eq!(
            r.update(50, false, object, &far, &c),
            RegatherStep::Off,
            "50 is not < 50"
        );
        assert_eq!(r.update(49, false, object, &far, &c), RegatherStep::Toward(1));
        assert!(r.is_active());
        // Stays on while fewer than 60 robots are within 4 m of (19, 19).
        assert_eq!(r.update(80, false, object, &far, &c), RegatherStep::Toward(1));
        let gathered = [vec![v(17.0, 18.0); 60], vec![v(5.0, 16.0); 40]].concat();
        assert_eq!(r.update(80, false, object, &gathered, &c), RegatherStep::Toward(1));
        assert_eq!(r.update(80, false, object, &far, &c), RegatherStep::Off, "count ≥ 60");
        // The latch: later triggers are cancelled in the same tick, forever.
        assert_eq!(r.update(10, false, object, &far, &c), RegatherStep::Off);
        assert!(!r.is_active());

        // Ended by the stuck flag instead, re-gather can start again.
        let mut r = RegatherState::default();
        assert_eq!(r.update(10, false, object, &far, &c), RegatherStep::Toward(1));
        assert_eq!(r.update(10, true, object, &far, &c), RegatherStep::Off);
        assert_eq!(r.update(10, false, object, &far, &c), RegatherStep::Toward(1));

        // Fixed, a later trigger starts a new episode with its count at zero.
        let fixed = Preset::ViPfOr.config();
        let mut r = RegatherState::default();
        assert_eq!(r.update(49, false, object, &gathered, &fixed), RegatherStep::Toward(1));
        assert_eq!(
            r.update(80, false, object, &far, &fixed),
            RegatherStep::Off,
            "count ≥ 60"
        );
        assert_eq!(r.update(10, false, object, &far, &fixed), RegatherStep::Toward(1));

        // Without outlier rejection there is no re-gather.
        let no_or = Preset::ViPf.config();
        assert_eq!(
            RegatherState::default().update(0, false, object, &far, &no_or),
            RegatherStep::Off
        );
    }

    #[test]
    fn regather_corner_ranking_and_the_undefined_case() {
        use Regather::*;
        assert_eq!(regather_corner(Complete, Some(0), [0, 0, 0]), Some(1));
        assert_eq!(regather_corner(Complete, Some(2), [0, 0, 0]), Some(4));
        assert_eq!(regather_corner(Complete, Some(1), [10, 30, 5]), Some(2));
        assert_eq!(regather_corner(Complete, Some(1), [5, 30, 10]), Some(3));
        assert_eq!(regather_corner(Complete, Some(1), [30, 5, 10]), None, "{{0, 2}}");
        assert_eq!(regather_corner(Complete, Some(1), [10, 30, 10]), None, "tie");
        assert_eq!(regather_corner(BfsGradient, Some(1), [10, 30, 10]), Some(2));
        assert_eq!(regather_corner(RegionsOnly, Some(1), [9, 30, 10]), Some(2));
        assert_eq!(regather_corner(Complete, None, [0, 0, 0]), None);
        // The object in main 1 with most robots in main 0 and main 2: NaN in the code.
        let c = ControllerConfig {
            fix_undefined_corner: false,
            ..Preset::ViPfOr.config()
        };
        let pos = [vec![v(5.0, 16.0); 30], vec![v(10.0, 3.0); 15], vec![v(10.0, 9.0); 5]].concat();
        let step = RegatherState::default().update(5, false, v(12.0, 9.5), &pos, &c);
        // The object (12, 9.5) is nearest to corner 2 (19, 7): the pre-step is corner 1.
        assert_eq!(step, RegatherStep::Undefined { prestep: Some(1) });
        // Fixed, that case takes the pre-step corner, and a swarm wholly in main 1 (a tie
        // of 0 and 0) gathers at corner 2.
        let fixed = Preset::ViPfOr.config();
        assert_eq!(
            RegatherState::default().update(5, false, v(12.0, 9.5), &pos, &fixed),
            RegatherStep::Toward(1)
        );
        let middle = vec![v(10.0, 9.0); 50];
        assert_eq!(
            RegatherState::default().update(5, false, v(12.0, 9.5), &middle, &fixed),
            RegatherStep::Toward(2)
        );
        assert_eq!(
            RegatherState::default().update(5, false, v(12.0, 9.5), &middle, &c),
            RegatherStep::Undefined { prestep: Some(1) }
        );
        let corners = &MazeLayout::JOURNAL.corners;
        assert_eq!(prestep_corner(RegionsOnly, v(12.0, 9.5), corners), None);
        assert_eq!(prestep_corner(BfsGradient, v(12.0, 9.5), corners), Some(2));
    }
}
