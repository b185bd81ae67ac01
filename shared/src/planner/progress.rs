//! How far a simulation is from its win, per win test: the number the search makes small.
//! `object-in-goal`: the object's geodesic distance to the goal around the walls, and the
//! swarm's distance from behind it; `robots-on-goals`: the distances of a greedy matching of
//! robots to goals; `blocks-cover-goals`: the same for blocks, and the swarm behind the
//! first block not yet home; `items-home`: the food still needed and the swarm's tour to
//! pick it up and bring it home; `pieces-within`, `piece-near`: the distances still to close;
//! `all-of`: the sum; predation: the robots still in the field and their way home.

use crate::game::{Scene, WinTest};
use crate::sim::Simulation;
use crate::Vec2;

use super::approach::Approach;
use super::fit::Fit;
use super::food::Food;
use super::grid::{len, DistanceField, Free};

/// How much a unit of the swarm's distance from where it should push costs, against a unit
/// of the object's progress (0.15, as the S-maze's hand-tuned planner had it).
const SWARM_WEIGHT: f32 = 0.15;
/// How far behind an object the swarm is best placed.
const BEHIND: f32 = 2.0;
/// What a goal already won is worth, in units of distance.
const DONE: f32 = 10.0;
/// How much the tests of an `all-of` after the first not passed count (the hand-tuned
/// assembly-and-delivery planner's weight of the delivery, 0.3).
const LATER: f32 = 0.3;

/// The progress measure of one scene's win test.
#[derive(Clone, Debug)]
pub struct Progress {
    test: Test,
}

#[derive(Clone, Debug)]
enum Test {
    Never,
    /// An object to a goal; `field`: the geodesic distance to the goal's centre.
    Object {
        object: usize,
        field: DistanceField,
    },
    Robots {
        fields: Vec<DistanceField>,
        goals: Vec<Vec2>,
        capture: f32,
    },
    /// `order`: the goals in the order they are filled, nearest a wall first (a goal
    /// covered in front of another walls that one in).
    Blocks {
        fields: Vec<DistanceField>,
        order: Vec<usize>,
        approach: Approach,
    },
    Food(Food),
    /// `fit`: the pairs' contacts, each a way around the anchor into the fit.
    Pairs {
        fit: Fit,
        distance: f32,
    },
    Near {
        piece: usize,
        field: DistanceField,
        distance: f32,
        /// Within an `all-of` that also fits the piece to others: the robots' way round the
        /// body (the assembled pair) to behind it, instead of the swarm mean's distance.
        approach: Option<Approach>,
    },
    /// Each part's win test (whether it is passed is the simulation's own rule) and measure.
    All(Vec<(WinTest, Test)>),
    Prey {
        field: DistanceField,
    },
}

impl Progress {
    pub fn of(scene: &Scene) -> Self {
        let object_free = |i: usize| {
            let reach = scene.workpieces.get(i).map_or(0.3, |w| w.shape.reach());
            Free::of(scene, 0.5 * reach)
        };
        let robot_free = Free::of(scene, scene.robots.first().map_or(0.1, |r| r.radius));
        Self {
            test: Self::test(scene, &scene.win, &object_free, &robot_free),
        }
    }

