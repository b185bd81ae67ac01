//! The automatic controller's per-tick decision (docs/original.md C3), composed
//! from the other controller modules as a pure state machine: it reads an [`Observation`] of
//! the swarm and the object and returns a [`Decision`], the control force u before any
//! engine scaling plus what the "watch the AI" overlay draws. It never touches a simulation.
//!
//! One tick, in this order (C3.3–C3.9; the modules' docs give each step's details):
//! 1. with outlier rejection (C3.8): the region tracker follows the object's cell, then the
//!    region holding most robots is recounted over all robots;
//! 2. the statistics of the counted robots (C3.3): all robots without OR, else those in the
//!    active region; none counted is the original's 0/0 = NaN, which ends the trial here
//!    (the NaN guard, C2.7): a [`Decision`] with u = 0 and `failed` set;
//! 3. the stuck window (C3.9): a verdict forces the mode on the hysteresis switch;
//! 4. the band of C3.4 for n_reg robots, with the stuck override (σ²min → 0.1 while stuck,
//!    near the object and not re-gathering; "re-gathering" is the previous tick's state,
//!    as the code tests `robotVar` before its re-gather block runs);
//! 5. the hysteresis switch (C3.4);
//! 6. re-gather (C3.8), which overrides the switch's mode while active; its undefined corner
//!    is the NaN outcome again;
//! 7. the goal: variance mode x̄ + unit(C[k] − x̄) with the corner of C3.5; push mode the
//!    latched potential field, or the per-tick push point without PF (C3.6), from the
//!    planner's forward direction D(b) at the object's cell;
//! 8. the PD law u = Kp·(goal − x̄) − Kd·v̄ (C3.7).

use crate::game::Scene;
use crate::Vec2;

use super::bfs::DistanceMap;
use super::config::{ControllerConfig, CornerRule, Planner};
use super::grid::Grid;
use super::hysteresis::{euclidean, nearest_corner, region_table_corner, Band, CornerStep, Hysteresis, Mode, Region};
use super::pd::{goal_along, pd_control};
use super::potential_field::{attractive_point, push_goal, repulsion_active, PfLatch};
use super::regions::{RegatherState, RegatherStep, RegionTracker};
use super::stats::{swarm_stats, SwarmStats};
use super::stuck::{override_band, stuck_corner, StuckWindow};
use super::value_iteration::ValueIteration;

/// What the controller sees on one tick: the simulation's tick counter (60 Hz), every
/// robot's position and velocity (same length and order: index order matters to the
/// as-coded statistics, C3.3) and the object's centre of mass.
#[derive(Clone, Copy, Debug)]
pub struct Observation<'a> {
    pub tick: u32,
    pub positions: &'a [Vec2],
    pub velocities: &'a [Vec2],
    pub object: Vec2,
}

/// A solved planner (C3.2): the value-iteration policy or the BFS distance map.
#[derive(Clone, Debug, PartialEq)]
pub enum SolvedPlanner {
    ValueIteration(Box<ValueIteration>),
    Bfs(Box<DistanceMap>),
}

impl SolvedPlanner {
    /// Solves the planner `kind` on `grid`.
    pub fn solve(kind: Planner, grid: &Grid) -> Self {
        match kind {
            Planner::ValueIteration => Self::ValueIteration(Box::new(ValueIteration::solve(grid))),
            Planner::BfsGradient => Self::Bfs(Box::new(DistanceMap::solve(grid))),
        }
    }

    /// The configuration's planner on the grid of `scene` (C3.1); `None` if the scene has
    /// no goal.
    pub fn for_scene(scene: &Scene, cfg: &ControllerConfig) -> Option<Self> {
        Grid::for_scene(scene).map(|g| Self::solve(cfg.planner, &g))
    }

    /// D(b) for an object at `p` (its cell, unnormalised); zero off the field.
    pub fn forward_at(&self, p: Vec2) -> Vec2 {
        match self {
            Self::ValueIteration(vi) => vi.forward_at(p),
            Self::Bfs(bfs) => bfs.forward_at(p),
        }
    }
}

