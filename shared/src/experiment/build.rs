//! A setup, at one level, laid out as the simulation's [`Scene`]. Draws come from the seed's
//! layout stream in a fixed order: the robots, then the pieces in file order.

use crate::dynamics::OBJECT_DAMPING_BOX2D;
use crate::game::{Carriers, Goal, InputModel, Material, Materials, Robot, Scene, Shape, Wall, WinTest, Workpiece};
use crate::mouse::MouseController;
use crate::rng::SimRng;
use crate::visualization::Visualization;
use crate::Vec2;

use super::format::{Input, Keepout, Placement, Region, Setup, ShapeSpec, Spawn, WallSpec, Win};
use super::quantity::Quantity;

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
    }
}

/// A uniform draw over the region, again while it falls in a keep-out.
fn draw(region: &Region, walls: &[Wall], layout: &mut SimRng, field: &str) -> Result<Vec2, SetupError> {
    for _ in 0..MAX_DRAWS {
        let p = Vec2::new(
            layout.range_f32(region.min[0], region.max[0]),
            layout.range_f32(region.min[1], region.max[1]),
        );
        let kept_out = region.clear_of.iter().any(|k| match k {
            Keepout::Box { min, max } => min[0] < p.x && p.x < max[0] && min[1] < p.y && p.y < max[1],
            Keepout::Disc { center, radius } => (p - vec(*center)).length() < *radius,
        });
        let on_a_wall = region.clear_of_walls.is_some_and(|margin| {
            walls
                .iter()
                .any(|w| (p.x - w.center.x).abs() < w.half.x + margin && (p.y - w.center.y).abs() < w.half.y + margin)
        });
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
    let robots = &setup.robots;
    let count = whole(&robots.count, "robots.count", &names)?;
    names.push(("n", count as f32));
    let radius = eval(&robots.radius, "robots.radius", &names)?;
    names.push(("r", radius));
    let force = eval(&robots.force, "robots.force", &names)?;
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
        Spawn::Uniform(region) => (0..count)
            .map(|_| draw(region, &walls, layout, "robots.spawn.uniform"))
            .collect::<Result<_, _>>()?,
    };
    names.push(("force", force));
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
            Placement::Uniform { count, region } => (0..*count)
                .map(|_| draw(region, &walls, layout, &format!("{field}.at.uniform")))
                .collect::<Result<_, _>>()?,
        };
        workpieces.extend(points.into_iter().map(|position| Workpiece {
            shape: shape(&piece.shape),
            position,
            angle: piece.angle,
            density: piece.density,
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
        obstacles: obstacles(setup),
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
        visualization,
        materials,
    })
}
