//! A setup, at one level, laid out as the simulation's [`Scene`]. Draws come from the seed's
//! layout stream in a fixed order: the robots, then the pieces in file order.

use crate::dynamics::OBJECT_DAMPING_BOX2D;
use crate::game::{
    Carriers, Goal, InputModel, Material, Materials, Predation, Robot, Scene, Shape, Wall, WinTest, Workpiece,
};
use crate::mouse::MouseController;
use crate::rng::SimRng;
use crate::visualization::Visualization;
use crate::Vec2;

use super::format::{Input, Keepout, Placement, Region, Setup, ShapeSpec, Spawn, WallSpec, Win};
use super::quantity::Quantity;

/// How far the pursuer sees when the file does not say (farther than the field's diagonal,
/// as in the original).
const DEFAULT_REACH: f32 = 50.0;

/// Draws for one point before a region is declared too crowded to place it.
const MAX_DRAWS: u32 = 10_000;

/// A setup that cannot be laid out at some level; `field` is the setup's path.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SetupError {
    pub field: String,
    pub message: String,
}

fn err(field: &str, message: impl Into<String>) -> SetupError {
    SetupError {
        field: field.to_owned(),
        message: message.into(),
    }
}

fn eval(q: &Quantity, field: &str, bindings: &[(&str, f32)]) -> Result<f32, SetupError> {
    let v = q.eval(bindings).map_err(|e| err(field, e.0))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(err(field, format!("evaluates to {v}")))
    }
}

fn whole(q: &Quantity, field: &str, bindings: &[(&str, f32)]) -> Result<u32, SetupError> {
    let v = eval(q, field, bindings)?;
    if v < 0.0 || v.fract() != 0.0 || v > u32::MAX as f32 {
        return Err(err(field, format!("must be a whole number, not {v}")));
    }
    Ok(v as u32)
}

pub fn vec(p: [f32; 2]) -> Vec2 {
    Vec2::new(p[0], p[1])
}

pub fn shape(spec: &ShapeSpec) -> Shape {
    match spec {
        ShapeSpec::Circle { radius } => Shape::Circle { radius: *radius },
        ShapeSpec::Box { half } => Shape::Rect { half: vec(*half) },
        ShapeSpec::Polygon { vertices } => Shape::Polygon {
            vertices: vertices.iter().copied().map(vec).collect(),
        },
        ShapeSpec::RegularPolygon { sides, radius } => Shape::regular_polygon(*sides, *radius),
        ShapeSpec::Compound { parts } => Shape::Compound {
            parts: parts.iter().map(|p| p.iter().copied().map(vec).collect()).collect(),
        },
    }
}

/// The largest factor a piece's `scale` may be.
const MAX_SCALE: f32 = 100.0;

/// `shape` with every length times `s` about the body's origin.
fn scaled(shape: Shape, s: f32) -> Shape {
    let times = |vertices: Vec<Vec2>| vertices.into_iter().map(|v| v * s).collect();
    match shape {
        Shape::Circle { radius } => Shape::Circle { radius: radius * s },
        Shape::Rect { half } => Shape::Rect { half: half * s },
        Shape::Polygon { vertices } => Shape::Polygon {
            vertices: times(vertices),
        },
        Shape::Compound { parts } => Shape::Compound {
            parts: parts.into_iter().map(times).collect(),
        },
    }
}

fn walls(setup: &Setup) -> Vec<Wall> {
    setup
        .walls
        .iter()
        .filter_map(|w| match w {
            WallSpec::Box { center, half } => Some(Wall {
                center: vec(*center),
                half: vec(*half),
            }),
            WallSpec::Polygon { .. } => None,
        })
        .collect()
}

/// The static convex polygons among the walls, in world coordinates.
fn obstacles(setup: &Setup) -> Vec<Vec<Vec2>> {
    setup
        .walls
        .iter()
        .filter_map(|w| match w {
            WallSpec::Polygon { vertices } => Some(vertices.iter().copied().map(vec).collect()),
            WallSpec::Box { .. } => None,
        })
        .collect()
}