/// What steered the swarm this tick, for the overlay.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DecisionMode {
    /// Mean control toward the push goal (C3.6).
    Push,
    /// Variance mode toward a corner (C3.5), not stuck.
    Variance,
    /// Re-gather toward a corner (C3.8).
    Regather,
    /// Variance mode while the stuck flag is set: the stuck corner (C3.5, C3.9).
    Stuck,
    /// The NaN outcome (C2.7, C3.8): no robot counted or an undefined re-gather corner.
    Failed,
}

/// One tick's decision. Every field but `u`, `mode` and `failed` is for drawing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decision {
    /// The control force of C3.7, the same for every robot, before any engine scaling.
    pub u: Vec2,
    pub mode: DecisionMode,
    /// The NaN guard fired (C2.7): u is zero and the trial is a failure.
    pub failed: bool,
    /// The PD goal: the mean plus a unit vector, except RegionsOnly's close-in push point.
    pub goal: Vec2,
    /// The corner steered toward (variance, stuck and re-gather modes).
    pub corner: Option<usize>,
    /// The active OR region (C3.8); `None` without outlier rejection.
    pub region: Option<Region>,
    /// The region holding most robots; `None` without outlier rejection.
    pub most_robots: Option<Region>,
    /// Robots counted (n_reg), their mean, σx², σy² (zero when `failed`).
    pub count: usize,
    pub mean: Vec2,
    pub var_x: f32,
    pub var_y: f32,
    /// The band the switch used this tick, stuck override included.
    pub band: Band,
    /// The stuck flag `timer_var` (C3.9).
    pub stuck: bool,
    /// The planner's D(b) at the object.
    pub forward: Vec2,
    /// The potential field's attractive point and whether repulsion is active (C3.6);
    /// `None` / false outside push mode or without PF.
    pub attractive: Option<Vec2>,
    pub repulsion: bool,
}

/// The controller's state across ticks (C3): the switch, the PF latch, the region tracker,
/// re-gather, the stuck window and the last region-table corner.
#[derive(Clone, Debug)]
pub struct HybridController {
    config: ControllerConfig,
    planner: SolvedPlanner,
    hysteresis: Hysteresis,
    latch: PfLatch,
    tracker: RegionTracker,
    regather: RegatherState,
    window: StuckWindow,
    /// The last corner the region table gave: the code keeps its corner for pairs the
    /// table does not list.
    table_corner: Option<usize>,
}

impl HybridController {
    /// A controller with the configuration's planner solved on `grid`, in push mode.
    pub fn new(config: ControllerConfig, grid: &Grid) -> Self {
        let planner = SolvedPlanner::solve(config.planner, grid);
        Self::with_planner(config, planner)
    }

    /// A controller on an already solved planner (solving is the costly part).
    pub fn with_planner(config: ControllerConfig, planner: SolvedPlanner) -> Self {
        Self {
            tracker: RegionTracker::new(config.layout),
            config,
            planner,
            hysteresis: Hysteresis::default(),
            latch: PfLatch::default(),
            regather: RegatherState::default(),
            window: StuckWindow::default(),
            table_corner: None,
        }
    }

    pub fn config(&self) -> &ControllerConfig {
        &self.config
    }

    pub fn planner(&self) -> &SolvedPlanner {
        &self.planner
    }

