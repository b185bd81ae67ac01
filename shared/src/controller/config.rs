//! Every switch and constant of the automatic block-pushing controller in one type, with the
//! five rows of the paper's table as named presets, and a sixth of ours.
//!
//! The rows were five hand-edited copies of one page, not one controller with flags
//! (docs/original.md C0.3, C3.10): besides planner, PF and OR they differ in noise W, robot
//! damping, hexagon material and threshold constants. Each preset sets what its file really ran
//! (C3.10, C5.1), so a row is reproduced by its preset, not by toggling features on another one.
//! Wall-clock timers of the original are ticks at 60 Hz here (C5.2.4).

use crate::game::Shape;
use crate::time::TICK_HZ;
use crate::Vec2;

use super::hysteresis::{CornerStep, ThresholdRule};
use super::layout::MazeLayout;
use super::lookahead::LookaheadConfig;
use super::pd::PdGains;
use super::stats::IndexLoop;

/// What gives the object's desired direction D(b).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Planner {
    /// The MDP's value-iteration policy (C3.2).
    ValueIteration,
    /// The negated finite-difference gradient of the BFS distance map (C3.2, BFSGradient).
    BfsGradient,
}

/// Which corner variance mode packs the swarm against when not stuck (C3.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CornerRule {
    /// The corner nearest to the object, 0 → 1 (BaseOnly, FlowAroundOnly).
    NearestToObject,
    /// `findRegionBasedVar`'s table on the object's and the robots' regions (OR variants).
    RegionTable,
}

/// The per-file differences of the re-gather mode (C3.8, C3.10).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Regather {
    /// `69113b9`: pre-step toward corner k − 1, strict comparisons.
    Complete,
    /// RegionsOnly: no pre-step, ties in the per-region counts broken with +2 margins.
    RegionsOnly,
    /// BFSGradient: pre-step without the − 1, ≥ comparisons when ranking regions.
    BfsGradient,
}

/// The object shapes of the sweeps (C2.4), sizes as in the data version.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ObjectShape {
    /// Circumradius 1.5, pointy left and right: every table row.
    Hexagon,
    /// 2.6 × 2.6.
    Square,
    /// 1.6 × 3.0.
    ShortRect,
    /// 1.6 × 4.4.
    LongRect,
    /// Radius 1.5.
    Circle,
    /// The first data set's triangle: circumradius 1.8, a vertex pointing −x.
    Triangle,
}

impl ObjectShape {
    /// URL and command-line names, in the order of the spec's table (C2.4).
    pub const NAMES: &'static [&'static str] = &["hexagon", "square", "short-rect", "long-rect", "circle", "triangle"];
    pub const ALL: [Self; 6] = [
        Self::Hexagon,
        Self::Square,
        Self::ShortRect,
        Self::LongRect,
        Self::Circle,
        Self::Triangle,
    ];

    pub fn from_name(name: &str) -> Option<Self> {
        Self::NAMES.iter().position(|n| *n == name).map(|i| Self::ALL[i])
    }

    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    /// Density and friction the shape sweep gave this shape (C2.4): 8 / 0.3 for the boxes
    /// and the circle, the hexagon's 6 / 0.8 for the triangle; `None` for the hexagon, which
    /// keeps its preset's.
    pub fn sweep_material(self) -> Option<(f32, f32)> {
        match self {
            Self::Hexagon => None,
            Self::Triangle => Some((6.0, 0.8)),
            Self::Square | Self::ShortRect | Self::LongRect | Self::Circle => Some((8.0, 0.3)),
        }
    }

    /// The collision shape, centred on the object's centre of mass.
    pub fn shape(self) -> Shape {
        let rect = |x, y| Shape::Rect { half: Vec2::new(x, y) };
        match self {
            Self::Hexagon => Shape::regular_polygon(6, 1.5),
            Self::Square => rect(1.3, 1.3),
            Self::ShortRect => rect(0.8, 1.5),
            Self::LongRect => rect(0.8, 2.2),
            Self::Circle => Shape::Circle { radius: 1.5 },
            Self::Triangle => {
                let h = 1.8 * libm::sqrtf(3.0) / 2.0;
                Shape::Polygon {
                    vertices: vec![Vec2::new(0.9, h), Vec2::new(-1.8, 0.0), Vec2::new(0.9, -h)],
                }
            }
        }
    }
}

