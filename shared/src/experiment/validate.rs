//! The checks an experiment file gets before anything of it is used, each with a message
//! that names the field. The bounds (docs/experiments.md "Bounds") are what the simulation
//! and the renderer are built and measured for; the originals' smaller phone limits ("max
//! 70", "20 on mobile") are not kept: the frame loop slows down gracefully instead.

use rapier2d::parry::math::Pose;
use rapier2d::parry::query::intersection_test;
use rapier2d::prelude::SharedShape;

use crate::game::{Measure, ParameterDomain, ParameterValue, Scene, Shape, WatchLevel, WinTest};
use crate::rng::{SimRng, Stream};
use crate::Vec2;

use super::format::{Domain, Experiment, Piece, Placement, Setup, Spawn};
use super::{patch, Compiled, ExperimentError};

pub const MAX_ROBOTS: u32 = 1000;
pub const MAX_PIECES: usize = 200;
pub const MAX_WALLS: usize = 200;
pub const MAX_GOALS: usize = 50;
pub const MAX_TIME_LIMIT_S: u32 = 3600;
pub const MAX_LEVELS: u64 = 10_000;
pub const MAX_POLYGON_VERTICES: usize = 16;
pub const MAX_PARTS: usize = 16;
/// Every body's centre lies within this margin of the 20 × 20 field the page draws.
pub const FIELD_MARGIN: f32 = 5.0;
pub const MAX_RADIUS: f32 = 5.0;
pub const MAX_FORCE: f32 = 10_000.0;

fn fail(field: impl Into<String>, message: impl Into<String>) -> Result<(), ExperimentError> {
    Err(ExperimentError::new(field, message))
}

fn is_slug(s: &str) -> bool {
    !s.is_empty()
        && s.len() <= 40
        && s.bytes()
            .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-')
        && !s.starts_with('-')
}

/// The file's own fields, before any setup is laid out.
pub fn experiment(e: &Experiment) -> Result<(), ExperimentError> {
    if e.format != 1 {
        fail("format", format!("this server reads format 1, not {}", e.format))?;
    }
    if !is_slug(&e.name) {
        fail(
            "name",
            format!("{:?} must be 1 to 40 lowercase letters, digits and hyphens", e.name),
        )?;
    }
    if e.title.trim().is_empty() {
        fail("title", "must not be empty")?;
    }
    if e.how_to_play.is_empty() {
        fail("how_to_play", "give the player at least one sentence")?;
    }
    if !(1..=MAX_TIME_LIMIT_S).contains(&e.time_limit_s) {
        fail(
            "time_limit_s",
            format!("must be 1 to {MAX_TIME_LIMIT_S} seconds, not {}", e.time_limit_s),
        )?;
    }
    if let Some(stars) = e.landing_stars {
        if !(1..=10).contains(&stars) {
            fail("landing_stars", format!("must be 1 to 10, not {stars}"))?;
        }
    }
    match &e.parameter.domain {
        Domain::Integers { min, max, step } => {
            if *step == 0 || min > max || (max - min) % step != 0 {
                fail(
                    "parameter.integers",
                    format!(
                        "min {min}, max {max}, step {step}: need step ≥ 1, min ≤ max and max − min a multiple of step"
                    ),
                )?;
            }
            if u64::from((max - min) / step.max(&1)) + 1 > MAX_LEVELS {
                fail("parameter.integers", format!("more than {MAX_LEVELS} levels"))?;
            }
        }
        Domain::Choices(choices) => {
            if choices.is_empty() || choices.len() > 50 {
                fail("parameter.choices", "give 1 to 50 named levels")?;
            }
            for (i, c) in choices.iter().enumerate() {
                if !is_slug(&c.name) {
                    fail(
                        format!("parameter.choices[{i}].name"),
                        format!("{:?} must be lowercase letters, digits and hyphens", c.name),
                    )?;
                }
                if choices[..i].iter().any(|o| o.name == c.name) {
                    fail(
                        format!("parameter.choices[{i}].name"),
                        format!("{:?} is listed twice", c.name),
                    )?;
                }
            }
        }
    }
    for (i, v) in e.variants.iter().enumerate() {
        if !is_slug(&v.name) {
            fail(
                format!("variants[{i}].name"),
                format!("{:?} must be lowercase letters, digits and hyphens", v.name),
            )?;
        }
        if e.variants[..i].iter().any(|o| o.name == v.name) {
            fail(format!("variants[{i}].name"), format!("{:?} is listed twice", v.name))?;
        }
    }
    Ok(())
}

