//! The experiment file format, version 1 (docs/experiments.md; JSON Schema in
//! `docs/experiment.schema.json`). A file is JSON with two halves: what the experiment *is*
//! ([`Experiment`]: name, texts, the parameter, variants, time limit, capabilities) and what a
//! trial's world *looks like* ([`Setup`]: walls, robots, pieces, goals, input, noise, the view
//! and the win test). A variant or a level may change the setup by a JSON merge patch
//! (RFC 7386), so "what each level changes" is written down as data.

use serde::{Deserialize, Serialize};

use super::quantity::Quantity;

/// A point or vector in world units on the 20 × 20 field, origin top-left, +y down.
pub type Point = [f32; 2];

/// The whole file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Experiment {
    /// Where an editor finds the schema; ignored otherwise.
    #[serde(rename = "$schema", default, skip_serializing_if = "Option::is_none")]
    pub schema: Option<String>,
    /// The format's version; 1.
    pub format: u32,
    /// URL and database name: lowercase letters, digits and hyphens.
    pub name: String,
    pub title: String,
    /// `experiment` (listed for players) or `scene` (not listed; for `/watch` and the sweeps).
    #[serde(default, skip_serializing_if = "Role::is_experiment")]
    pub role: Role,
    /// "How to play", one sentence an entry.
    pub how_to_play: Vec<String>,
    /// "The science", a paragraph an entry; every figure in it should name its source.
    pub science: Vec<String>,
    pub parameter: Parameter,
    /// Named variants; the first is the default. None given: one variant, `original`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub variants: Vec<Variant>,
    /// Longest trial, in seconds of simulated time.
    pub time_limit_s: u32,
    /// The automatic controller may drive it (`/watch` lists it): only an S-maze with one
    /// piece, which the load checks.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub automatic_controller: Option<AutomaticController>,
    /// Stars drawn on the landing card before any win (default 3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub landing_stars: Option<u32>,
    /// What a trial's result measures (default `completion-time`; `percent-saved` needs the
    /// setup's `predation`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measure: Option<crate::game::Measure>,
    /// The world of a trial (kept as JSON so that variants and levels can patch it).
    #[cfg_attr(feature = "schema", schemars(with = "Setup"))]
    pub setup: serde_json::Value,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct AutomaticController {
    /// Most robots `/watch` may ask for.
    pub max_robots: u32,
    /// Which of `/watch`'s settings is the level: `robots`, `view` or `noise` (none: the first
    /// level, and every setting makes a custom world that is not stored).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub level: Option<crate::game::WatchLevel>,
    /// The variants are `/watch`'s object shapes.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub shape_variants: bool,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "kebab-case")]
pub enum Role {
    #[default]
    Experiment,
    Scene,
}

impl Role {
    fn is_experiment(&self) -> bool {
        *self == Role::Experiment
    }
}

/// The one parameter a trial varies.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    /// For plots and tables ("Number of robots").
    pub label: String,
    #[serde(flatten)]
    pub domain: Domain,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum Domain {
    /// Whole numbers `min, min + step, …, max`; the setup names the level `level`.
    Integers { min: u32, max: u32, step: u32 },
    /// Named levels, each with the patch it applies to the setup.
    Choices(Vec<Choice>),
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Choice {
    pub name: String,
    #[serde(default, skip_serializing_if = "is_empty_patch")]
    pub patch: serde_json::Value,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Variant {
    pub name: String,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    #[serde(default, skip_serializing_if = "is_empty_patch")]
    pub patch: serde_json::Value,
}

fn is_empty_patch(v: &serde_json::Value) -> bool {
    v.is_null()
}

/// A trial's world, after the variant's and the level's patches.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Setup {
    pub walls: Vec<WallSpec>,
    pub robots: Robots,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pieces: Vec<Piece>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub goals: Vec<GoalSpec>,
    /// Use only the first this many goals (default: all).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal_count: Option<Quantity>,
    pub input: Input,
    /// Brownian noise: per robot per tick a force of magnitude U[0, noise] in a uniform
    /// direction (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise: Option<Quantity>,
    /// What the player sees of the swarm (default `full-state`).
    #[serde(default = "full_state")]
    pub visualization: String,
    pub win: Win,
    /// Foraging's carriers: every piece is food.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub foraging: Option<Foraging>,
    /// The predator game's pursuer and the robots' home.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub predation: Option<PredationSpec>,
    /// Default: SwarmControl.net's one material (density 1, damping 10, friction 0.5,
    /// restitution 0.2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub materials: Option<MaterialsSpec>,
}

fn full_state() -> String {
    "full-state".into()
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum WallSpec {
    /// An axis-aligned box.
    Box { center: Point, half: Point },
    /// A convex polygon, vertices in world coordinates (a static body such as a dished goal).
    Polygon { vertices: Vec<Point> },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Robots {
    /// How many; may name `level`.
    pub count: Quantity,
    /// May name `level` and `n` (the count), or be a rule such as `constant-total-area`.
    pub radius: Quantity,
    /// Force at full input (|u| = 1); may name `level`, `n`, `r`, or be a rule such as
    /// `by-area`. Pointer laws carry their own magnitudes (0 there).
    pub force: Quantity,
    pub spawn: Spawn,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Spawn {
    /// Robot `i` at (x, y), with `col = i % per_row` and `row = i / per_row`; the three
    /// expressions may name `level`, `n`, `r`, `i`, `col`, `row`.
    Grid {
        per_row: Quantity,
        x: Quantity,
        y: Quantity,
    },
    /// Independent uniform positions over a region (the layout stream of the seed).
    Uniform(Region),
}

/// Uniform draws of (x, then y) over `[min, max]`, drawn again while the point lies strictly
/// inside one of `clear_of` or closer than `clear_of_walls` to a wall (a box or a static polygon).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Region {
    pub min: Point,
    pub max: Point,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub clear_of: Vec<Keepout>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clear_of_walls: Option<f32>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Keepout {
    Box {
        min: Point,
        max: Point,
    },
    /// A disc; its centre's coordinates and its radius may each name `level`, `n`, `r` and
    /// `force` (the puzzle's discs grow with the level's shape size).
    Disc {
        center: [Quantity; 2],
        radius: Quantity,
    },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeSpec {
    Circle {
        radius: f32,
    },
    Box {
        half: Point,
    },
    /// Convex, counter-clockwise (in screen coordinates, +y down) around the body's origin.
    Polygon {
        vertices: Vec<Point>,
    },
    /// `sides` vertices on a circle, the first at angle 0 (pointy left and right for six).
    RegularPolygon {
        sides: u32,
        radius: f32,
    },
    /// Several convex polygons around one body origin; parts may overlap (each counts its
    /// own mass, as Box2D's fixtures did).
    Compound {
        parts: Vec<Vec<Point>>,
    },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Piece {
    pub shape: ShapeSpec,
    pub at: Placement,
    #[serde(default)]
    pub angle: f32,
    /// Mass per unit area; may name `level`, `n`, `r` and `force`.
    pub density: Quantity,
    /// Every length of the shape (vertices, radius, half extents) times this, about the
    /// body's origin (default 1, the shape as written); may name `level`, `n`, `r` and
    /// `force`; above 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<Quantity>,
    /// Linear and angular damping in Box2D's units (default 5, every original game's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<f32>,
    /// The piece may start overlapping a wall (default false): the check of fixed starts
    /// does not test it against the walls, and the physics pushes it out on the first ticks.
    /// The journal maze's longer shapes start so on the lower bar, as in the authors' sweeps.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub may_overlap_walls: bool,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Placement {
    /// One piece here.
    Point(Point),
    /// One piece at each of these points.
    Points(Vec<Point>),
    /// `count` pieces drawn over a region (after the robots).
    Uniform { count: u32, region: Region },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct GoalSpec {
    pub shape: ShapeSpec,
    pub at: Point,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Input {
    /// Arrow keys, WASD, the on-screen arrows and (on phones) tilt: one direction for every
    /// robot, reaching full force over `ramp_ticks` (60 a second; 0 is no ramp).
    Keys { ramp_ticks: u32 },
    /// Mouse or touch, held: `attractive`, `repulsive` or `global`.
    Pointer { law: String },
}

/// The win test, from a closed set of kinds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Win {
    /// Never won (sandboxes, scenes for the controller).
    Never,
    /// The goal's bounding box contains the piece's.
    ObjectInGoal { piece: usize, goal: usize },
    /// The piece's centre strictly inside the goal's bounding box.
    ObjectCentreInGoal { piece: usize, goal: usize },
    /// Every goal has its own robot whose centre is within `capture_radius` of its centre.
    RobotsOnGoals { capture_radius: f32 },
    /// Every goal's box lies in a block's box, a different block for each goal.
    BlocksCoverGoals,
    /// At least `needed` items brought home (needs `foraging`).
    ItemsHome { needed: u32 },
    /// Every listed pair of pieces has its body origins closer than `distance`.
    PiecesWithin { pairs: Vec<[usize; 2]>, distance: f32 },
    /// The piece's body origin is closer than `distance` to `point`.
    PieceNear { piece: usize, point: Point, distance: f32 },
    /// All of the tests at once.
    AllOf { tests: Vec<Win> },
    /// No robot left in the field: each was saved or caught (needs `predation`).
    EveryRobotSavedOrCaught,
}

/// Piece `pursuer` chases the robots: every tick a force of `force` toward the nearest robot
/// in the field (if nearer than `reach`, default 50); a robot it touches is caught, one whose
/// centre is inside the home circle is saved, and both leave the field.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct PredationSpec {
    pub pursuer: usize,
    pub force: f32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reach: Option<f32>,
    pub home: Point,
    pub home_radius: f32,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Foraging {
    pub home: Point,
    pub home_radius: f32,
    /// A carrier's radius, as a multiple of its own.
    pub growth: f32,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct MaterialsSpec {
    pub robot_density: f32,
    pub robot_damping: f32,
    pub robot: MaterialSpec,
    pub wall: MaterialSpec,
    pub piece: MaterialSpec,
    /// Box2D's mixing (friction √(f1·f2), restitution max) instead of rapier's average.
    #[serde(default)]
    pub box2d_mixing: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    pub friction: f32,
    pub restitution: f32,
}
