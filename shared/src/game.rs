//! The game-definition model. A game is data plus one function that lays out its scene for a
//! parameter value: the world (walls), the robots, the pushable objects, the goal regions,
//! the force law and input model, the noise and the win test. The simulation ([`crate::sim`])
//! runs any such scene with one loop, so adding a game is adding a definition.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::mouse::MouseController;
use crate::rng::SimRng;
use crate::visualization::Visualization;
use crate::Vec2;

/// The value of the one parameter a trial varies (number of robots, visualisation mode, …).
/// In JSON it is a bare number or a bare string.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ParameterValue {
    Integer(u32),
    Choice(String),
}

impl fmt::Display for ParameterValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Integer(v) => write!(f, "{v}"),
            Self::Choice(s) => f.write_str(s),
        }
    }
}

/// The set of values a game's parameter may take.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParameterDomain {
    /// Whole numbers in `min..=max` that are `min` plus a multiple of `step` (step ≥ 1).
    Integer { min: u32, max: u32, step: u32 },
    /// One of a fixed list of names.
    Choice(&'static [&'static str]),
}

impl ParameterDomain {
    pub fn contains(&self, value: &ParameterValue) -> bool {
        match (self, value) {
            (Self::Integer { min, max, step }, ParameterValue::Integer(v)) => {
                (min..=max).contains(&v) && (v - min) % step == 0
            }
            (Self::Choice(names), ParameterValue::Choice(s)) => names.contains(&s.as_str()),
            _ => false,
        }
    }

    /// A uniform draw over the domain, as the original drew on every page load.
    pub fn draw_uniform(&self, rng: &mut SimRng) -> ParameterValue {
        match *self {
            Self::Integer { min, max, step } => {
                ParameterValue::Integer(min + step * rng.range_inclusive_u32(0, (max - min) / step))
            }
            Self::Choice(names) => {
                let i = rng.range_inclusive_u32(0, names.len() as u32 - 1) as usize;
                ParameterValue::Choice(names[i].to_owned())
            }
        }
    }

    /// Every value of the domain, in order.
    pub fn levels(&self) -> Vec<ParameterValue> {
        match *self {
            Self::Integer { min, max, step } => (min..=max)
                .step_by(step as usize)
                .map(ParameterValue::Integer)
                .collect(),
            Self::Choice(names) => names.iter().map(|n| ParameterValue::Choice((*n).to_owned())).collect(),
        }
    }

    /// Balanced assignment: a uniform draw among the levels played least so far (`played`
    /// gives a level's count; levels it does not mention count 0).
    pub fn draw_balanced(&self, played: impl Fn(&ParameterValue) -> u64, rng: &mut SimRng) -> ParameterValue {
        let levels = self.levels();
        let counts: Vec<u64> = levels.iter().map(&played).collect();
        let least = *counts.iter().min().expect("a domain has at least one level");
        let candidates: Vec<&ParameterValue> = levels
            .iter()
            .zip(&counts)
            .filter(|(_, c)| **c == least)
            .map(|(l, _)| l)
            .collect();
        let i = rng.range_inclusive_u32(0, candidates.len() as u32 - 1) as usize;
        candidates[i].clone()
    }

    /// Human-readable description for error messages ("an integer in 1..=500").
    pub fn describe(&self) -> String {
        match self {
            Self::Integer { min, max, step: 1 } => format!("an integer in {min}..={max}"),
            Self::Integer { min, max, step } => format!("an integer in {min}..={max} in steps of {step}"),
            Self::Choice(names) => format!("one of {}", names.join(", ")),
        }
    }
}

/// A collision shape in body-local coordinates.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Circle {
        radius: f32,
    },
    /// A box given by its half extents.
    Rect {
        half: Vec2,
    },
    /// A convex polygon, vertices in counter-clockwise order around the body origin.
    Polygon {
        vertices: Vec<Vec2>,
    },
    /// Several convex polygons around one body origin (the 2017 games' pieces). Parts may
    /// overlap; each counts its own mass, as Box2D's fixtures did.
    Compound {
        parts: Vec<Vec<Vec2>>,
    },
}