/// Every variant's setup at every named level (one per variant for integer levels) as JSON,
/// the variant's patch and then the level's applied, with where each came from.
fn patched(e: &Experiment) -> Vec<Vec<(String, serde_json::Value)>> {
    let no_patch = serde_json::Value::Null;
    let variant_patches: Vec<(String, &serde_json::Value)> = if e.variants.is_empty() {
        vec![(String::new(), &no_patch)]
    } else {
        e.variants
            .iter()
            .map(|v| (format!(" (variant {})", v.name), &v.patch))
            .collect()
    };
    let level_patches: Vec<(String, &serde_json::Value)> = match &e.parameter.domain {
        Domain::Integers { .. } => vec![(String::new(), &no_patch)],
        Domain::Choices(choices) => choices
            .iter()
            .map(|c| (format!(" (level {})", c.name), &c.patch))
            .collect(),
    };
    variant_patches
        .iter()
        .map(|(vname, vpatch)| {
            level_patches
                .iter()
                .map(|(lname, lpatch)| {
                    let mut value = e.setup.clone();
                    patch::merge(&mut value, vpatch);
                    patch::merge(&mut value, lpatch);
                    (format!("{vname}{lname}"), value)
                })
                .collect()
        })
        .collect()
}

/// [`patched`] without the labels, for a source already checked.
pub fn patched_setups(e: &Experiment) -> Vec<Vec<serde_json::Value>> {
    patched(e)
        .into_iter()
        .map(|row| row.into_iter().map(|(_, v)| v).collect())
        .collect()
}

/// Every variant's setup at every named level, parsed, each error naming its field and the
/// variant and level whose patches made it.
pub fn setups(e: &Experiment) -> Result<Vec<Vec<Setup>>, ExperimentError> {
    patched(e)
        .into_iter()
        .map(|row| {
            row.into_iter()
                .map(|(at, value)| {
                    serde_path_to_error::deserialize(value).map_err(|err| {
                        let path = err.path().to_string();
                        let field = if path == "." {
                            "setup".to_owned()
                        } else {
                            format!("setup.{path}")
                        };
                        let mut message = err.inner().to_string();
                        if message.contains("expected map with a single key") {
                            message.push_str(
                                " (a patch that changes a value's kind must remove the old kind with null, \
                                 as in {\"keys\": null, \"pointer\": {…}})",
                            );
                        }
                        ExperimentError::new(format!("{field}{at}"), message)
                    })
                })
                .collect()
        })
        .collect()
}

/// The levels a check lays out: every named level; of integers the two ends and three
/// between.
pub fn sampled_levels(domain: &ParameterDomain) -> Vec<ParameterValue> {
    let levels = domain.levels();
    if levels.len() <= 5 || matches!(domain, ParameterDomain::Choice(_)) {
        return levels;
    }
    let last = levels.len() - 1;
    let mut picks: Vec<usize> = vec![0, last / 4, last / 2, 3 * last / 4, last];
    picks.dedup();
    picks.into_iter().map(|i| levels[i].clone()).collect()
}