    fn test(scene: &Scene, win: &WinTest, object_free: &dyn Fn(usize) -> Free, robot_free: &Free) -> Test {
        let goal = |g: usize| scene.goals.get(g).map_or(Vec2::new(10.0, 10.0), |g| g.position);
        match win {
            WinTest::Never => Test::Never,
            WinTest::ObjectInGoal { object, goal: g } | WinTest::ObjectCentreInGoal { object, goal: g } => {
                Test::Object {
                    object: *object,
                    field: DistanceField::to(goal(*g), &object_free(*object)),
                }
            }
            WinTest::RobotsOnGoals { capture_radius } => Test::Robots {
                fields: scene
                    .goals
                    .iter()
                    .map(|g| DistanceField::to(g.position, robot_free))
                    .collect(),
                goals: scene.goals.iter().map(|g| g.position).collect(),
                capture: *capture_radius,
            },
            WinTest::BlocksCoverGoals => {
                let free = object_free(0);
                let clearance: Vec<f32> = scene.goals.iter().map(|g| wall_clearance(scene, g.position)).collect();
                let mut order: Vec<usize> = (0..scene.goals.len()).collect();
                order.sort_by(|&a, &b| clearance[a].total_cmp(&clearance[b]).then(a.cmp(&b)));
                let reach = scene.workpieces.first().map_or(0.5, |w| w.shape.reach());
                let radius = scene.robots.first().map_or(0.1, |r| r.radius);
                Test::Blocks {
                    fields: scene
                        .goals
                        .iter()
                        .map(|g| DistanceField::to(g.position, &free))
                        .collect(),
                    order,
                    approach: Approach::new(robot_free.clone(), reach + radius),
                }
            }
            WinTest::FoodHome { needed } => Test::Food(Food::new(scene, *needed, robot_free)),
            WinTest::PiecesWithin { pairs, distance } => Test::Pairs {
                fit: Fit::new(scene, pairs),
                distance: *distance,
            },
            WinTest::PieceNear { piece, point, distance } => Test::Near {
                piece: *piece,
                field: DistanceField::to(*point, &object_free(*piece)),
                distance: *distance,
                approach: None,
            },
            WinTest::AllOf(tests) => {
                let fitted: Vec<usize> = tests
                    .iter()
                    .flat_map(|t| match t {
                        WinTest::PiecesWithin { pairs, .. } => pairs.iter().flat_map(|&(a, b)| [a, b]).collect(),
                        _ => Vec::new(),
                    })
                    .collect();
                let radius = scene.robots.first().map_or(0.1, |r| r.radius);
                let part = |t: &WinTest| match Self::test(scene, t, object_free, robot_free) {
                    // A piece the all-of also fits to others is pushed as the assembled body.
                    Test::Near {
                        piece, field, distance, ..
                    } if fitted.contains(&piece) => Test::Near {
                        piece,
                        field,
                        distance,
                        approach: Some(Approach::new(
                            robot_free.clone(),
                            scene.workpieces[piece].shape.reach() + radius,
                        )),
                    },
                    test => test,
                };
                Test::All(tests.iter().map(|t| (t.clone(), part(t))).collect())
            }
            WinTest::EveryRobotSavedOrCaught => {
                let home = scene.predation.map_or(Vec2::new(10.0, 10.0), |p| p.home_center);
                Test::Prey {
                    field: DistanceField::to(home, robot_free),
                }
            }
        }
    }

    /// The distance still to go: 0 or less once won, the smaller the better.
    pub fn cost(&self, sim: &Simulation) -> f32 {
        if sim.is_won() {
            return f32::NEG_INFINITY;
        }
        cost(&self.test, sim)
    }
}

fn mean(sim: &Simulation) -> Vec2 {
    sim.swarm_moments().map_or(Vec2::ZERO, |m| m.mean)
}

/// The object's way to go along `field`, and the swarm's from behind it: the mean's straight
/// distance, or with `approach` the robots' mean way round the walls and the body.
fn push(sim: &Simulation, at: Vec2, field: &DistanceField, approach: Option<&Approach>) -> f32 {
    let behind = at - field.downhill(at) * BEHIND;
    let swarm = match approach {
        Some(approach) => approach.mean_way(sim, behind, at),
        None => len(mean(sim) - behind),
    };
    field.at(at) + SWARM_WEIGHT * swarm
}