impl Shape {
    /// This shape grown by `factor` about its origin (for drawing only).
    pub fn scaled(&self, factor: f32) -> Self {
        match self {
            Self::Circle { radius } => Self::Circle {
                radius: radius * factor,
            },
            Self::Rect { half } => Self::Rect { half: *half * factor },
            Self::Polygon { vertices } => Self::Polygon {
                vertices: vertices.iter().map(|v| *v * factor).collect(),
            },
            Self::Compound { parts } => Self::Compound {
                parts: parts.iter().map(|p| p.iter().map(|v| *v * factor).collect()).collect(),
            },
        }
    }

    /// The farthest extent of the shape from its origin, to place a label beside it.
    pub fn reach(&self) -> f32 {
        match self {
            Self::Circle { radius } => *radius,
            Self::Rect { half } => half.length(),
            Self::Polygon { vertices } => vertices.iter().map(|v| v.length()).fold(0.0, f32::max),
            Self::Compound { parts } => parts.iter().flatten().map(|v| v.length()).fold(0.0, f32::max),
        }
    }

    /// A regular polygon with `sides` vertices on a circle of `radius`, the first at angle 0
    /// (so a hexagon is pointy left and right, as the original's). Uses libm: deterministic.
    pub fn regular_polygon(sides: u32, radius: f32) -> Self {
        let vertices = (0..sides)
            .map(|k| {
                let a = 2.0 * std::f32::consts::PI * k as f32 / sides as f32;
                Vec2::new(radius * libm::cosf(a), radius * libm::sinf(a))
            })
            .collect();
        Self::Polygon { vertices }
    }
}

/// A static wall: an axis-aligned box.
#[derive(Clone, Debug, PartialEq)]
pub struct Wall {
    pub center: Vec2,
    pub half: Vec2,
}

impl Wall {
    /// How far `p` is from the box (0 on or inside it); libm's square root, as everywhere
    /// the core's numbers must be the same natively and in wasm.
    pub fn gap(&self, p: Vec2) -> f32 {
        libm::sqrtf(((p - self.center).abs() - self.half).max(Vec2::ZERO).length_squared())
    }
}

/// One robot (particle) at its start position.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    pub position: Vec2,
    pub radius: f32,
    /// Force this robot receives at full control input (|u| = 1).
    pub max_force: f32,
}

/// Identical robots at the given start positions.
pub fn robots_at(positions: impl IntoIterator<Item = Vec2>, radius: f32, max_force: f32) -> Vec<Robot> {
    positions
        .into_iter()
        .map(|position| Robot {
            position,
            radius,
            max_force,
        })
        .collect()
}

/// A pushable workpiece (the hexagon, blocks, food).
#[derive(Clone, Debug, PartialEq)]
pub struct Workpiece {
    pub shape: Shape,
    pub position: Vec2,
    pub angle: f32,
    pub density: f32,
    /// Linear and angular damping in the original's Box2DWeb units (converted by the sim).
    pub damping_box2d: f32,
}

/// Friction and restitution of one kind of body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    pub friction: f32,
    pub restitution: f32,
}

/// What the bodies are made of. Every SwarmControl.net game used one material for all
/// bodies and robots of density 1 with damping 10 ([`Materials::SWARMCONTROL`]); the journal
/// controller's world had its own (docs/original.md C2.2–C2.4), mixed as
/// Box2D mixes them: friction √(f1·f2), restitution max(e1, e2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Materials {
    pub robot_density: f32,
    /// Robot linear and angular damping in Box2DWeb units (converted by the sim).
    pub robot_damping_box2d: f32,
    pub robot: Material,
    pub wall: Material,
    pub workpiece: Material,
    /// Box2D's mixing rules; off, rapier's defaults (average), which for one material are
    /// the same coefficients and keep the games' replays bit-identical to before.
    pub box2d_mixing: bool,
}