/// The whole controller and the world it ran in.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerConfig {
    // Feature switches.
    pub planner: Planner,
    /// The potential field of C3.6; off, the push goal is RegionsOnly's (C3.6, last bullet).
    pub potential_field: bool,
    /// Outlier rejection: region statistics, the region state machine, re-gather (C3.8).
    pub outlier_rejection: bool,
    pub corner_rule: CornerRule,
    /// The corner step when stuck (C3.5).
    pub stuck_corner: CornerStep,
    /// The re-gather variant; `None` without outlier rejection.
    pub regather: Option<Regather>,
    /// Ends a trial as failed when the statistics are NaN (C2.7; OR variants only).
    pub nan_guard: bool,
    /// Fixes the undefined re-gather corner (C3.8), which the code turned into a NaN goal and
    /// a failed trial: see [`super::regions::fixed_corner`]. On in every preset (the
    /// original's data show the failure rarely, our engine's swarm reaches it often; the
    /// docs say why), off for the code as it was.
    pub fix_undefined_corner: bool,
    /// Fixes the `robotCornerCount` latch (C3.8) that lets re-gather run once per trial: a
    /// new episode starts its count at zero. See [`super::regions::RegatherState::update`].
    pub fix_regather_latch: bool,
    /// Where the maze's corners and regions are: the journal's as coded, or derived from
    /// the scene the controller runs on ([`MazeLayout::for_scene`]).
    pub layout: MazeLayout,
    /// The statistics' loops (C3.3): as coded in every preset; no effect without OR.
    pub index_loop: IndexLoop,

    // Control law and mode switch.
    pub gains: PdGains,
    pub thresholds: ThresholdRule,
    /// σ²min while stuck near the object (C3.4).
    pub stuck_sigma_min: f32,
    /// |b − x̄| below which the stuck override applies, m (C3.4).
    pub stuck_override_radius: f32,

    // Potential field and push points (C3.6).
    pub zeta: f32,
    pub eta: f32,
    pub rho0: f32,
    /// Half-width of the cone behind the object in which repulsion is off, rad.
    pub goal_angle: f32,
    /// The attractive point and far push point lie this far behind the object, m.
    pub behind_offset: f32,
    /// Within `close_radius` of the object the push point is `close_offset` behind it, m.
    pub close_offset: f32,
    pub close_radius: f32,

    // Planner (C3.2).
    pub gamma: f32,
    pub vi_iterations: u32,
    pub p_straight: f32,

    // Stuck rule, re-gather, timers (C3.8, C3.9, C5.2.4).
    /// |x̄ − x̄₀| below which a window counts as stuck, m.
    pub stuck_distance: f32,
    pub stuck_window_ticks: u32,
    /// The PF direction is recomputed at most this often.
    pub pf_latch_ticks: u32,
    pub timeout_ticks: u32,
    /// Re-gather starts when fewer than this fraction of all robots are in the region.
    pub regather_fraction: f32,
    /// Re-gather ends when this many robots are within `regather_exit_radius` of the corner.
    pub regather_exit_count: u32,
    pub regather_exit_radius: f32,

    // Our preset's additions (docs/controller/tail.md): off in the paper's five.
    /// With no robot in the active region, steer on every robot's statistics (and let
    /// re-gather run) instead of ending the trial as the NaN guard does.
    pub empty_region_fallback: bool,
    /// A re-gather episode lasts at most this many ticks and is followed by as many in
    /// which none starts ([`super::regather_limit::EpisodeLimit`]); `None`: unlimited.
    pub regather_limit_ticks: Option<u32>,
    /// The `lookahead` preset's look-ahead where the object stalls
    /// ([`super::lookahead::Lookahead`]); `None`: the controller alone.
    pub lookahead: Option<LookaheadConfig>,

    // World (C2.3–C2.6).
    /// Brownian noise W: a force of magnitude U[0, W) per robot per tick.
    pub noise_w: f32,
    pub robot_count: u32,
    pub robot_radius: f32,
    pub robot_density: f32,
    pub robot_friction: f32,
    pub robot_restitution: f32,
    /// Linear and angular, Box2DWeb units.
    pub robot_damping: f32,
    pub object: ObjectShape,
    pub object_density: f32,
    pub object_friction: f32,
    pub object_restitution: f32,
    /// Linear and angular, Box2DWeb units.
    pub object_damping: f32,
    pub object_start: Vec2,
    /// Success: the object's COM strictly inside this square (C2.5).
    pub goal_center: Vec2,
    pub goal_half: f32,
}