    /// One tick of C3 in the order of the module doc.
    pub fn step(&mut self, obs: &Observation) -> Decision {
        let cfg = self.config.clone();
        let object = obs.object;
        let forward = self.planner.forward_at(object);

        // 1–2. Regions and statistics (C3.3, C3.8).
        let (region, most) = if cfg.outlier_rejection {
            let r = self.tracker.update_region(object);
            let m = self.tracker.update_most(obs.positions);
            (Some(r), Some(m))
        } else {
            (None, None)
        };
        let layout = cfg.layout;
        let filter = region.map(|r| move |cell: (i32, i32)| layout.contains(r, cell));
        let stats = swarm_stats(
            obs.positions,
            obs.velocities,
            filter.as_ref().map(|f| f as &dyn Fn((i32, i32)) -> bool),
            cfg.index_loop,
        );
        let failed = |band: Band, stuck: bool| Decision {
            u: Vec2::ZERO,
            mode: DecisionMode::Failed,
            failed: true,
            goal: Vec2::ZERO,
            corner: None,
            region,
            most_robots: most,
            count: 0,
            mean: Vec2::ZERO,
            var_x: 0.0,
            var_y: 0.0,
            band,
            stuck,
            forward,
            attractive: None,
            repulsion: false,
        };
        // Our preset: an empty region steers on every robot instead of failing; re-gather
        // still sees the region's count of zero.
        let (stats, fell_back) = match stats {
            None if cfg.empty_region_fallback => {
                (swarm_stats(obs.positions, obs.velocities, None, cfg.index_loop), true)
            }
            s => (s, false),
        };
        let Some(SwarmStats {
            count,
            moments,
            mean_velocity,
        }) = stats
        else {
            let band = cfg.thresholds.band(0, cfg.robot_radius, cfg.noise_w);
            return failed(band, self.window.is_stuck());
        };
        let mean = moments.mean;
        if !(mean.x.is_finite() && mean.y.is_finite()) {
            let band = cfg.thresholds.band(count, cfg.robot_radius, cfg.noise_w);
            return failed(band, self.window.is_stuck());
        }

        // 3. Stuck window (C3.9): a verdict forces the mode before the switch.
        if let Some(verdict) = self.window.update(obs.tick, mean, &cfg) {
            verdict.apply(&mut self.hysteresis);
        }
        let stuck = self.window.is_stuck();

        // 4–5. Band with the stuck override, then the switch (C3.4).
        let band = cfg.thresholds.band(count, cfg.robot_radius, cfg.noise_w);
        let band = override_band(band, stuck, object, mean, self.regather.is_active(), &cfg);
        let mode = self.hysteresis.update(moments.var_x, moments.var_y, band);

        // 6. Re-gather (C3.8) overrides the switch while active.
        let n_reg = if fell_back { 0 } else { count };
        let regather = self.regather.update(n_reg, stuck, object, obs.positions, &cfg);

        // 7. Goal (C3.5, C3.6, C3.8).
        let mut attractive = None;
        let mut repulsion = false;
        let (decision_mode, goal, corner) = match regather {
            RegatherStep::Undefined { .. } => {
                let mut d = failed(band, stuck);
                (d.count, d.mean, d.var_x, d.var_y) = (count, mean, moments.var_x, moments.var_y);
                return d;
            }
            RegatherStep::Toward(k) => (
                DecisionMode::Regather,
                goal_along(mean, layout.corners[k] - mean),
                Some(k),
            ),
            RegatherStep::Off => match mode {
                Mode::Variance => {
                    let k = self.variance_corner(object, region, most, stuck);
                    let m = if stuck {
                        DecisionMode::Stuck
                    } else {
                        DecisionMode::Variance
                    };
                    (m, goal_along(mean, layout.corners[k] - mean), Some(k))
                }
                Mode::Push => {
                    if cfg.potential_field {
                        attractive = Some(attractive_point(object, forward, &cfg));
                        repulsion = repulsion_active(object, mean, forward, &cfg);
                    }
                    let goal = push_goal(&mut self.latch, obs.tick, object, mean, forward, &cfg);
                    (DecisionMode::Push, goal, None)
                }
            },
        };

        // 8. PD law (C3.7).
        let u = pd_control(mean, mean_velocity, goal, cfg.gains);
        if !(u.x.is_finite() && u.y.is_finite()) {
            let mut d = failed(band, stuck);
            (d.count, d.mean, d.var_x, d.var_y) = (count, mean, moments.var_x, moments.var_y);
            return d;
        }
        Decision {
            u,
            mode: decision_mode,
            failed: false,
            goal,
            corner,
            region,
            most_robots: most,
            count,
            mean,
            var_x: moments.var_x,
            var_y: moments.var_y,
            band,
            stuck,
            forward,
            attractive,
            repulsion,
        }
    }