fn cost(test: &Test, sim: &Simulation) -> f32 {
    match test {
        Test::Never => 0.0,
        Test::Object { object, field } => push(sim, sim.workpiece_pose(*object).0, field, None),
        Test::Robots { fields, goals, capture } => {
            let robots: Vec<Vec2> = sim.robot_positions();
            let pairs = greedy(fields.len(), robots.len(), |g, r| fields[g].at(robots[r]));
            let reach: f32 = pairs.iter().map(|&(_, _, d)| (d - 0.5 * capture).max(0.0)).sum();
            reach + SHAPE_WEIGHT * shape_error(goals, &robots)
        }
        Test::Blocks {
            fields,
            order,
            approach,
        } => {
            // One stage at a time: every goal not covered costs DONE (so a placed block knocked
            // off costs more than any push gains), and only the first of them in `order`
            // counts its nearest free block's way there and the swarm's from behind it.
            let cover = sim.block_cover();
            let open: Vec<usize> = order.iter().copied().filter(|&g| !cover.goals[g]).collect();
            let mut total = DONE * open.len() as f32;
            let Some(&g) = open.first() else {
                return total;
            };
            let nearest = (0..sim.scene().workpieces.len())
                .filter(|&b| !cover.robots[b])
                .map(|b| {
                    let at = sim.workpiece_pose(b).0;
                    (fields[g].at(at), at)
                })
                .min_by(|a, b| a.0.total_cmp(&b.0));
            if let Some((_, at)) = nearest {
                total += push(sim, at, &fields[g], Some(approach));
            }
            total
        }
        Test::Food(food) => food.cost(sim),
        Test::Pairs { fit, distance } => {
            let mut total = 0.0;
            let mut first = None;
            for c in &fit.contacts {
                let s = fit.state(c, sim);
                let gap = (s.gap - 0.9 * distance).max(0.0);
                if gap > 0.0 && first.is_none() {
                    first = Some((c.mover, s.downhill));
                }
                total += gap + fit.in_the_way(&s);
            }
            if let Some((m, way)) = first {
                let pm = sim.workpiece_pose(m).0;
                total += SWARM_WEIGHT * len(mean(sim) - (pm - way * BEHIND));
            }
            total
        }
        Test::Near {
            piece,
            field,
            distance,
            approach,
        } => (push(sim, sim.workpiece_pose(*piece).0, field, approach.as_ref()) - 0.9 * distance).max(0.0),
        Test::All(tests) => {
            // In order: each test not yet passed costs DONE (so a pair assembled and pulled
            // apart again costs more than the push gained), and those after the first not
            // passed count LATER of their measure (the goal pulls the pieces a little while
            // they are put together).
            let mut total = 0.0;
            let mut open = false;
            for (win, t) in tests {
                let c = cost(t, sim);
                total += if open { LATER * c } else { c };
                if !sim.passes(win) {
                    total += DONE;
                    open = true;
                }
            }
            total
        }
        Test::Prey { field, .. } => {
            let present: Vec<usize> = (0..sim.robot_count()).filter(|&i| sim.robot_present(i)).collect();
            present.iter().map(|&i| DONE + field.at(sim.robot_position(i))).sum()
        }
    }
}

/// How far a point is from the nearest wall box (0 inside one).
fn wall_clearance(scene: &Scene, p: Vec2) -> f32 {
    scene.walls.iter().map(|w| w.gap(p)).fold(f32::INFINITY, f32::min)
}

/// How much the swarm's shape counts against the goals' (robot positioning): one global
/// input moves every robot alike, so only the walls change their arrangement, and the
/// search must see that as progress.
const SHAPE_WEIGHT: f32 = 6.0;

/// How far the robots' arrangement about their mean is from the goals' about theirs: the
/// offsets of a greedy matching of the two, summed (the robots nearest the goals' mean, as
/// many as there are goals).
fn shape_error(goals: &[Vec2], robots: &[Vec2]) -> f32 {
    if goals.len() < 2 || robots.len() < goals.len() {
        return 0.0;
    }
    let centre = |ps: &[Vec2]| ps.iter().fold(Vec2::ZERO, |a, p| a + *p) / ps.len() as f32;
    let (gc, rc) = (centre(goals), centre(robots));
    let pairs = greedy(
        goals.len(),
        robots.len(),
        |g, r| len((goals[g] - gc) - (robots[r] - rc)),
    );
    pairs.iter().map(|&(_, _, d)| d).sum()
}

/// Goals matched to items by increasing distance, each once: (goal, item, distance).
fn greedy(goals: usize, items: usize, d: impl Fn(usize, usize) -> f32) -> Vec<(usize, usize, f32)> {
    let mut all: Vec<(f32, usize, usize)> = (0..goals)
        .flat_map(|g| (0..items).map(move |i| (g, i)))
        .map(|(g, i)| (d(g, i), g, i))
        .collect();
    all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let (mut goal_used, mut item_used) = (vec![false; goals], vec![false; items]);
    let mut out = Vec::new();
    for (dist, g, i) in all {
        if !goal_used[g] && !item_used[i] {
            goal_used[g] = true;
            item_used[i] = true;
            out.push((g, i, dist));
        }
    }
    out
}