/// The five rows of the paper's table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preset {
    /// "VI": `ObjectManipulation_BaseOnly.html` (blob `9ee99a9`, C3.10). Despite the row's
    /// name its file contains the PF code, so PF is on (C0.3, C5.1); W = 25, damping 2,
    /// hexagon 10/0.8, thresholds 0.6/0.3. The data has 8 successes and 6 timeouts (C0.2).
    Vi,
    /// "VI+PF": `ObjectManipulation_FlowAroundOnly.html` (`83c4d65`, C3.10): W = 10,
    /// thresholds 0.7/0.6, the stuck corner step that can end at 0 (C3.5).
    ViPf,
    /// "VI+OR": `ObjectManipulation_RegionsOnly.html` (`ffceed6`, C3.10): no PF (the push
    /// goal of C3.6's RegionsOnly bullet), RegionsOnly re-gather, thresholds 0.55/0.3.
    ViOr,
    /// "BFS+PF+OR": `ObjectManipulation_BFSGradient.html` (`2e2e41b`, C3.10): BFS gradient,
    /// damping 2, hexagon 8/2, thresholds 0.55/0.3.
    BfsPfOr,
    /// "VI+PF+OR": `RegionBasedBlockPushing_Complete.html` at `c1b52e8` (blob `69113b9`)
    /// with n = 100 (C5.1): thresholds 0.9/0.5 (13.5/7.5). The one to ship (C5.3).
    ViPfOr,
    /// Not the paper's: VI+PF+OR's world and controller with two changes aimed at the
    /// causes of its slow and failed trials (docs/controller/tail.md).
    Ours,
    /// Not the paper's: ours with the planner looking ahead where the object stalls
    /// ([`super::lookahead`]; docs/controller.md, "The lookahead preset").
    Lookahead,
}