impl Materials {
    /// The games of SwarmControl.net: friction 0.5, restitution 0.2 everywhere.
    pub const SWARMCONTROL: Self = {
        let m = Material {
            friction: crate::dynamics::FRICTION,
            restitution: crate::dynamics::RESTITUTION,
        };
        Self {
            robot_density: 1.0,
            robot_damping_box2d: crate::dynamics::ROBOT_DAMPING_BOX2D,
            robot: m,
            wall: m,
            workpiece: m,
            box2d_mixing: false,
        }
    };
}

/// A goal region. Goals are geometry for the win test and the drawing, not bodies.
#[derive(Clone, Debug, PartialEq)]
pub struct Goal {
    pub shape: Shape,
    pub position: Vec2,
}

/// How input becomes the force on each robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputModel {
    /// Arrows/WASD with a linear ramp of `ramp_ticks` (0: none): one control vector,
    /// times each robot's `max_force`, for every robot.
    Keyboard { ramp_ticks: u32 },
    /// Mouse or touch, held: each robot's force from the controller's law (`max_force` is
    /// not used; the laws carry their own magnitudes).
    Mouse { controller: MouseController },
}

/// The foraging mechanics (docs/original.md P2.6): a robot that touches food picks it up, which
/// makes it a carrier, `growth` times its radius, moved to the midpoint between it and the food; a
/// carrier whose centre enters the home circle drops the food there. Every workpiece of the scene
/// is food.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Carriers {
    pub home_center: Vec2,
    pub home_radius: f32,
    pub growth: f32,
}

/// When a trial is won.
#[derive(Clone, Debug, PartialEq)]
pub enum WinTest {
    /// Never won (sandboxes, benchmarks, calibration scenes).
    Never,
    /// The goal's bounding box contains the object's bounding box (the original compared
    /// Box2D fixture AABBs).
    ObjectInGoal { object: usize, goal: usize },
    /// The object's centre of mass is strictly inside the goal's bounding box (the journal
    /// controller's test, `|bx − 16| < 2 && |by − 3| < 2`, docs/original.md C2.5).
    ObjectCentreInGoal { object: usize, goal: usize },
    /// Every goal has a robot whose centre is closer than `capture_radius` to the goal's
    /// centre, a different robot for each goal.
    RobotsOnGoals { capture_radius: f32 },
    /// Every goal's bounding box lies inside the bounding box of a block, a different block
    /// for each goal (the pyramid games; every workpiece is a block).
    BlocksCoverGoals,
    /// At least `needed` food items have been brought home (foraging).
    FoodHome { needed: u32 },
    /// Every listed pair of pieces has its body origins closer than `distance` (the 2017
    /// games' assembly tests compared origins, not centres of mass).
    PiecesWithin { pairs: Vec<(usize, usize)>, distance: f32 },
    /// The piece's body origin is closer than `distance` to `point`.
    PieceNear { piece: usize, point: Vec2, distance: f32 },
    /// Every one of the tests at once.
    AllOf(Vec<WinTest>),
    /// No robot is left in the field: each was saved or caught (needs [`Predation`]).
    EveryRobotSavedOrCaught,
}

/// The pursuit of the predator game: piece `pursuer` is pushed every tick with `force`
/// toward the nearest robot still in the field (centre to centre, if nearer than `reach`);
/// a robot it touches is caught, a robot whose centre is strictly inside the home circle
/// is saved, and either leaves the field (docs/experiments.md "Predation").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Predation {
    pub pursuer: usize,
    pub force: f32,
    pub reach: f32,
    pub home_center: Vec2,
    pub home_radius: f32,
}

/// What a trial's result measures: its completion time (won trials, the faster the better,
/// within the results' cutoff) or the share of robots saved (every trial that ran to its
/// end, the more the better, no cutoff). Everything downstream of a verified trial reads
/// which from here.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "kebab-case")]
pub enum Measure {
    #[default]
    CompletionTime,
    PercentSaved,
}