fn win(w: &Win) -> WinTest {
    match w {
        Win::Never => WinTest::Never,
        Win::ObjectInGoal { piece, goal } => WinTest::ObjectInGoal {
            object: *piece,
            goal: *goal,
        },
        Win::ObjectCentreInGoal { piece, goal } => WinTest::ObjectCentreInGoal {
            object: *piece,
            goal: *goal,
        },
        Win::RobotsOnGoals { capture_radius } => WinTest::RobotsOnGoals {
            capture_radius: *capture_radius,
        },
        Win::BlocksCoverGoals => WinTest::BlocksCoverGoals,
        Win::ItemsHome { needed } => WinTest::FoodHome { needed: *needed },
        Win::PiecesWithin { pairs, distance } => WinTest::PiecesWithin {
            pairs: pairs.iter().map(|[a, b]| (*a, *b)).collect(),
            distance: *distance,
        },
        Win::PieceNear { piece, point, distance } => WinTest::PieceNear {
            piece: *piece,
            point: vec(*point),
            distance: *distance,
        },
        Win::AllOf { tests } => WinTest::AllOf(tests.iter().map(win).collect()),
        Win::EveryRobotSavedOrCaught => WinTest::EveryRobotSavedOrCaught,
    }
}

/// A keep-out at one level, its numbers evaluated.
enum Keptout {
    Box { min: Vec2, max: Vec2 },
    Disc { center: Vec2, radius: f32 },
}

/// The region's keep-outs at the level of `names`; `field` is the region's path.
fn keepouts(region: &Region, names: &[(&str, f32)], field: &str) -> Result<Vec<Keptout>, SetupError> {
    region
        .clear_of
        .iter()
        .enumerate()
        .map(|(k, keepout)| match keepout {
            Keepout::Box { min, max } => Ok(Keptout::Box {
                min: vec(*min),
                max: vec(*max),
            }),
            Keepout::Disc { center, radius } => {
                let at = format!("{field}.clear_of[{k}].disc");
                Ok(Keptout::Disc {
                    center: Vec2::new(
                        eval(&center[0], &format!("{at}.center[0]"), names)?,
                        eval(&center[1], &format!("{at}.center[1]"), names)?,
                    ),
                    radius: eval(radius, &format!("{at}.radius"), names)?,
                })
            }
        })
        .collect()
}

/// The static bodies a draw keeps `clear_of_walls` from: the boxes and the polygons.
struct Statics<'a> {
    boxes: &'a [Wall],
    polygons: &'a [Vec<Vec2>],
}

impl Statics<'_> {
    /// Whether `p` is within `margin` of a static body (inside one included).
    fn near(&self, p: Vec2, margin: f32) -> bool {
        self.boxes
            .iter()
            .any(|w| (p.x - w.center.x).abs() < w.half.x + margin && (p.y - w.center.y).abs() < w.half.y + margin)
            || self.polygons.iter().any(|v| distance_to_convex(p, v) < margin)
    }
}

/// Distance from `p` to a convex polygon (0 inside), whichever way its vertices turn.
fn distance_to_convex(p: Vec2, vertices: &[Vec2]) -> f32 {
    let (mut nearest, mut left, mut right) = (f32::INFINITY, true, true);
    for (k, &a) in vertices.iter().enumerate() {
        let b = vertices[(k + 1) % vertices.len()];
        let (edge, to_p) = (b - a, p - a);
        let t = (to_p.dot(edge) / edge.length_squared()).clamp(0.0, 1.0);
        nearest = nearest.min((to_p - edge * t).length());
        let side = edge.perp_dot(to_p);
        left &= side >= 0.0;
        right &= side <= 0.0;
    }
    if left || right {
        0.0
    } else {
        nearest
    }
}