/// Lays out every variant at the sampled levels of `domain` (the experiment's) and seeds
/// and checks each scene.
pub fn sampled_scenes(compiled: &Compiled, domain: &ParameterDomain) -> Result<(), ExperimentError> {
    let e = &compiled.experiment;
    let input_kind = std::mem::discriminant(&compiled.input_kind());
    if let Some(c) = &e.automatic_controller {
        if !(1..=MAX_ROBOTS).contains(&c.max_robots) {
            fail(
                "automatic_controller.max_robots",
                format!("must be 1 to {MAX_ROBOTS}, not {}", c.max_robots),
            )?;
        }
        let fits = match (c.level, domain) {
            (None, _) => true,
            (Some(WatchLevel::Robots | WatchLevel::Noise), ParameterDomain::Integer { .. }) => true,
            (Some(WatchLevel::View), ParameterDomain::Choice(names)) => names
                .iter()
                .all(|n| crate::visualization::Visualization::from_name(n).is_some()),
            _ => false,
        };
        if !fits {
            fail(
                "automatic_controller.level",
                "robots and noise need integer levels, view needs levels that are views (full-state, convex-hull, mean, mean-variance)",
            )?;
        }
        let level = domain.levels()[0].clone();
        let mut layout = SimRng::new(1, Stream::Layout);
        let drivable = compiled
            .scene(
                &level,
                compiled.variant_names().next().unwrap_or(super::DEFAULT_VARIANT),
                &mut layout,
            )
            .is_ok_and(|s| s.workpieces.len() == 1 && crate::s_maze::SMaze::of_walls(&s.walls).is_some());
        if !drivable {
            fail(
                "automatic_controller",
                "the automatic controller drives an S-maze with one piece to push; this setup is not one",
            )?;
        }
    }
    for variant in compiled.variant_names() {
        for level in sampled_levels(domain) {
            let (setup, at_level) = compiled.setup_at(&level, variant);
            for seed in [1, 2] {
                let mut layout = SimRng::new(seed, Stream::Layout);
                let at = format!(" (variant {variant}, level {level}, seed {seed})");
                let scene = super::build::scene(setup, at_level, &mut layout)
                    .map_err(|e| ExperimentError::new(format!("setup.{}{at}", e.field), e.message))?;
                let in_walls = piece_flags(setup, &scene, |p| p.may_overlap_walls);
                scene_bounds(&scene, &drawn_pieces(setup, &scene), &in_walls, robots_drawn(setup))
                    .map_err(|e| ExperimentError::new(format!("setup.{}{at}", e.field), e.message))?;
                if e.measure == Some(Measure::PercentSaved) && scene.predation.is_none() {
                    fail(
                        format!("measure{at}"),
                        "percent-saved needs a \"predation\" section (robots that can be saved)",
                    )?;
                }
                if std::mem::discriminant(&scene.input) != input_kind {
                    fail(
                        format!("setup.input{at}"),
                        "every variant and level must take the same kind of input (keys or pointer)",
                    )?;
                }
            }
        }
    }
    Ok(())
}

/// Which of a scene's pieces its setup draws at random (in the order the scene lists them).
fn drawn_pieces(setup: &Setup, scene: &Scene) -> Vec<bool> {
    piece_flags(setup, scene, |p| matches!(p.at, Placement::Uniform { .. }))
}

/// `flag` of each of a scene's pieces' setup piece (in the order the scene lists them).
fn piece_flags(setup: &Setup, scene: &Scene, flag: impl Fn(&Piece) -> bool) -> Vec<bool> {
    let mut flags = Vec::with_capacity(scene.workpieces.len());
    for piece in &setup.pieces {
        let count = match &piece.at {
            Placement::Point(_) => 1,
            Placement::Points(ps) => ps.len(),
            Placement::Uniform { count, .. } => *count as usize,
        };
        flags.extend(std::iter::repeat_n(flag(piece), count));
    }
    flags
}

fn robots_drawn(setup: &Setup) -> bool {
    matches!(setup.robots.spawn, Spawn::Uniform(_))
}