    /// The variance-mode corner (C3.5): the stuck corner while stuck; otherwise the region
    /// table with OR (keeping the last corner for pairs it does not list, the nearest-corner
    /// rule before any) or the nearest corner to the object, 0 → 1.
    fn variance_corner(&mut self, object: Vec2, region: Option<Region>, most: Option<Region>, stuck: bool) -> usize {
        let cfg = &self.config;
        if stuck {
            return stuck_corner(object, cfg);
        }
        let nearest = || {
            let k = nearest_corner(&cfg.layout.corners, object, euclidean).expect("the corner list is not empty");
            CornerStep::Nearest.apply(k)
        };
        match (cfg.corner_rule, region, most) {
            (CornerRule::RegionTable, Some(r), Some(m)) => {
                if let Some(k) = region_table_corner(r, m) {
                    self.table_corner = Some(k);
                }
                self.table_corner.unwrap_or_else(nearest)
            }
            _ => nearest(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::config::Preset;
    use crate::controller::world;
    use crate::games::journal_maze;

    fn grid() -> Grid {
        Grid::for_scene(&world::scene(journal_maze::DEFAULT_NOISE)).expect("the maze has a goal")
    }

    fn controller(preset: Preset) -> HybridController {
        HybridController::new(preset.config(), &grid())
    }

    fn finite(v: Vec2) -> bool {
        v.x.is_finite() && v.y.is_finite()
    }

    /// A 10 × 10 block of robots spaced `sx` × `sy` with its least-x, least-y robot at `origin`.
    fn block(origin: Vec2, sx: f32, sy: f32) -> Vec<Vec2> {
        (0..100)
            .map(|i| origin + Vec2::new((i % 10) as f32 * sx, (i / 10) as f32 * sy))
            .collect()
    }

    fn step(c: &mut HybridController, tick: u32, positions: &[Vec2]) -> Decision {
        let velocities = vec![Vec2::ZERO; positions.len()];
        c.step(&Observation {
            tick,
            positions,
            velocities: &velocities,
            object: journal_maze::HEXAGON_START,
        })
    }

    #[test]
    fn the_start_pushes_along_plus_x() {
        let mut c = controller(Preset::ViPfOr);
        let start = journal_maze::start_positions(100);
        let d = step(&mut c, 0, &start);
        assert!(!d.failed && finite(d.u), "{d:?}");
        assert_eq!(d.count, 100);
        assert_eq!(d.region, Some(Region::Main(0)));
        // Start variances 1.96 / 0.29 lie below σ²max = 13.5 (C3.4), and the switch starts
        // in push mode: push.
        assert!((d.var_x - 1.96).abs() < 0.01 && (d.var_y - 0.29).abs() < 0.01, "{d:?}");
        assert!((d.band.max - 13.5).abs() < 1e-4 && (d.band.min - 7.5).abs() < 1e-4);
        assert_eq!(d.mode, DecisionMode::Push);
        // The policy at (7, 15) is 6 = +x.
        assert_eq!(d.forward, Vec2::X);
        assert!(d.u.x > 0.0, "{d:?}");
        // Mean ≈ (3.75, 17.6), 3.9 m from the object: outside ρ0, no repulsion.
        assert!(!d.repulsion);
        assert!((d.attractive.unwrap() - Vec2::new(6.2, 15.5)).length() < 1e-5);
        assert!(
            ((d.goal - d.mean).length() - 1.0).abs() < 1e-5,
            "goal = mean + unit vector"
        );
    }

    #[test]
    fn a_swarm_gathered_behind_the_object_pushes_plus_x() {
        let mut c = controller(Preset::ViPfOr);
        // Tight block centred on (5.2, 15.5), 1.8 m left of the object.
        let swarm = block(Vec2::new(4.75, 15.05), 0.1, 0.1);
        let d = step(&mut c, 0, &swarm);
        assert_eq!(d.mode, DecisionMode::Push, "{d:?}");
        assert!(!d.repulsion, "inside the cone behind the object");
        assert!(d.u.x > 9.9 && d.u.y.abs() < 1e-3, "{d:?}");
    }

    #[test]
    fn a_spread_swarm_goes_to_variance_mode() {
        let mut c = controller(Preset::ViPfOr);
        // Across the whole bottom corridor: σx² ≈ 27 > 13.5.
        let swarm = block(Vec2::new(1.5, 13.5), 1.9, 0.6);
        let d = step(&mut c, 0, &swarm);
        assert!(d.var_x > d.band.max, "{d:?}");
        assert_eq!(d.mode, DecisionMode::Variance);
        // Object in main 0: the region table's corner 0 (C3.5).
        assert_eq!(d.corner, Some(0));
        let to_corner = (crate::controller::layout::MazeLayout::JOURNAL.corners[0] - d.mean).normalize();
        assert!((d.goal - d.mean - to_corner).length() < 1e-5);
    }

    #[test]
    fn an_empty_region_is_the_nan_outcome() {
        let mut c = controller(Preset::ViPfOr);
        // Every robot in the top corridor (main 2), the object in main 0.
        let swarm = block(Vec2::new(6.0, 2.0), 0.3, 0.3);
        let d = step(&mut c, 0, &swarm);
        assert!(d.failed && d.mode == DecisionMode::Failed && d.count == 0, "{d:?}");
        assert_eq!(d.u, Vec2::ZERO);
    }

    #[test]
    fn ours_steers_an_empty_region_on_every_robot_and_regathers() {
        let mut c = controller(Preset::Ours);
        // The swarm of the empty-region test: not a failure, every robot counts, and the
        // region's count of zero starts re-gather toward corner 1 (object in main 0).
        let swarm = block(Vec2::new(6.0, 2.0), 0.3, 0.3);
        let d = step(&mut c, 0, &swarm);
        assert!(!d.failed && d.count == 100 && finite(d.u), "{d:?}");
        assert_eq!((d.mode, d.corner), (DecisionMode::Regather, Some(1)), "{d:?}");
    }

    #[test]
    fn without_outlier_rejection_every_robot_counts() {
        // The swarm of the empty-region test, under VI (OR off): no regions, no failure.
        let mut c = controller(Preset::Vi);
        let swarm = block(Vec2::new(6.0, 2.0), 0.3, 0.3);
        let d = step(&mut c, 0, &swarm);
        assert!(!d.failed && d.count == 100 && d.region.is_none(), "{d:?}");
        assert!(finite(d.u));
    }

    #[test]
    fn a_minority_in_the_active_region_triggers_regather() {
        let mut c = controller(Preset::ViPfOr);
        // 40 robots in main 0 (n_reg = 40 < 50), 60 in main 2: re-gather, object in main 0
        // → corner 1 (C3.8).
        let mut swarm = block(Vec2::new(2.0, 16.0), 0.3, 0.3);
        for p in swarm.iter_mut().skip(40) {
            p.y -= 13.0;
        }
        let d = step(&mut c, 0, &swarm);
        assert_eq!(d.count, 40);
        assert_eq!((d.mode, d.corner), (DecisionMode::Regather, Some(1)), "{d:?}");
        assert!(((d.goal - d.mean).length() - 1.0).abs() < 1e-5 && finite(d.u));
    }

    #[test]
    fn a_still_swarm_gets_stuck_after_the_window() {
        let mut c = controller(Preset::ViPfOr);
        // Still, within 4 m of the object, σ² ≈ 0.74 inside the band: push until the window.
        let swarm = block(Vec2::new(3.1, 15.0), 0.3, 0.3);
        let window = c.config().stuck_window_ticks;
        for tick in 0..window {
            let d = step(&mut c, tick, &swarm);
            assert_eq!(d.mode, DecisionMode::Push, "tick {tick}: {d:?}");
            assert!(!d.stuck);
        }
        let d = step(&mut c, window, &swarm);
        assert!(d.stuck, "{d:?}");
        assert_eq!(d.mode, DecisionMode::Stuck);
        // σ²min dropped to 0.1 (C3.4), the corner nearest the object (3) stepped back (2).
        assert!((d.band.min - 0.1).abs() < 1e-6);
        assert_eq!(d.corner, Some(2));
        assert!(finite(d.u) && !d.failed);
        // Variance mode persists on the next tick.
        assert_eq!(step(&mut c, window + 1, &swarm).mode, DecisionMode::Stuck);
    }

    #[test]
    fn every_preset_gives_a_finite_start_decision() {
        let start = journal_maze::start_positions(100);
        for preset in Preset::ALL {
            let mut c = controller(preset);
            let d = step(&mut c, 0, &start);
            assert!(!d.failed && finite(d.u), "{}: {d:?}", preset.name());
            assert_eq!(d.mode, DecisionMode::Push, "{}", preset.name());
            assert_eq!(d.region.is_some(), preset.config().outlier_rejection);
            assert_eq!(d.attractive.is_some(), preset.config().potential_field);
        }
    }
}