impl Preset {
    /// Names in the table's order.
    pub const NAMES: &'static [&'static str] = &["vi", "vi-pf", "vi-or", "bfs-pf-or", "vi-pf-or", "ours", "lookahead"];
    pub const ALL: [Self; 7] = [
        Self::Vi,
        Self::ViPf,
        Self::ViOr,
        Self::BfsPfOr,
        Self::ViPfOr,
        Self::Ours,
        Self::Lookahead,
    ];
    /// The reproduced table's rows (`sweep --preset all`): the paper's five and ours, the
    /// first six of [`Self::ALL`]. The lookahead is left out: it simulates ahead, so it is not
    /// a controller of the paper's kind, and it would make the table's sweep several times
    /// slower.
    pub const TABLE: &'static [Self] = Self::ALL.split_at(6).0;
    /// The paper's five rows, without ours: the first five.
    pub const PAPER: &'static [Self] = Self::ALL.split_at(5).0;

    pub fn from_name(name: &str) -> Option<Self> {
        Self::NAMES.iter().position(|n| *n == name).map(|i| Self::ALL[i])
    }

    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    /// The row's published mean ± SD in seconds, recomputed from its data file (C0.2);
    /// `None` for ours, which the authors never ran.
    pub fn reported_seconds(self) -> Option<(f64, f64)> {
        match self {
            Self::Vi => Some((367.29, 253.40)),
            Self::ViPf => Some((270.76, 267.10)),
            Self::ViOr => Some((245.81, 135.37)),
            Self::BfsPfOr => Some((183.37, 179.29)),
            Self::ViPfOr => Some((90.83, 35.70)),
            Self::Ours | Self::Lookahead => None,
        }
    }

    /// Whether the row is ours rather than one of the paper's.
    pub fn is_ours(self) -> bool {
        matches!(self, Self::Ours | Self::Lookahead)
    }

    /// The configuration the row's file ran (C3.10).
    pub fn config(self) -> ControllerConfig {
        let base = ControllerConfig::vi_pf_or();
        let linear = |c_max, c_min| ThresholdRule::LinearInN { c_max, c_min };
        let no_or = |c: ControllerConfig| ControllerConfig {
            outlier_rejection: false,
            corner_rule: CornerRule::NearestToObject,
            regather: None,
            nan_guard: false,
            ..c
        };
        match self {
            Self::Vi => ControllerConfig {
                noise_w: 25.0,
                robot_damping: 2.0,
                object_density: 10.0,
                thresholds: linear(0.6, 0.3),
                ..no_or(base)
            },
            Self::ViPf => ControllerConfig {
                noise_w: 10.0,
                thresholds: linear(0.7, 0.6),
                stuck_corner: CornerStep::PreviousAfterZeroToOne,
                ..no_or(base)
            },
            Self::ViOr => ControllerConfig {
                potential_field: false,
                regather: Some(Regather::RegionsOnly),
                thresholds: linear(0.55, 0.3),
                ..base
            },
            Self::BfsPfOr => ControllerConfig {
                planner: Planner::BfsGradient,
                regather: Some(Regather::BfsGradient),
                robot_damping: 2.0,
                object_density: 8.0,
                object_friction: 2.0,
                thresholds: linear(0.55, 0.3),
                ..base
            },
            Self::ViPfOr => base,
            // Each change and what it bought: docs/controller.md, "A controller of ours". A cap
            // of 40 s (not 10 or 60) and the paper's ρ0 (not 6 m) held up on the sweeps too.
            Self::Ours => ControllerConfig {
                empty_region_fallback: true,
                regather_limit_ticks: Some(40 * TICK_HZ),
                ..base
            },
            Self::Lookahead => ControllerConfig {
                lookahead: Some(LookaheadConfig::PRESET),
                ..Self::Ours.config()
            },
        }
    }
}

impl ControllerConfig {
    /// The configuration with `shape` as its object, in the material the authors' shape
    /// sweep gave that shape ([`ObjectShape::sweep_material`]; the hexagon keeps this
    /// configuration's).
    pub fn with_object(self, shape: ObjectShape) -> Self {
        let (object_density, object_friction) = shape
            .sweep_material()
            .unwrap_or((self.object_density, self.object_friction));
        Self {
            object: shape,
            object_density,
            object_friction,
            ..self
        }
    }

