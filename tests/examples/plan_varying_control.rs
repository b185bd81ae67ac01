//! Plans a won trial of "Varying control" with the attractive mouse controller and prints
//! its record as JSON on stdout (progress goes to stderr):
//!
//! ```text
//! cargo run --release -p swarm-tests --example plan_varying_control > tests/fixtures/won-varying-control-attractive.json
//! ```
//!
//! The blocks are placed one at a time. For each, the pointer first leads the swarm along a
//! fixed route to behind the block; then a beam search over pointer positions around the
//! block pushes it along the shortest way to its goal around the short wall and the blocks
//! already placed, keeping those where they are. The record is replayed before printing.

use std::collections::HashSet;

use swarm_core::game::ParameterValue;
use swarm_core::games;
use swarm_core::input::{ControlInput, InputLog};
use swarm_core::sim::{Bounds, Simulation};
use swarm_core::Vec2;
use swarm_tests::planning::{print_won_record, segment_crosses_rect};

/// The layout does not depend on the seed and the game has no noise: any seed will do.
const SEED: u64 = 1;
/// Ticks each planned pointer position is held.
const DECIDE: u32 = 10;
const BEAM: usize = 24;
/// How long a push may go on without its score improving.
const STALL_TICKS: u32 = 150;
/// Rapier damping of the blocks (Box2D 5): v decays as exp(-c t).
const BLOCK_DAMPING: f32 = 60.0 / 11.0;
/// Half size of a goal square.
const GOAL_HALF: f32 = 0.2;

#[derive(Clone)]
struct Cand {
    sim: Simulation,
    log: InputLog,
}

/// Steps `ticks` ticks with `input`, logging each; stops on the tick the trial is won.
fn run(c: &mut Cand, input: ControlInput, ticks: u32) -> bool {
    for _ in 0..ticks {
        c.log.push(input);
        if c.sim.step(input) {
            return true;
        }
    }
    false
}

fn mean(sim: &Simulation) -> Vec2 {
    sim.swarm_moments().unwrap().mean
}

/// Moves `p` out of any rectangle it is inside, to the nearest edge.
fn escape(obstacles: &[Bounds], mut p: Vec2) -> Vec2 {
    for r in obstacles {
        if p.x > r.min.x && p.x < r.max.x && p.y > r.min.y && p.y < r.max.y {
            let exits = [
                Vec2::new(r.min.x, p.y),
                Vec2::new(r.max.x, p.y),
                Vec2::new(p.x, r.min.y),
                Vec2::new(p.x, r.max.y),
            ];
            p = exits
                .into_iter()
                .min_by(|a, b| (*a - p).length().total_cmp(&(*b - p).length()))
                .unwrap();
        }
    }
    p
}

/// Shortest way from a to b around the obstacles (visibility graph over their corners): its
/// length (plus how far a had to be moved out of an obstacle) and its first direction.
fn geodesic(obstacles: &[Bounds], a: Vec2, b: Vec2) -> (f32, Vec2) {
    let start = escape(obstacles, a);
    let b = escape(obstacles, b);
    let clear = |p: Vec2, q: Vec2| obstacles.iter().all(|r| !segment_crosses_rect(p, q, r.min, r.max));
    let mut nodes = vec![start, b];
    nodes.extend(
        obstacles
            .iter()
            .flat_map(|r| [r.min, Vec2::new(r.max.x, r.min.y), r.max, Vec2::new(r.min.x, r.max.y)]),
    );
    let n = nodes.len();
    let mut dist = vec![f32::INFINITY; n];
    let mut first = vec![0; n];
    let mut done = vec![false; n];
    dist[0] = 0.0;
    while let Some(u) = (0..n)
        .filter(|&i| !done[i] && dist[i].is_finite())
        .min_by(|&i, &j| dist[i].total_cmp(&dist[j]))
    {
        if u == 1 {
            break;
        }
        done[u] = true;
        for w in 0..n {
            let d = dist[u] + (nodes[w] - nodes[u]).length();
            if !done[w] && d < dist[w] && clear(nodes[u], nodes[w]) {
                dist[w] = d;
                first[w] = if u == 0 { w } else { first[u] };
            }
        }
    }
    let step = nodes[first[1]] - start;
    let len = step.length();
    let dir = if len > 1e-6 { step / len } else { b - a };
    (dist[1] + (start - a).length(), dir)
}