impl Measure {
    pub fn name(self) -> &'static str {
        match self {
            Self::CompletionTime => "completion-time",
            Self::PercentSaved => "percent-saved",
        }
    }

    /// What is measured, for titles ("Completion time by …").
    pub fn noun(self) -> &'static str {
        match self {
            Self::CompletionTime => "Completion time",
            Self::PercentSaved => "Robots saved",
        }
    }

    /// The unit of [`Self::value_of`].
    pub fn unit(self) -> &'static str {
        match self {
            Self::CompletionTime => "s",
            Self::PercentSaved => "%",
        }
    }

    /// For axes and table headers: "Completion time (s)".
    pub fn label(self) -> String {
        format!("{} ({})", self.noun(), self.unit())
    }

    pub fn is_time(self) -> bool {
        self == Self::CompletionTime
    }

    /// Results are tallied by an integer key, so that sums and counts are exact whatever
    /// order trials come in: completion ticks, or hundredths of a percent. Keys per unit.
    pub fn key_scale(self) -> f64 {
        match self {
            Self::CompletionTime => f64::from(crate::time::TICK_HZ),
            Self::PercentSaved => 100.0,
        }
    }

    /// The result a key stands for, in the measure's unit (seconds, percent).
    pub fn value_of(self, key: i64) -> f64 {
        key as f64 / self.key_scale()
    }

    /// The key of a score (the share saved, in percent).
    pub fn key_of_score(score: f64) -> i64 {
        libm::round(score * 100.0) as i64
    }

    /// Whether result `a` is better than result `b` (keys): shorter times, larger shares.
    pub fn better(self, a: i64, b: i64) -> bool {
        match self {
            Self::CompletionTime => a < b,
            Self::PercentSaved => a > b,
        }
    }

    /// A result as pages show it: "129.3 s", "87 %" (one decimal where the share has one).
    pub fn format(self, key: i64) -> String {
        match self {
            Self::CompletionTime => {
                let ticks = u32::try_from(key.max(0)).unwrap_or(u32::MAX);
                format!("{} s", crate::time::format_seconds(ticks))
            }
            Self::PercentSaved if key % 100 == 0 => format!("{} %", key / 100),
            // Tenths of a percent, rounded half up in integers as the seconds are.
            Self::PercentSaved => {
                let tenths = (key.max(0) + 5) / 10;
                format!("{}.{} %", tenths / 10, tenths % 10)
            }
        }
    }
}

/// Everything the simulation needs to run one trial.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub walls: Vec<Wall>,
    /// Static convex polygons in world coordinates (peg-in-hole's dished goal).
    pub obstacles: Vec<Vec<Vec2>>,
    pub robots: Vec<Robot>,
    pub workpieces: Vec<Workpiece>,
    pub goals: Vec<Goal>,
    pub input: InputModel,
    /// Brownian noise: per robot per tick a force of magnitude U[0, max] in a uniform
    /// direction. 0 means no noise.
    pub noise_max_force: f32,
    pub win: WinTest,
    /// Foraging's pick-up and drop-off rules, for the games that have them.
    pub carriers: Option<Carriers>,
    /// The predator game's pursuit, rescue and capture.
    pub predation: Option<Predation>,
    /// What the player sees of the swarm (the parameter of "Varying visualization").
    pub visualization: Visualization,
    pub materials: Materials,
}

/// What can be wrong with a request to build a game.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GameError {
    UnknownVariant {
        game: &'static str,
        variant: String,
    },
    ParameterOutsideDomain {
        game: &'static str,
        domain: String,
        value: String,
    },
    /// A data-defined setup that could not be laid out for this level and seed (a region too
    /// crowded to place a body); the message names the field.
    Layout {
        game: &'static str,
        message: String,
    },
}