    /// VI+PF+OR (`69113b9`, n = 100): the reference the others are edits of (C2, C3.10).
    fn vi_pf_or() -> Self {
        Self {
            planner: Planner::ValueIteration,
            potential_field: true,
            outlier_rejection: true,
            corner_rule: CornerRule::RegionTable,
            stuck_corner: CornerStep::Previous,
            regather: Some(Regather::Complete),
            nan_guard: true,
            fix_undefined_corner: true,
            fix_regather_latch: true,
            layout: MazeLayout::JOURNAL,
            index_loop: IndexLoop::AsCoded,
            gains: PdGains::BLOCK_PUSHING,
            thresholds: ThresholdRule::LinearInN { c_max: 0.9, c_min: 0.5 },
            stuck_sigma_min: 0.1,
            stuck_override_radius: 4.0,
            zeta: 2.0,
            eta: 75.0,
            rho0: 3.0,
            goal_angle: std::f32::consts::FRAC_PI_4,
            behind_offset: 0.8,
            close_offset: 0.1,
            close_radius: 1.5,
            gamma: 0.97,
            vi_iterations: 200,
            p_straight: 0.5,
            stuck_distance: 0.1,
            stuck_window_ticks: 5 * TICK_HZ,
            pf_latch_ticks: TICK_HZ,
            timeout_ticks: 1000 * TICK_HZ,
            regather_fraction: 0.5,
            regather_exit_count: 60,
            regather_exit_radius: 4.0,
            empty_region_fallback: false,
            regather_limit_ticks: None,
            lookahead: None,
            noise_w: 5.0,
            robot_count: 100,
            robot_radius: 0.15,
            robot_density: 10.0,
            robot_friction: 2.0,
            robot_restitution: 0.5,
            robot_damping: 1.0,
            object: ObjectShape::Hexagon,
            object_density: 6.0,
            object_friction: 0.8,
            object_restitution: 0.2,
            object_damping: 1.0,
            object_start: Vec2::new(7.0, 15.5),
            goal_center: Vec2::new(16.0, 3.0),
            goal_half: 2.0,
        }
    }
}