/// Where the centre of a block cannot go: the short wall and the placed blocks, grown by a
/// block's half size or so (less on the side the goals are, so that a goal resting against
/// them stays outside).
fn obstacles(sim: &Simulation, placed: &[usize]) -> Vec<Bounds> {
    let mut rects = vec![Bounds {
        min: Vec2::new(5.0, 9.35),
        max: Vec2::new(15.0, 10.9),
    }];
    for &b in placed {
        let bb = sim.workpiece_bounds(b);
        rects.push(Bounds {
            min: bb.min - Vec2::new(0.7, 0.3),
            max: bb.max + Vec2::splat(0.7),
        });
    }
    rects
}

/// Where block i comes to rest if nothing touches it.
fn rest(sim: &Simulation, i: usize) -> Vec2 {
    sim.workpiece_pose(i).0 + sim.workpiece_velocity(i) / BLOCK_DAMPING
}

/// Whether block `block` will still cover goal `goal` when it comes to rest, with `margin`
/// to spare.
fn covered(sim: &Simulation, block: usize, goal: usize, margin: f32) -> bool {
    let b = sim.workpiece_bounds(block);
    let shift = rest(sim, block) - sim.workpiece_pose(block).0;
    let g = sim.scene().goals[goal].position - shift;
    let h = GOAL_HALF + margin;
    b.min.x <= g.x - h && b.min.y <= g.y - h && b.max.x >= g.x + h && b.max.y >= g.y + h
}

/// Cost of having moved blocks that should stay put.
fn disturbance(sim: &Simulation, anchors: &[(usize, Vec2, f32)]) -> f32 {
    anchors
        .iter()
        .map(|&(i, p, w)| w * (sim.workpiece_pose(i).0 - p).length())
        .sum()
}

/// Pointer positions to try: button up, or on rings around `centre`.
fn ring(centre: Vec2, radii: &[f32], n: u32) -> Vec<Option<Vec2>> {
    let mut v = vec![None];
    for k in 0..n {
        let a = k as f32 * 2.0 * std::f32::consts::PI / n as f32;
        for &r in radii {
            v.push(Some(centre + Vec2::new(a.cos(), a.sin()) * r));
        }
    }
    v
}

/// Leads the swarm along `route` with the pointer, 0.4 units every 6 ticks, then holds it
/// at the end for `dwell` ticks.
fn transit(c: &mut Cand, route: &[Vec2], dwell: u32) {
    let mut pointer = c.sim.pointer().unwrap_or_else(|| mean(&c.sim));
    for &w in route {
        loop {
            let d = w - pointer;
            let l = d.length();
            pointer = if l <= 0.4 { w } else { pointer + d * (0.4 / l) };
            run(c, ControlInput::pointer(pointer), 6);
            if l <= 0.4 {
                break;
            }
        }
    }
    run(c, ControlInput::pointer(pointer), dwell);
}

/// A route for the swarm from where it is to behind block `b` (against direction `dir`),
/// around the block on the side the swarm is on; `None` if it is behind already.
fn restage_route(sim: &Simulation, b: Vec2, dir: Vec2) -> Option<Vec<Vec2>> {
    let rel = mean(sim) - b;
    let perp = Vec2::new(-dir.y, dir.x);
    let along = rel.dot(dir);
    let side = rel.dot(perp);
    if along < -1.2 && side.abs() < 1.0 {
        return None;
    }
    let s = if side >= 0.0 { 1.0 } else { -1.0 };
    let mut route = vec![];
    if along > -1.0 {
        route.push(b + perp * (2.8 * s) + dir * along.max(0.0));
        route.push(b + perp * (2.8 * s) - dir * 2.6);
    } else {
        route.push(b + perp * (side.abs().min(2.8) * s) - dir * 2.6);
    }
    route.push(b - dir * 2.4);
    Some(
        route
            .into_iter()
            .map(|p| p.clamp(Vec2::splat(0.8), Vec2::splat(19.2)))
            .collect(),
    )
}

fn show(sim: &Simulation) {
    eprintln!("tick {} swarm {:?}", sim.tick(), mean(sim));
    for i in 0..6 {
        let (p, a) = sim.workpiece_pose(i);
        eprintln!("   block {i} ({:.2},{:.2}) {a:.2}", p.x, p.y);
    }
}