impl fmt::Display for GameError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::UnknownVariant { game, variant } => write!(f, "game {game} has no variant {variant:?}"),
            Self::ParameterOutsideDomain { game, domain, value } => {
                write!(f, "parameter {value} is outside the domain of {game} ({domain})")
            }
            Self::Layout { game, message } => write!(f, "game {game} cannot be laid out: {message}"),
        }
    }
}

impl std::error::Error for GameError {}

/// A game of the platform.
#[derive(Debug)]
pub struct GameDefinition {
    /// URL and database name, e.g. `varying-number`.
    pub name: &'static str,
    pub title: &'static str,
    /// What the parameter is, for plots and tables ("Number of robots").
    pub parameter_label: &'static str,
    /// "How to play", one sentence a line, for the game page.
    pub how_to_play: &'static [&'static str],
    /// "The science": why the experiment exists and what the original found, a paragraph
    /// an entry.
    pub science: &'static [&'static str],
    pub domain: ParameterDomain,
    /// Named variants of the game's physics or rules; the first is the default and the one
    /// experiments use.
    pub variants: &'static [&'static str],
    /// Longest trial accepted, in ticks; the client abandons a trial at this length.
    pub max_ticks: u32,
    /// Listed for players (an experiment) or not (a scene for the controller and `/watch`).
    pub listed: bool,
    /// Stars on the landing card before any win.
    pub landing_stars: u32,
    /// What a trial's result measures.
    pub measure: Measure,
    /// Whether the automatic controller can drive it (an S-maze with one piece), and its limits.
    pub automatic_controller: Option<ControllerLimits>,
    /// The definition's canonical JSON, for a data-defined game (what the page sends the
    /// client, and what the server stores per version).
    pub source: Option<&'static str>,
    /// The content hash of `source`: the version a trial is assigned and verified under.
    pub version: Option<&'static str>,
    /// How it lays out its scene: its experiment file, compiled (the experiment module's
    /// `Compiled`), seen through [`DataGame`] so the model does not depend on the format.
    pub build: &'static dyn DataGame,
}

/// What the automatic controller may be given in a world it drives (`/watch`'s limits), and
/// which of `/watch`'s settings the world's level and variant are.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ControllerLimits {
    pub max_robots: u32,
    /// The setting that is the level (a run with it is a stored trial of that level);
    /// `None`: the domain's first level, every setting makes a custom world.
    pub level: Option<WatchLevel>,
    /// The variants are `/watch`'s object shapes (the journal maze's).
    pub shape_variants: bool,
}

/// A setting of `/watch` that can be a world's level.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "kebab-case")]
pub enum WatchLevel {
    /// The number of robots (an integer domain).
    Robots,
    /// The view (a domain of the visualisation names).
    View,
    /// The Brownian noise (an integer domain).
    Noise,
}

impl WatchLevel {
    /// The query key of `/watch` that sets it (`?robots=40`).
    pub fn query_key(self) -> &'static str {
        match self {
            Self::Robots => "robots",
            Self::View => "view",
            Self::Noise => "noise",
        }
    }
}

/// What the game model asks of a data-defined game; the experiment module implements it, so
/// the model does not depend on the format.
pub trait DataGame: Send + Sync + fmt::Debug + std::any::Any {
    /// The scene of a value known to be in the domain, under a variant known to exist.
    fn scene(&self, value: &ParameterValue, variant: &str, layout: &mut SimRng) -> Result<Scene, GameError>;
    /// The kind of input of every trial.
    fn input_kind(&self) -> InputModel;
    /// The robot count of every trial, when the definition fixes it.
    fn fixed_robot_count(&self) -> Option<u32>;
    /// For code that knows the concrete type (the experiment module's `Compiled`).
    fn as_any(&self) -> &dyn std::any::Any;
}

