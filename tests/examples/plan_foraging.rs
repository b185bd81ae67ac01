//! Plays "Foraging" with the attractive mouse controller by feedback, the way a person
//! would: hold the pointer a little ahead of the clump on the shortest way (around the maze
//! walls) to the nearest food still lying in the field, and take the clump home when enough
//! robots carry food. Prints the won trial record as JSON on stdout; progress on stderr.
//! `cargo run --release -p swarm-tests --example plan_foraging -- [controller] [seed]`
//! (the fixture tests/fixtures/won-foraging-attractive.json is `-- attractive 1`).

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use swarm_core::game::{ParameterValue, Scene, WinTest};
use swarm_core::games::foraging;
use swarm_core::input::{ControlInput, InputLog};
use swarm_core::sim::Simulation;
use swarm_core::Vec2;
use swarm_tests::planning::print_won_record;

/// How long the pointer waits for a carrier that lags behind on the way home.
const STRAGGLER_TICKS: u32 = 240;
/// Grid cells per unit of the distance fields.
const CELLS: usize = 4;
const SIDE: usize = 20 * CELLS;
/// Clearance from walls the clump's path keeps (a robot's radius and some).
const CLEARANCE: f32 = 0.7;
/// Clearance below which the way costs more.
const MIDDLE: f32 = 2.5;
/// How far ahead of the clump the pointer may get before it waits for it.
const LEAD: f32 = 2.0;
/// Robots this close to the pointer are the clump being steered.
const CLUMP_RADIUS: f32 = 4.0;
/// Carriers in the clump that make a trip home worth it.
const TRIP: usize = 12;

/// Shortest-path distances (in cells) to one target, through cells clear of the walls.
struct DistanceField {
    dist: Vec<u32>,
}

fn cell(p: Vec2) -> (usize, usize) {
    let c = |v: f32| ((v * CELLS as f32) as usize).min(SIDE - 1);
    (c(p.x), c(p.y))
}

fn centre((x, y): (usize, usize)) -> Vec2 {
    Vec2::new((x as f32 + 0.5) / CELLS as f32, (y as f32 + 0.5) / CELLS as f32)
}

/// Each cell's distance from the nearest wall (rectangle), in units.
fn clearances(scene: &Scene) -> Vec<f32> {
    (0..SIDE * SIDE)
        .map(|i| {
            let p = centre((i % SIDE, i / SIDE));
            scene
                .walls
                .iter()
                .map(|w| {
                    let outside = ((p - w.center).abs() - w.half).max(Vec2::ZERO);
                    outside.length()
                })
                .fold(f32::INFINITY, f32::min)
        })
        .collect()
}

/// What a step into a cell costs: more near walls, so the way runs down the middle of the
/// corridors and the clump around the pointer does not drag along a wall.
fn step_cost(clearance: f32) -> u32 {
    10 + (40.0 * (MIDDLE - clearance).max(0.0)) as u32
}

impl DistanceField {
    fn to(target: Vec2, clearance: &[f32]) -> Self {
        let free: Vec<bool> = clearance.iter().map(|&c| c > CLEARANCE).collect();
        let free = &free[..];
        let mut dist = vec![u32::MAX; SIDE * SIDE];
        // From the free cell nearest the target: food may lie closer to a wall than the
        // clearance the path keeps.
        let nearest = nearest_free(target, clearance);
        let mut queue = BinaryHeap::from([Reverse((0u32, nearest))]);
        dist[nearest] = 0;
        while let Some(Reverse((d, i))) = queue.pop() {
            if d > dist[i] {
                continue;
            }
            let (x, y) = (i % SIDE, i / SIDE);
            for (dx, dy) in [(1i32, 0i32), (-1, 0), (0, 1), (0, -1)] {
                let (nx, ny) = (x as i32 + dx, y as i32 + dy);
                if nx < 0 || ny < 0 || nx >= SIDE as i32 || ny >= SIDE as i32 {
                    continue;
                }
                let j = ny as usize * SIDE + nx as usize;
                let through = d + step_cost(clearance[j]);
                if free[j] && through < dist[j] {
                    dist[j] = through;
                    queue.push(Reverse((through, j)));
                }
            }
        }
        Self { dist }
    }