fn check_shape(shape: &Shape, field: &str) -> Result<(), ExperimentError> {
    match shape {
        Shape::Circle { radius } => {
            if !(*radius > 0.0 && *radius <= 20.0) {
                fail(
                    field,
                    format!("a circle's radius must be above 0 and at most 20, not {radius}"),
                )?;
            }
        }
        Shape::Rect { half } => {
            if !(half.x > 0.0 && half.y > 0.0 && half.x <= 30.0 && half.y <= 30.0) {
                fail(
                    field,
                    format!("a box's half extents must be above 0 and at most 30, not {half}"),
                )?;
            }
        }
        Shape::Polygon { vertices } => {
            if !(3..=MAX_POLYGON_VERTICES).contains(&vertices.len()) {
                fail(
                    field,
                    format!(
                        "a polygon needs 3 to {MAX_POLYGON_VERTICES} vertices, not {}",
                        vertices.len()
                    ),
                )?;
            }
            if let Some(k) = non_convex_vertex(vertices) {
                fail(
                    field,
                    format!(
                        "the polygon is not convex at vertex {k} ({}); split it into convex parts",
                        vertices[k]
                    ),
                )?;
            }
        }
        Shape::Compound { parts } => {
            if !(1..=MAX_PARTS).contains(&parts.len()) {
                fail(
                    field,
                    format!("a compound needs 1 to {MAX_PARTS} parts, not {}", parts.len()),
                )?;
            }
            for (k, part) in parts.iter().enumerate() {
                check_shape(
                    &Shape::Polygon { vertices: part.clone() },
                    &format!("{field}.compound.parts[{k}]"),
                )?;
            }
        }
    }
    Ok(())
}

/// The first vertex where the polygon turns the other way (or not at all), if any.
pub fn non_convex_vertex(vertices: &[Vec2]) -> Option<usize> {
    let n = vertices.len();
    let turn = |k: usize| {
        let (a, b, c) = (vertices[(k + n - 1) % n], vertices[k], vertices[(k + 1) % n]);
        (b - a).perp_dot(c - b)
    };
    let sign = turn(0).signum();
    (0..n).find(|&k| {
        let t = turn(k);
        t == 0.0 || t.signum() != sign
    })
}

fn view(b: &(SharedShape, Vec2, f32)) -> (&SharedShape, Vec2, f32) {
    (&b.0, b.1, b.2)
}

fn overlaps(a: (&SharedShape, Vec2, f32), b: (&SharedShape, Vec2, f32)) -> bool {
    intersection_test(&Pose::new(a.1, a.2), a.0.as_ref(), &Pose::new(b.1, b.2), b.0.as_ref())
        .map(|r| r.intersecting)
        .unwrap_or(false)
}

fn in_field(p: Vec2) -> bool {
    let (lo, hi) = (-FIELD_MARGIN, 20.0 + FIELD_MARGIN);
    (lo..=hi).contains(&p.x) && (lo..=hi).contains(&p.y)
}