/// Beam search over the pointer, DECIDE ticks a choice, from `start` until `done` (or the
/// win): the candidate that got there and `true`, or the best one and `false` if the score
/// stalls.
fn beam_search(
    start: Cand,
    actions: impl Fn(&Simulation) -> Vec<Option<Vec2>>,
    score: impl Fn(&Simulation) -> f32,
    done: impl Fn(&Simulation) -> bool,
    bucket: impl Fn(&Simulation) -> (i32, i32, i32, i32),
) -> (Cand, bool) {
    let mut beam = vec![start];
    let mut record = (f32::NEG_INFINITY, beam[0].sim.tick());
    let mut last = 0;
    loop {
        let mut next = Vec::new();
        for c in &beam {
            for a in actions(&c.sim) {
                let mut child = c.clone();
                let input = a.map_or(ControlInput::default(), ControlInput::pointer);
                if run(&mut child, input, DECIDE) || done(&child.sim) {
                    return (child, true);
                }
                next.push((score(&child.sim), bucket(&child.sim), child));
            }
        }
        next.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut seen = HashSet::new();
        beam = next
            .into_iter()
            .filter(|(_, k, _)| seen.insert(*k))
            .take(BEAM)
            .map(|x| x.2)
            .collect();
        let best = &beam[0].sim;
        if score(best) > record.0 + 0.05 {
            record = (score(best), best.tick());
        } else if best.tick() > record.1 + STALL_TICKS {
            eprintln!("  stalled at {}", best.tick());
            return (beam.swap_remove(0), false);
        }
        if best.tick() >= last + 300 {
            last = best.tick();
            eprintln!("  tick {} swarm {:?} score {:.2}", best.tick(), mean(best), score(best));
        }
    }
}

struct Phase {
    /// Where the pointer leads the swarm before the push.
    route: &'static [Vec2],
    block: usize,
    goal: usize,
}

const fn v(x: f32, y: f32) -> Vec2 {
    Vec2::new(x, y)
}

const PHASES: [Phase; 3] = [
    Phase {
        route: &[v(16.5, 6.0), v(17.3, 11.0), v(17.3, 17.8), v(4.6, 17.8)],
        block: 0,
        goal: 1,
    },
    Phase {
        route: &[
            v(7.0, 7.5),
            v(7.0, 5.5),
            v(16.5, 5.5),
            v(17.3, 11.0),
            v(17.3, 17.8),
            v(15.0, 17.8),
        ],
        block: 5,
        goal: 2,
    },
    Phase {
        route: &[v(13.0, 7.5), v(13.0, 5.5), v(17.0, 5.5), v(17.5, 17.8), v(11.5, 17.8)],
        block: 4,
        goal: 0,
    },
];

/// Pushes the phase's block onto its goal, restaging the swarm behind it after a stall.
fn push(mut c: Cand, ph: &Phase, placed: &[usize]) -> Cand {
    let blk = ph.block;
    let goal = ph.goal;
    let target = c.sim.scene().goals[goal].position;
    let anchors: Vec<(usize, Vec2, f32)> = (0..6)
        .filter(|&i| i != blk)
        .map(|i| {
            (
                i,
                c.sim.workpiece_pose(i).0,
                if placed.contains(&i) { 6.0 } else { 1.0 },
            )
        })
        .collect();
    let way = |s: &Simulation| geodesic(&obstacles(s, placed), s.workpiece_pose(blk).0, target);
    for _ in 0..8 {
        let b = c.sim.workpiece_pose(blk).0;
        if let Some(r) = restage_route(&c.sim, b, way(&c.sim).1) {
            eprintln!("  restage via {r:?}");
            transit(&mut c, &r, 20);
        }
        let placed_ok = |s: &Simulation| placed.iter().all(|&p| s.block_cover().robots[p]);
        let done;
        (c, done) = beam_search(
            c,
            |s| ring(s.workpiece_pose(blk).0, &[0.8, 1.6, 2.6], 16),
            |s| {
                let b = s.workpiece_pose(blk).0;
                let (d, dir) = way(s);
                -d - 0.15 * (mean(s) - (b - dir * 2.0)).length() - disturbance(s, &anchors)
            },
            |s| covered(s, blk, goal, 0.1) && s.workpiece_velocity(blk).length() < 0.5 && placed_ok(s),
            |s| {
                let b = s.workpiece_pose(blk).0;
                let m = mean(s);
                ((b.x * 4.0) as i32, (b.y * 4.0) as i32, m.x as i32, m.y as i32)
            },
        );
        if done {
            return c;
        }
    }
    panic!("push of block {blk} failed");
}

fn main() {
    let game = &games::varying_control::GAME;
    let parameter = ParameterValue::Choice("attractive".into());
    let sim = Simulation::for_trial(game, &parameter, None, SEED).unwrap();
    let mut c = Cand {
        sim,
        log: InputLog::new(),
    };
    let mut placed = vec![];
    for ph in &PHASES {
        transit(&mut c, ph.route, 30);
        show(&c.sim);
        c = push(c, ph, &placed);
        show(&c.sim);
        placed.push(ph.block);
        if c.sim.is_won() {
            break;
        }
    }
    print_won_record(game, None, parameter, SEED, &c.sim, c.log);
}