    fn at(&self, (x, y): (usize, usize)) -> u32 {
        self.dist[y * SIDE + x]
    }

    /// One cell further along the shortest way from `from` toward the target (from the
    /// nearest free cell when `from` is too close to a wall), or the target itself once there.
    fn step_from(&self, from: Vec2, target: Vec2, clearance: &[f32]) -> Vec2 {
        let here = nearest_free(from, clearance);
        let (x, y) = (here % SIDE, here / SIDE);
        let next = [(1i32, 0i32), (-1, 0), (0, 1), (0, -1)]
            .into_iter()
            .map(|(dx, dy)| (x as i32 + dx, y as i32 + dy))
            .filter(|&(nx, ny)| nx >= 0 && ny >= 0 && nx < SIDE as i32 && ny < SIDE as i32)
            .map(|(nx, ny)| (nx as usize, ny as usize))
            .min_by_key(|&c| self.at(c));
        match next {
            Some(c) if self.at(c) < self.at((x, y)) => centre(c),
            _ => target,
        }
    }
}

/// The free cell whose centre is nearest `p`.
fn nearest_free(p: Vec2, clearance: &[f32]) -> usize {
    (0..SIDE * SIDE)
        .filter(|&i| clearance[i] > CLEARANCE)
        .min_by(|&i, &j| {
            let d = |i: usize| (centre((i % SIDE, i / SIDE)) - p).length_squared();
            d(i).total_cmp(&d(j))
        })
        .expect("the field has free cells")
}

/// How the clump is doing: where it is and how fast it moves.
#[derive(Clone, Copy)]
struct Clump {
    at: Vec2,
    speed: f32,
}

/// Where the pointer goes next: a cell on toward `goal` while the clump keeps up with it
/// (within LEAD), held while the clump catches up; but moved on when the clump has come to
/// rest short of it (against a wall, the clump's centre never reaches the pointer).
fn advance(pointer: Vec2, clump: Clump, field: &DistanceField, goal: Vec2, clearance: &[f32]) -> Vec2 {
    if (clump.at - pointer).length() < LEAD || clump.speed < 0.5 {
        field.step_from(pointer, goal, clearance)
    } else {
        pointer
    }
}

fn clump(sim: &Simulation, last: Vec2) -> Vec<usize> {
    let near: Vec<usize> = (0..sim.robot_count())
        .filter(|&i| (sim.robot_position(i) - last).length() < CLUMP_RADIUS)
        .collect();
    if near.is_empty() {
        (0..sim.robot_count()).collect()
    } else {
        near
    }
}