/// The bounds and geometry of one laid-out scene.
/// `may_overlap_walls` marks the pieces whose start is not tested against the walls.
pub fn scene_bounds(
    scene: &Scene,
    drawn: &[bool],
    may_overlap_walls: &[bool],
    robots_drawn: bool,
) -> Result<(), ExperimentError> {
    let n = scene.robots.len();
    if !(1..=MAX_ROBOTS as usize).contains(&n) {
        fail(
            "robots.count",
            format!("{n} robots; an experiment has 1 to {MAX_ROBOTS}"),
        )?;
    }
    if scene.walls.len() > MAX_WALLS {
        fail("walls", format!("{} walls; at most {MAX_WALLS}", scene.walls.len()))?;
    }
    if scene.workpieces.len() > MAX_PIECES {
        fail(
            "pieces",
            format!("{} pieces; at most {MAX_PIECES}", scene.workpieces.len()),
        )?;
    }
    if scene.goals.len() > MAX_GOALS {
        fail("goals", format!("{} goals; at most {MAX_GOALS}", scene.goals.len()))?;
    }
    let robot = &scene.robots[0];
    if !(robot.radius > 0.0 && robot.radius <= MAX_RADIUS) {
        fail(
            "robots.radius",
            format!("must be above 0 and at most {MAX_RADIUS}, not {}", robot.radius),
        )?;
    }
    if !(0.0..=MAX_FORCE).contains(&robot.max_force) {
        fail(
            "robots.force",
            format!("must be 0 to {MAX_FORCE}, not {}", robot.max_force),
        )?;
    }
    if !(0.0..=MAX_FORCE).contains(&scene.noise_max_force) {
        fail(
            "noise",
            format!("must be 0 to {MAX_FORCE}, not {}", scene.noise_max_force),
        )?;
    }
    for (i, w) in scene.walls.iter().enumerate() {
        check_shape(&Shape::Rect { half: w.half }, &format!("walls[{i}]"))?;
        if !in_field(w.center) {
            fail(format!("walls[{i}]"), format!("centre {} is off the field", w.center))?;
        }
    }
    for (i, polygon) in scene.obstacles.iter().enumerate() {
        let field = format!("walls (polygon {i})");
        check_shape(
            &Shape::Polygon {
                vertices: polygon.clone(),
            },
            &field,
        )?;
        if let Some(v) = polygon.iter().find(|v| !in_field(**v)) {
            fail(field, format!("vertex {v} is off the field"))?;
        }
    }
    for (i, p) in scene.workpieces.iter().enumerate() {
        check_shape(&p.shape, &format!("pieces[{i}].shape"))?;
        if !in_field(p.position) {
            fail(format!("pieces[{i}]"), format!("start {} is off the field", p.position))?;
        }
        if !(p.density > 0.0 && p.density <= 1000.0) {
            fail(
                format!("pieces[{i}].density"),
                format!("must be above 0 and at most 1000, not {}", p.density),
            )?;
        }
    }
    for (i, g) in scene.goals.iter().enumerate() {
        check_shape(&g.shape, &format!("goals[{i}].shape"))?;
    }
    for (i, r) in scene.robots.iter().enumerate() {
        if !in_field(r.position) {
            fail(
                "robots.spawn",
                format!("robot {i} starts at {}, off the field", r.position),
            )?;
        }
    }
    win_refs(scene)?;
    predation_refs(scene)?;
    start_overlaps(scene, drawn, may_overlap_walls, robots_drawn)
}

fn predation_refs(scene: &Scene) -> Result<(), ExperimentError> {
    let Some(p) = scene.predation else {
        return Ok(());
    };
    if p.pursuer >= scene.workpieces.len() {
        fail(
            "predation.pursuer",
            format!(
                "piece {} does not exist (the setup has {})",
                p.pursuer,
                scene.workpieces.len()
            ),
        )?;
    }
    for (field, v) in [
        ("predation.force", p.force),
        ("predation.reach", p.reach),
        ("predation.home_radius", p.home_radius),
    ] {
        if !(v > 0.0 && v.is_finite()) {
            fail(field, format!("must be above 0, not {v}"))?;
        }
    }
    if !in_field(p.home_center) {
        fail("predation.home", format!("{} is off the field", p.home_center))?;
    }
    Ok(())
}

fn win_refs(scene: &Scene) -> Result<(), ExperimentError> {
    win_test_refs(scene, &scene.win)
}