/// `count` uniform draws over the region, each again while it falls in a keep-out.
fn draws(
    count: u32,
    region: &Region,
    walls: &Statics,
    names: &[(&str, f32)],
    layout: &mut SimRng,
    field: &str,
) -> Result<Vec<Vec2>, SetupError> {
    let keepouts = keepouts(region, names, field)?;
    (0..count)
        .map(|_| draw(region, &keepouts, walls, layout, field))
        .collect()
}

/// A uniform draw over the region, again while it falls in a keep-out.
fn draw(
    region: &Region,
    keepouts: &[Keptout],
    walls: &Statics,
    layout: &mut SimRng,
    field: &str,
) -> Result<Vec2, SetupError> {
    for _ in 0..MAX_DRAWS {
        let p = Vec2::new(
            layout.range_f32(region.min[0], region.max[0]),
            layout.range_f32(region.min[1], region.max[1]),
        );
        let kept_out = keepouts.iter().any(|k| match *k {
            Keptout::Box { min, max } => min.x < p.x && p.x < max.x && min.y < p.y && p.y < max.y,
            Keptout::Disc { center, radius } => (p - center).length() < radius,
        });
        let on_a_wall = region.clear_of_walls.is_some_and(|margin| walls.near(p, margin));
        if !kept_out && !on_a_wall {
            return Ok(p);
        }
    }
    Err(err(
        field,
        format!("no free point found in {MAX_DRAWS} draws: the region is too crowded by its keep-outs"),
    ))
}