impl GameDefinition {
    /// The level the landing page pictures the game at (its canvas preview and the still
    /// picture shown until that is drawn): mid-domain for counts (a swarm, not one robot),
    /// the first name for choices; on seed 1 and the default variant.
    pub fn preview_level(&self) -> ParameterValue {
        let levels = self.domain.levels();
        match self.domain {
            ParameterDomain::Integer { .. } => levels[levels.len() / 2].clone(),
            ParameterDomain::Choice(_) => levels[0].clone(),
        }
    }

    pub fn default_variant(&self) -> &'static str {
        self.variants[0]
    }

    /// The kind of input every trial takes (the definition's; a file's levels and variants
    /// may change the law, never the kind).
    pub fn input(&self) -> InputModel {
        self.build.input_kind()
    }

    /// The robot count of every trial, when the definition fixes it.
    pub fn fixed_robot_count(&self) -> Option<u32> {
        self.build.fixed_robot_count()
    }

    /// Resolves an optional variant name to one of this game's variants.
    pub fn variant(&self, name: Option<&str>) -> Result<&'static str, GameError> {
        match name {
            None => Ok(self.default_variant()),
            Some(v) => {
                self.variants
                    .iter()
                    .copied()
                    .find(|known| *known == v)
                    .ok_or_else(|| GameError::UnknownVariant {
                        game: self.name,
                        variant: v.to_owned(),
                    })
            }
        }
    }

    /// Checks a parameter value against the domain.
    pub fn check_parameter(&self, value: &ParameterValue) -> Result<(), GameError> {
        if self.domain.contains(value) {
            Ok(())
        } else {
            Err(GameError::ParameterOutsideDomain {
                game: self.name,
                domain: self.domain.describe(),
                value: value.to_string(),
            })
        }
    }

    /// Builds the scene of a trial: parameter, variant and seed fully determine it.
    pub fn scene(&self, value: &ParameterValue, variant: Option<&str>, seed: u64) -> Result<Scene, GameError> {
        let variant = self.variant(variant)?;
        self.check_parameter(value)?;
        let mut layout = SimRng::new(seed, crate::rng::Stream::Layout);
        self.build.scene(value, variant, &mut layout)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Stream;

    #[test]
    fn integer_draws_stay_in_the_domain_and_reach_both_ends() {
        let domain = ParameterDomain::Integer {
            min: 1,
            max: 500,
            step: 1,
        };
        let (mut lowest, mut highest) = (u32::MAX, 0);
        for seed in 0..20_000 {
            let v = domain.draw_uniform(&mut SimRng::new(seed, Stream::Parameter));
            assert!(domain.contains(&v), "seed {seed} drew {v}");
            let ParameterValue::Integer(n) = v else {
                panic!("not an integer: {v:?}")
            };
            lowest = lowest.min(n);
            highest = highest.max(n);
        }
        assert_eq!((lowest, highest), (1, 500));
    }

    #[test]
    fn choice_draws_stay_in_the_domain_and_cover_it() {
        const MODES: &[&str] = &["full-state", "convex-hull", "mean", "mean-variance"];
        let domain = ParameterDomain::Choice(MODES);
        let mut seen = std::collections::HashSet::new();
        for seed in 0..1_000 {
            let v = domain.draw_uniform(&mut SimRng::new(seed, Stream::Parameter));
            assert!(domain.contains(&v));
            seen.insert(v.to_string());
        }
        assert_eq!(seen.len(), MODES.len());
    }

    #[test]
    fn balanced_draws_pick_only_among_the_least_played_levels() {
        const MODES: &[&str] = &["a", "b", "c", "d"];
        let domain = ParameterDomain::Choice(MODES);
        let played = |v: &ParameterValue| match v.to_string().as_str() {
            "a" => 3,
            "b" => 1,
            "c" => 1,
            _ => 2,
        };
        let mut seen = std::collections::HashSet::new();
        for seed in 0..200 {
            let v = domain.draw_balanced(played, &mut SimRng::new(seed, Stream::Parameter));
            seen.insert(v.to_string());
        }
        assert_eq!(seen, ["b", "c"].iter().map(|s| s.to_string()).collect());
        // Filling levels one at a time keeps them within one of each other.
        let domain = ParameterDomain::Integer {
            min: 1,
            max: 5,
            step: 1,
        };
        let mut counts = std::collections::HashMap::new();
        for seed in 0..23 {
            let v = domain.draw_balanced(
                |l| *counts.get(l).unwrap_or(&0),
                &mut SimRng::new(seed, Stream::Parameter),
            );
            *counts.entry(v).or_insert(0u64) += 1;
        }
        assert_eq!(domain.levels().len(), 5);
        let (lo, hi) = (counts.values().min().unwrap(), counts.values().max().unwrap());
        assert!(hi - lo <= 1 && counts.len() == 5, "{counts:?}");
    }

    #[test]
    fn contains_rejects_the_wrong_kind_and_out_of_range_values() {
        let domain = ParameterDomain::Integer {
            min: 1,
            max: 500,
            step: 1,
        };
        assert!(!domain.contains(&ParameterValue::Integer(0)));
        assert!(!domain.contains(&ParameterValue::Integer(501)));
        assert!(!domain.contains(&ParameterValue::Choice("1".into())));
        assert!(!ParameterDomain::Choice(&["mean"]).contains(&ParameterValue::Choice("median".into())));
    }

    #[test]
    fn stepped_domains_hold_only_their_steps() {
        let domain = ParameterDomain::Integer {
            min: 0,
            max: 200,
            step: 2,
        };
        assert!(domain.contains(&ParameterValue::Integer(0)));
        assert!(domain.contains(&ParameterValue::Integer(200)));
        assert!(!domain.contains(&ParameterValue::Integer(3)));
        assert!(!domain.contains(&ParameterValue::Integer(202)));
        assert_eq!(domain.levels().len(), 101);
        assert_eq!(domain.describe(), "an integer in 0..=200 in steps of 2");
        let mut ends = std::collections::HashMap::new();
        for seed in 0..50_000 {
            let v = domain.draw_uniform(&mut SimRng::new(seed, Stream::Parameter));
            assert!(domain.contains(&v), "{v}");
            *ends.entry(v).or_insert(0u32) += 1;
        }
        // Uniform over the 101 levels, the end levels included at full weight (the
        // original's toFixed(1) rounding gave them half).
        let expected = 50_000.0 / 101.0;
        for end in [0, 200] {
            let n = ends[&ParameterValue::Integer(end)] as f64;
            assert!((n - expected).abs() < 0.25 * expected, "level {end}: {n}");
        }
    }

    #[test]
    fn measures_key_compare_and_format_their_results() {
        let time = Measure::CompletionTime;
        let saved = Measure::PercentSaved;
        assert_eq!(time.value_of(90), 1.5);
        assert_eq!(time.format(7755), "129.3 s");
        assert!(time.better(60, 61) && !time.better(61, 60));
        assert_eq!(Measure::key_of_score(87.0), 8700);
        assert_eq!(Measure::key_of_score(100.0 / 3.0), 3333);
        assert_eq!(saved.value_of(8700), 87.0);
        assert!(saved.better(8700, 8600) && !saved.better(8600, 8700));
        assert_eq!(saved.format(8700), "87 %");
        assert_eq!(saved.format(3333), "33.3 %");
        assert_eq!(saved.format(8725), "87.3 %", "half up, as the seconds");
        assert_eq!(saved.format(0), "0 %");
    }

    #[test]
    fn regular_hexagon_is_pointy_left_and_right() {
        let Shape::Polygon { vertices } = Shape::regular_polygon(6, 2.0) else {
            unreachable!()
        };
        assert_eq!(vertices.len(), 6);
        assert!((vertices[0] - Vec2::new(2.0, 0.0)).length() < 1e-6);
        assert!((vertices[3] - Vec2::new(-2.0, 0.0)).length() < 1e-5);
        assert!((vertices[1].y - 3f32.sqrt()).abs() < 1e-5);
    }
}