impl Default for ControllerConfig {
    /// VI+PF+OR, the configuration behind the table's best row.
    fn default() -> Self {
        Preset::ViPfOr.config()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_in_table_order() {
        for (i, name) in Preset::NAMES.iter().enumerate() {
            let p = Preset::from_name(name).unwrap();
            assert_eq!((p, p.name()), (Preset::ALL[i], *name));
        }
        assert_eq!(Preset::from_name("VI"), None);
        assert_eq!(Preset::from_name("bfs"), None);
    }

    #[test]
    fn each_preset_has_its_files_distinguishing_values() {
        // (planner, PF, OR, corner rule, W, robot damping, hexagon density, friction, c_max, c_min)
        use CornerRule::*;
        use Planner::*;
        let rows = [
            (
                Preset::Vi,
                ValueIteration,
                true,
                false,
                NearestToObject,
                25.0,
                2.0,
                10.0,
                0.8,
                0.6,
                0.3,
            ),
            (
                Preset::ViPf,
                ValueIteration,
                true,
                false,
                NearestToObject,
                10.0,
                1.0,
                6.0,
                0.8,
                0.7,
                0.6,
            ),
            (
                Preset::ViOr,
                ValueIteration,
                false,
                true,
                RegionTable,
                5.0,
                1.0,
                6.0,
                0.8,
                0.55,
                0.3,
            ),
            (
                Preset::BfsPfOr,
                BfsGradient,
                true,
                true,
                RegionTable,
                5.0,
                2.0,
                8.0,
                2.0,
                0.55,
                0.3,
            ),
            (
                Preset::ViPfOr,
                ValueIteration,
                true,
                true,
                RegionTable,
                5.0,
                1.0,
                6.0,
                0.8,
                0.9,
                0.5,
            ),
        ];
        for (p, planner, pf, or, corner, w, damping, density, friction, c_max, c_min) in rows {
            let c = p.config();
            assert_eq!(
                (c.planner, c.potential_field, c.outlier_rejection),
                (planner, pf, or),
                "{p:?}"
            );
            assert_eq!(c.corner_rule, corner, "{p:?}");
            assert_eq!((c.noise_w, c.robot_damping), (w, damping), "{p:?}");
            assert_eq!((c.object_density, c.object_friction), (density, friction), "{p:?}");
            assert_eq!(c.thresholds, ThresholdRule::LinearInN { c_max, c_min }, "{p:?}");
            assert_eq!(c.nan_guard, or, "the NaN guard came with OR");
            assert_eq!(c.regather.is_some(), or);
        }
        assert_eq!(Preset::ViOr.config().regather, Some(Regather::RegionsOnly));
        assert_eq!(Preset::BfsPfOr.config().regather, Some(Regather::BfsGradient));
        assert_eq!(Preset::ViPfOr.config().regather, Some(Regather::Complete));
        assert_eq!(Preset::ViPf.config().stuck_corner, CornerStep::PreviousAfterZeroToOne);
        for p in [Preset::Vi, Preset::ViOr, Preset::BfsPfOr, Preset::ViPfOr] {
            assert_eq!(p.config().stuck_corner, CornerStep::Previous, "{p:?}");
        }
    }

    #[test]
    fn ours_is_vi_pf_or_with_its_changes_only() {
        let ours = Preset::Ours.config();
        assert!(Preset::Ours.is_ours() && Preset::Ours.reported_seconds().is_none());
        assert_eq!(
            ControllerConfig {
                empty_region_fallback: false,
                regather_limit_ticks: None,
                rho0: 3.0,
                ..ours
            },
            Preset::ViPfOr.config()
        );
        assert_eq!(&Preset::ALL[..5], Preset::PAPER);
        assert_eq!(&Preset::ALL[..6], Preset::TABLE);
    }

    #[test]
    fn lookahead_is_ours_with_the_look_ahead_only() {
        let la = Preset::Lookahead.config();
        assert!(Preset::Lookahead.is_ours() && Preset::Lookahead.reported_seconds().is_none());
        assert_eq!(la.lookahead, Some(LookaheadConfig::PRESET));
        assert_eq!(ControllerConfig { lookahead: None, ..la }, Preset::Ours.config());
        for p in Preset::TABLE {
            assert_eq!(p.config().lookahead, None, "{p:?}");
        }
    }

    #[test]
    fn every_preset_shares_the_common_constants() {
        for p in Preset::PAPER {
            let c = p.config();
            assert_eq!(c.gains, PdGains { kp: 10.0, kd: 1.0 });
            assert_eq!((c.robot_count, c.robot_radius, c.robot_density), (100, 0.15, 10.0));
            assert_eq!((c.robot_friction, c.robot_restitution), (2.0, 0.5));
            assert_eq!(
                (c.stuck_window_ticks, c.pf_latch_ticks, c.timeout_ticks),
                (300, 60, 60_000)
            );
            assert_eq!((c.gamma, c.vi_iterations, c.p_straight), (0.97, 200, 0.5));
            assert_eq!((c.zeta, c.eta, c.rho0), (2.0, 75.0, 3.0));
            assert_eq!(c.goal_angle, std::f32::consts::PI / 4.0);
            assert_eq!(
                (c.object, c.object_start, c.object_damping),
                (ObjectShape::Hexagon, Vec2::new(7.0, 15.5), 1.0)
            );
            assert_eq!(c.index_loop, IndexLoop::AsCoded);
        }
        assert_eq!(ControllerConfig::default(), Preset::ViPfOr.config());
        for p in Preset::PAPER {
            let c = p.config();
            assert!(!c.empty_region_fallback && c.regather_limit_ticks.is_none());
        }
        let band = Preset::ViPfOr.config().thresholds.band(100, 0.15, 5.0);
        assert!((band.max - 13.5).abs() < 1e-4 && (band.min - 7.5).abs() < 1e-4);
    }

    #[test]
    fn shapes_have_the_spec_sizes() {
        let Shape::Polygon { vertices } = ObjectShape::Hexagon.shape() else {
            panic!()
        };
        assert_eq!(vertices.len(), 6);
        assert!((vertices[0] - Vec2::new(1.5, 0.0)).length() < 1e-5, "pointy at +x");
        assert_eq!(
            ObjectShape::Square.shape(),
            Shape::Rect {
                half: Vec2::new(1.3, 1.3)
            }
        );
        let Shape::Polygon { vertices } = ObjectShape::Triangle.shape() else {
            panic!()
        };
        assert!(vertices.iter().all(|v| (v.length() - 1.8).abs() < 1e-5));
        assert_eq!(vertices[1], Vec2::new(-1.8, 0.0));
    }
}