fn win_test_refs(scene: &Scene, test: &WinTest) -> Result<(), ExperimentError> {
    let (pieces, goals) = (scene.workpieces.len(), scene.goals.len());
    let piece_exists = |p: usize| {
        if p < pieces {
            Ok(())
        } else {
            fail("win", format!("piece {p} does not exist (the setup has {pieces})"))
        }
    };
    let positive = |d: f32| {
        if d > 0.0 && d.is_finite() {
            Ok(())
        } else {
            fail("win.distance", format!("must be above 0, not {d}"))
        }
    };
    match *test {
        WinTest::PiecesWithin { ref pairs, distance } => {
            if pairs.is_empty() {
                fail("win.pairs", "name at least one pair of pieces")?;
            }
            for &(a, b) in pairs {
                piece_exists(a)?;
                piece_exists(b)?;
            }
            positive(distance)?;
        }
        WinTest::PieceNear { piece, distance, .. } => {
            piece_exists(piece)?;
            positive(distance)?;
        }
        WinTest::AllOf(ref tests) => {
            if tests.is_empty() {
                fail("win.tests", "name at least one test")?;
            }
            for t in tests {
                win_test_refs(scene, t)?;
            }
        }
        WinTest::Never => {}
        WinTest::ObjectInGoal { object, goal } | WinTest::ObjectCentreInGoal { object, goal } => {
            if object >= pieces {
                fail(
                    "win.piece",
                    format!("piece {object} does not exist (the setup has {pieces})"),
                )?;
            }
            if goal >= goals {
                fail(
                    "win.goal",
                    format!("goal {goal} does not exist (the setup has {goals})"),
                )?;
            }
        }
        WinTest::RobotsOnGoals { .. } => {
            if goals == 0 || goals > scene.robots.len() {
                fail(
                    "win",
                    format!(
                        "robots-on-goals needs 1 to {} goals, one per robot at most; the setup has {goals}",
                        scene.robots.len()
                    ),
                )?;
            }
        }
        WinTest::BlocksCoverGoals => {
            if goals == 0 || goals > pieces {
                fail("win", format!("blocks-cover-goals needs at least one goal and a block for each; {goals} goals, {pieces} pieces"))?;
            }
        }
        WinTest::EveryRobotSavedOrCaught => {
            if scene.predation.is_none() {
                fail("win", "every-robot-saved-or-caught needs a \"predation\" section")?;
            }
        }
        WinTest::FoodHome { needed } => {
            if scene.carriers.is_none() {
                fail("win", "items-home needs a \"foraging\" section")?;
            }
            if needed == 0 || needed as usize > pieces {
                fail(
                    "win.needed",
                    format!("must be 1 to the number of items ({pieces}), not {needed}"),
                )?;
            }
        }
    }
    Ok(())
}

/// Bodies at fixed places (pieces at points, robots on a grid) may not start overlapping a
/// wall or a piece. Bodies drawn at random (`drawn` pieces, uniform robots) are kept clear by
/// their region's keep-outs only, as the original's random spawns were (a robot drawn into a
/// wall's edge is pushed out by the physics on the first tick): a check of some seeds cannot
/// promise more. Robots may overlap each other. A piece marked `may_overlap_walls` is not
/// tested against the walls (the journal maze's longer shapes start on its lower bar).
fn start_overlaps(
    scene: &Scene,
    drawn: &[bool],
    may_overlap_walls: &[bool],
    robots_drawn: bool,
) -> Result<(), ExperimentError> {
    // Box walls first, then the static polygons: "wall k" counts the setup's walls so.
    let walls: Vec<(SharedShape, Vec2, f32)> = scene
        .walls
        .iter()
        .map(|w| (SharedShape::cuboid(w.half.x, w.half.y), w.center, 0.0))
        .chain(scene.obstacles.iter().map(|p| {
            let shape = SharedShape::convex_hull(p).expect("a checked obstacle is convex");
            (shape, Vec2::ZERO, 0.0)
        }))
        .collect();
    let pieces: Vec<(SharedShape, Vec2, f32)> = scene
        .workpieces
        .iter()
        .map(|p| (crate::sim::collision_shape(&p.shape), p.position, p.angle))
        .collect();
    for (i, p) in pieces.iter().enumerate() {
        if drawn[i] {
            continue;
        }
        if let Some(w) = walls
            .iter()
            .position(|w| !may_overlap_walls[i] && overlaps(view(p), view(w)))
        {
            fail(format!("pieces[{i}]"), format!("starts overlapping wall {w}"))?;
        }
        if let Some(j) = (0..i).find(|&j| overlaps(view(p), view(&pieces[j]))) {
            fail(format!("pieces[{i}]"), format!("starts overlapping piece {j}"))?;
        }
    }
    if robots_drawn {
        return Ok(());
    }
    for (i, r) in scene.robots.iter().enumerate() {
        let ball = SharedShape::ball(r.radius);
        let me = (&ball, r.position, 0.0);
        if let Some(w) = walls.iter().position(|w| overlaps(me, view(w))) {
            fail(
                "robots.spawn",
                format!("robot {i} at {} starts overlapping wall {w}", r.position),
            )?;
        }
        if let Some(p) = pieces.iter().position(|p| overlaps(me, view(p))) {
            fail(
                "robots.spawn",
                format!("robot {i} at {} starts overlapping piece {p}", r.position),
            )?;
        }
    }
    Ok(())
}