/// The scene of a setup at `level` (an integer level; `None` for named levels).
pub fn scene(setup: &Setup, level: Option<u32>, layout: &mut SimRng) -> Result<Scene, SetupError> {
    let mut names: Vec<(&str, f32)> = Vec::with_capacity(8);
    if let Some(level) = level {
        names.push(("level", level as f32));
    }
    let walls = walls(setup);
    let polygons = obstacles(setup);
    let statics = Statics {
        boxes: &walls,
        polygons: &polygons,
    };
    let robots = &setup.robots;
    let count = whole(&robots.count, "robots.count", &names)?;
    names.push(("n", count as f32));
    let radius = eval(&robots.radius, "robots.radius", &names)?;
    names.push(("r", radius));
    let force = eval(&robots.force, "robots.force", &names)?;
    names.push(("force", force));
    let positions = match &robots.spawn {
        Spawn::Grid { per_row, x, y } => {
            let per_row = whole(per_row, "robots.spawn.grid.per_row", &names)?.max(1);
            let base = names.len();
            let mut out = Vec::with_capacity(count as usize);
            for i in 0..count {
                names.truncate(base);
                names.extend([
                    ("i", i as f32),
                    ("col", (i % per_row) as f32),
                    ("row", (i / per_row) as f32),
                ]);
                out.push(Vec2::new(
                    eval(x, "robots.spawn.grid.x", &names)?,
                    eval(y, "robots.spawn.grid.y", &names)?,
                ));
            }
            names.truncate(base);
            out
        }
        Spawn::Uniform(region) => draws(count, region, &statics, &names, layout, "robots.spawn.uniform")?,
    };
    let noise = match &setup.noise {
        Some(q) => eval(q, "noise", &names)?,
        None => 0.0,
    };

    let mut workpieces = Vec::new();
    for (k, piece) in setup.pieces.iter().enumerate() {
        let field = format!("pieces[{k}]");
        let points = match &piece.at {
            Placement::Point(p) => vec![vec(*p)],
            Placement::Points(ps) => ps.iter().copied().map(vec).collect(),
            Placement::Uniform { count, region } => {
                draws(*count, region, &statics, &names, layout, &format!("{field}.at.uniform"))?
            }
        };
        let density = eval(&piece.density, &format!("{field}.density"), &names)?;
        let form = match &piece.scale {
            None => shape(&piece.shape),
            Some(q) => {
                let s = eval(q, &format!("{field}.scale"), &names)?;
                if !(s > 0.0 && s <= MAX_SCALE) {
                    return Err(err(
                        &format!("{field}.scale"),
                        format!("must be above 0 and at most {MAX_SCALE}, not {s}"),
                    ));
                }
                scaled(shape(&piece.shape), s)
            }
        };
        workpieces.extend(points.into_iter().map(|position| Workpiece {
            shape: form.clone(),
            position,
            angle: piece.angle,
            density,
            damping_box2d: piece.damping.unwrap_or(OBJECT_DAMPING_BOX2D),
        }));
    }

    let mut goals: Vec<Goal> = setup
        .goals
        .iter()
        .map(|g| Goal {
            shape: shape(&g.shape),
            position: vec(g.at),
        })
        .collect();
    if let Some(q) = &setup.goal_count {
        let k = whole(q, "goal_count", &names)? as usize;
        if k > goals.len() {
            return Err(err(
                "goal_count",
                format!("asks for {k} goals; the setup lists {}", goals.len()),
            ));
        }
        goals.truncate(k);
    }

    let input = match &setup.input {
        Input::Keys { ramp_ticks } => InputModel::Keyboard {
            ramp_ticks: *ramp_ticks,
        },
        Input::Pointer { law } => InputModel::Mouse {
            controller: MouseController::from_name(law).ok_or_else(|| {
                err(
                    "input.pointer.law",
                    format!("unknown law {law:?} (known: {})", MouseController::NAMES.join(", ")),
                )
            })?,
        },
    };
    let visualization = Visualization::from_name(&setup.visualization).ok_or_else(|| {
        err(
            "visualization",
            format!(
                "unknown view {:?} (known: {})",
                setup.visualization,
                Visualization::NAMES.join(", ")
            ),
        )
    })?;
    let win = win(&setup.win);
    let carriers = setup.foraging.as_ref().map(|f| Carriers {
        home_center: vec(f.home),
        home_radius: f.home_radius,
        growth: f.growth,
    });
    let materials = match &setup.materials {
        None => Materials::SWARMCONTROL,
        Some(m) => {
            let material = |s: super::format::MaterialSpec| Material {
                friction: s.friction,
                restitution: s.restitution,
            };
            Materials {
                robot_density: m.robot_density,
                robot_damping_box2d: m.robot_damping,
                robot: material(m.robot),
                wall: material(m.wall),
                workpiece: material(m.piece),
                box2d_mixing: m.box2d_mixing,
            }
        }
    };
    Ok(Scene {
        obstacles: polygons,
        walls,
        robots: positions
            .into_iter()
            .map(|position| Robot {
                position,
                radius,
                max_force: force,
            })
            .collect(),
        workpieces,
        goals,
        input,
        noise_max_force: noise,
        win,
        carriers,
        predation: setup.predation.as_ref().map(|p| Predation {
            pursuer: p.pursuer,
            force: p.force,
            reach: p.reach.unwrap_or(DEFAULT_REACH),
            home_center: vec(p.home),
            home_radius: p.home_radius,
        }),
        visualization,
        materials,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_keep_clear_of_static_polygons_as_of_boxes() {
        // A triangle, given clockwise on screen and counter-clockwise: both ways are convex.
        let triangle = vec![Vec2::new(5.0, 5.0), Vec2::new(10.0, 5.0), Vec2::new(5.0, 10.0)];
        let reversed: Vec<Vec2> = triangle.iter().rev().copied().collect();
        for t in [&triangle, &reversed] {
            assert_eq!(distance_to_convex(Vec2::new(6.0, 6.0), t), 0.0, "inside");
            assert!(
                (distance_to_convex(Vec2::new(7.0, 4.0), t) - 1.0).abs() < 1e-6,
                "above an edge"
            );
            assert!(
                (distance_to_convex(Vec2::new(4.0, 4.0), t) - 2f32.sqrt()).abs() < 1e-6,
                "off a corner"
            );
        }
        let statics = Statics {
            boxes: &[],
            polygons: &[triangle],
        };
        assert!(statics.near(Vec2::new(7.0, 4.5), 0.6));
        assert!(!statics.near(Vec2::new(7.0, 4.0), 0.6));
    }
}