fn mean_of(sim: &Simulation, robots: &[usize]) -> Vec2 {
    robots.iter().map(|&i| sim.robot_position(i)).sum::<Vec2>() / robots.len() as f32
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let controller = args.get(1).cloned().unwrap_or_else(|| "attractive".into());
    let seed: u64 = args.get(2).map_or(1, |s| s.parse().expect("a seed"));
    let game = &foraging::GAME;
    let parameter = ParameterValue::Choice(controller);
    let mut sim = Simulation::for_trial(game, &parameter, None, seed).expect("a valid trial");
    let clearance = clearances(sim.scene());
    let home_centre = sim.scene().carriers.expect("foraging has carriers").home_center;
    let food = sim.scene().workpieces.len();
    let WinTest::FoodHome { needed } = sim.scene().win else {
        panic!("foraging is won by food brought home")
    };
    let home = DistanceField::to(home_centre, &clearance);
    let mut log = InputLog::new();
    let mut at = home_centre;
    let mut pointer = at;
    let mut going_home = false;
    let mut trip: Vec<usize> = Vec::new();
    let mut held = 0;
    let mut target: Option<(usize, DistanceField)> = None;
    while sim.tick() < game.max_ticks {
        let robots = clump(&sim, at);
        at = mean_of(&sim, &robots);
        let moving = Clump {
            at,
            speed: (robots.iter().map(|&i| sim.robot_velocity(i)).sum::<Vec2>() / robots.len() as f32).length(),
        };
        let carriers = robots.iter().filter(|&&i| sim.is_carrying(i)).count();
        let lying: Vec<usize> = (0..food).filter(|&f| sim.workpiece_present(f)).collect();
        let wanted = needed.saturating_sub(sim.food_collected()) as usize;
        if !going_home && (carriers >= TRIP.min(wanted) || lying.is_empty()) {
            going_home = true;
            trip = robots.iter().copied().filter(|&i| sim.is_carrying(i)).collect();
            held = 0;
            eprintln!(
                "tick {:5}: home with {carriers} carriers, {} home",
                sim.tick(),
                sim.food_collected()
            );
        }
        if going_home && carriers == 0 {
            going_home = false;
        }
        pointer = if going_home {
            let outermost = robots.iter().copied().filter(|&i| sim.is_carrying(i)).max_by(|&i, &j| {
                let d = |i: usize| (sim.robot_position(i) - home_centre).length_squared();
                d(i).total_cmp(&d(j))
            });
            match outermost {
                // Home: the carriers are pushed to the edge of the clump (they are bigger),
                // so pull the clump toward the far side of home from the outermost one.
                Some(i) if (at - home_centre).length() < 1.5 => {
                    home_centre - (sim.robot_position(i) - home_centre).normalize_or_zero() * 1.5
                }
                _ => {
                    // Wait at corners for the carriers of this trip: a carrier left behind
                    // when the pointer turns is pulled into the wall and stays there. One
                    // that does not come in STRAGGLER_TICKS is given up.
                    trip.retain(|&i| sim.is_carrying(i));
                    let behind = trip.iter().any(|&i| (sim.robot_position(i) - pointer).length() > 3.0);
                    if behind && held < STRAGGLER_TICKS {
                        held += 1;
                        pointer
                    } else {
                        if behind {
                            trip.retain(|&i| (sim.robot_position(i) - pointer).length() <= 3.0);
                        }
                        held = 0;
                        advance(pointer, moving, &home, home_centre, &clearance)
                    }
                }
            }
        } else {
            if target.as_ref().is_none_or(|(f, _)| !sim.workpiece_present(*f)) {
                // Nearest by the way around the walls, not as the crow flies.
                let from_clump = DistanceField::to(at, &clearance);
                let nearest = lying
                    .iter()
                    .copied()
                    .min_by_key(|&f| from_clump.at(cell(sim.workpiece_pose(f).0)));
                target = nearest.map(|f| (f, DistanceField::to(sim.workpiece_pose(f).0, &clearance)));
            }
            match &target {
                Some((f, field)) => advance(pointer, moving, field, sim.workpiece_pose(*f).0, &clearance),
                None => home_centre,
            }
        };
        if sim.tick().is_multiple_of(600) {
            eprintln!(
                "tick {:5}: clump {} at ({:.1},{:.1}) pointer ({:.1},{:.1}) carriers {carriers} lying {} target {:?}",
                sim.tick(),
                robots.len(),
                at.x,
                at.y,
                pointer.x,
                pointer.y,
                lying.len(),
                target.as_ref().map(|(f, _)| sim.workpiece_pose(*f).0)
            );
        }
        let input = ControlInput::pointer(pointer);
        log.push(input);
        if sim.step(input) {
            break;
        }
    }
    eprintln!("tick {}: {} home", sim.tick(), sim.food_collected());
    print_won_record(game, None, parameter, seed, &sim, log);
}
