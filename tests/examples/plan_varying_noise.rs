//! Searches for a won trial of "Varying noise" (the pyramid) by beam search: the six blocks
//! go onto their goals one stage at a time, each along a hand-drawn path around the short
//! wall; every DECIDE ticks each of the BEAM best candidates tries every key combination and
//! the best children by the block's progress along its path (and the swarm being behind it)
//! go on. Prints the won record as JSON on stdout; progress on stderr.
//! `cargo run --release -p swarm-tests --example plan_varying_noise -- 0 1` (noise 0 %, seed
//! 1: the fixture tests/fixtures/won-varying-noise-0.json, about 3.5 minutes).

use std::collections::HashSet;

use swarm_core::game::ParameterValue;
use swarm_core::games;
use swarm_core::input::{ControlInput, InputLog};
use swarm_core::sim::Simulation;
use swarm_core::Vec2;
use swarm_tests::planning::{print_won_record, segment_crosses_rect};

const DECIDE: u32 = 15;
const BEAM: usize = 128;
const KEYS: [u8; 9] = [0, 1, 2, 4, 8, 5, 6, 9, 10];

const fn v(x: f32, y: f32) -> Vec2 {
    Vec2::new(x, y)
}

struct Stage {
    block: usize,
    goal: usize,
    path: &'static [Vec2],
}

const STAGES: &[Stage] = &[
    Stage {
        block: 5,
        goal: 5,
        path: &[v(14.5, 15.0), v(15.6, 14.0), v(15.6, 9.2), v(11.0, 9.3)],
    },
    Stage {
        block: 0,
        goal: 4,
        path: &[v(4.5, 15.0), v(4.4, 14.0), v(4.4, 9.2), v(10.0, 9.3)],
    },
    Stage {
        block: 1,
        goal: 3,
        path: &[v(6.5, 15.0), v(4.4, 14.0), v(4.4, 9.2), v(9.0, 9.3)],
    },
    Stage {
        block: 4,
        goal: 2,
        path: &[v(12.5, 15.0), v(15.6, 14.0), v(15.6, 8.2), v(10.5, 8.3)],
    },
    Stage {
        block: 2,
        goal: 1,
        path: &[v(8.5, 15.0), v(4.4, 14.0), v(4.4, 8.2), v(9.5, 8.3)],
    },
    Stage {
        block: 3,
        goal: 0,
        path: &[v(10.5, 15.0), v(15.6, 14.0), v(15.6, 7.2), v(10.0, 7.3)],
    },
];

/// Progress of `p` along `path` when it is on segment `seg`: arc length to its projection,
/// its distance from the segment and the segment's direction.
fn along(path: &[Vec2], seg: usize, p: Vec2) -> (f32, f32, Vec2) {
    let s: f32 = path.windows(2).take(seg).map(|w| (w[1] - w[0]).length()).sum();
    let (a, b) = (path[seg], path[seg + 1]);
    let len = (b - a).length();
    let t = ((p - a).dot(b - a) / (len * len)).clamp(0.0, 1.0);
    ((a + (b - a) * t - p).length(), s + t * len, (b - a) / len)
}

/// The segment after `seg` once the block has come close to its start.
fn advance(path: &[Vec2], seg: usize, p: Vec2) -> usize {
    if seg + 2 < path.len() && (p - path[seg + 1]).length() < 0.8 {
        seg + 1
    } else {
        seg
    }
}

fn covers(sim: &Simulation, block: usize, goal: usize) -> bool {
    let g = sim.scene().goals[goal].position;
    let b = sim.workpiece_bounds(block);
    let h = 0.2;
    b.min.x <= g.x - h && b.min.y <= g.y - h && b.max.x >= g.x + h && b.max.y >= g.y + h
}

fn swarm_mean(sim: &Simulation) -> Vec2 {
    let ps = sim.robot_positions();
    ps.iter().copied().sum::<Vec2>() / ps.len() as f32
}

/// An axis-aligned rectangle the robots' centres cannot enter (an obstacle grown by the
/// robot radius).
#[derive(Clone, Copy)]
struct Rect {
    min: Vec2,
    max: Vec2,
}

impl Rect {
    fn corners(&self) -> [Vec2; 4] {
        [
            self.min,
            Vec2::new(self.max.x, self.min.y),
            self.max,
            Vec2::new(self.min.x, self.max.y),
        ]
    }

    /// Whether the segment a–b passes through the inside of the rectangle.
    fn blocks(&self, a: Vec2, b: Vec2) -> bool {
        segment_crosses_rect(a, b, self.min, self.max)
    }
}

/// Shortest distance from a to b around the obstacles (visibility graph over their corners).
fn geodesic(obstacles: &[Rect], a: Vec2, b: Vec2) -> f32 {
    let clear = |p: Vec2, q: Vec2| obstacles.iter().all(|r| !r.blocks(p, q));
    if clear(a, b) {
        return (b - a).length();
    }
    let mut nodes = vec![a, b];
    nodes.extend(obstacles.iter().flat_map(|r| r.corners()));
    let n = nodes.len();
    let mut dist = vec![f32::INFINITY; n];
    let mut done = vec![false; n];
    dist[0] = 0.0;
    for _ in 0..n {
        let Some(u) = (0..n)
            .filter(|&i| !done[i])
            .min_by(|&i, &j| dist[i].total_cmp(&dist[j]))
        else {
            break;
        };
        if u == 1 || dist[u].is_infinite() {
            break;
        }
        done[u] = true;
        for w in 0..n {
            if !done[w] && clear(nodes[u], nodes[w]) {
                let d = dist[u] + (nodes[w] - nodes[u]).length();
                if d < dist[w] {
                    dist[w] = d;
                }
            }
        }
    }
    dist[1]
}

/// The short wall, and the placed blocks as one box, grown by a robot's radius.
fn obstacles(sim: &Simulation, placed: &[(usize, usize)]) -> Vec<Rect> {
    let grow = Vec2::splat(0.5);
    let mut rects = vec![Rect {
        min: Vec2::new(6.0, 9.8) - grow,
        max: Vec2::new(14.0, 10.2) + grow,
    }];
    if !placed.is_empty() {
        let mut r = Rect {
            min: Vec2::splat(f32::INFINITY),
            max: Vec2::splat(f32::NEG_INFINITY),
        };
        for &(b, _) in placed {
            let bb = sim.workpiece_bounds(b);
            r.min = r.min.min(bb.min - grow);
            r.max = r.max.max(bb.max + grow);
        }
        r.max.y = r.max.y.min(9.3);
        rects.push(r);
    }
    rects
}

const SWARM_WEIGHT: f32 = 0.3;
const SPREAD_WEIGHT: f32 = 0.1;
const BEHIND: f32 = 1.3;

/// Where a placed block should be: its goal's x, resting on the wall or the row below.
fn rest(sim: &Simulation, goal: usize) -> Vec2 {
    let g = sim.scene().goals[goal].position;
    Vec2::new(g.x, g.y + 0.1)
}

fn spread(sim: &Simulation) -> f32 {
    let m = swarm_mean(sim);
    let ps = sim.robot_positions();
    (ps.iter().map(|p| (*p - m).length_squared()).sum::<f32>() / ps.len() as f32).sqrt()
}

/// How far a block is turned from axis-aligned.
fn tilt(sim: &Simulation, block: usize) -> f32 {
    let a = sim.workpiece_pose(block).1.rem_euclid(std::f32::consts::FRAC_PI_2);
    a.min(std::f32::consts::FRAC_PI_2 - a)
}

fn score(c: &Candidate, stage: &Stage, placed: &[(usize, usize)]) -> f32 {
    let sim = &c.sim;
    if sim.is_won() {
        return f32::INFINITY;
    }
    let (p, _) = sim.workpiece_pose(stage.block);
    let (d, s, dir) = along(stage.path, c.seg, p);
    let behind = p - dir * BEHIND;
    let obstacles = obstacles(sim, placed);
    let robots = sim.robot_positions();
    let reach = robots.iter().map(|r| geodesic(&obstacles, *r, behind)).sum::<f32>() / robots.len() as f32;
    let mut score = s - 2.0 * d - SWARM_WEIGHT * reach - SPREAD_WEIGHT * spread(sim);
    if c.seg + 2 == stage.path.len() {
        score -= tilt(sim, stage.block);
    }
    if settled(sim, stage.block, stage.goal) {
        score += 1.0;
    }
    for &(b, g) in placed {
        let q = sim.workpiece_pose(b).0;
        score -= 5.0 * (q - rest(sim, g)).length();
        if !settled(sim, b, g) {
            score -= 5.0;
        }
    }
    score
}

/// Block `block` covers goal `goal`, is square to the axes and rests low enough to carry the
/// row above.
fn settled(sim: &Simulation, block: usize, goal: usize) -> bool {
    let p = sim.workpiece_pose(block).0;
    covers(sim, block, goal) && tilt(sim, block) < 0.1 && p.y > rest(sim, goal).y - 0.15
}

fn done(sim: &Simulation, stage: &Stage, placed: &[(usize, usize)]) -> bool {
    let all = |s: &Simulation| settled(s, stage.block, stage.goal) && placed.iter().all(|&(b, g)| settled(s, b, g));
    if !all(sim) {
        return false;
    }
    let mut coast = sim.clone();
    for _ in 0..40 {
        coast.step(ControlInput::keys(0));
    }
    all(&coast)
}

#[derive(Clone)]
struct Candidate {
    sim: Simulation,
    keys: Vec<u8>,
    seg: usize,
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let percent: u32 = args.get(1).map_or(0, |s| s.parse().unwrap());
    let seed: u64 = args.get(2).map_or(1, |s| s.parse().unwrap());
    let game = &games::varying_noise::GAME;
    let parameter = ParameterValue::Integer(percent);
    let start = Simulation::for_trial(game, &parameter, None, seed).unwrap();
    let mut current = Candidate {
        sim: start,
        keys: vec![],
        seg: 0,
    };
    let mut placed: Vec<(usize, usize)> = vec![];
    'stages: for (si, stage) in STAGES.iter().enumerate() {
        current.seg = 0;
        let mut beam = vec![current.clone()];
        let stage_start = current.sim.tick();
        loop {
            let mut next: Vec<(f32, (i32, i32, i32), Candidate)> = Vec::new();
            let mut finished: Option<(f32, Candidate)> = None;
            for c in &beam {
                for &k in &KEYS {
                    let mut child = c.clone();
                    child.keys.push(k);
                    for _ in 0..DECIDE {
                        child.sim.step(ControlInput::keys(k));
                    }
                    child.seg = advance(stage.path, child.seg, child.sim.workpiece_pose(stage.block).0);
                    let sc = score(&child, stage, &placed);
                    if done(&child.sim, stage, &placed) && finished.as_ref().is_none_or(|f| sc > f.0) {
                        finished = Some((sc, child.clone()));
                    }
                    let p = child.sim.workpiece_pose(stage.block).0;
                    let m = swarm_mean(&child.sim);
                    let bucket = ((along(stage.path, child.seg, p).1 * 2.0) as i32, m.x as i32, m.y as i32);
                    next.push((sc, bucket, child));
                }
            }
            if let Some((_, c)) = finished {
                let p = c.sim.workpiece_pose(stage.block).0;
                eprintln!(
                    "stage {si} done at tick {} ({} ticks) block at {p:?}",
                    c.sim.tick(),
                    c.sim.tick() - stage_start
                );
                placed.push((stage.block, stage.goal));
                current = c;
                continue 'stages;
            }
            next.sort_by(|a, b| b.0.total_cmp(&a.0));
            let mut seen = HashSet::new();
            beam = next
                .into_iter()
                .filter(|(_, bucket, _)| seen.insert(*bucket))
                .take(BEAM)
                .map(|(_, _, c)| c)
                .collect();
            let best = &beam[0].sim;
            if best.tick() % 120 == 0 {
                let p = best.workpiece_pose(stage.block).0;
                eprintln!(
                    "tick {:6} stage {si} block ({:.2},{:.2}) score {:.2}",
                    best.tick(),
                    p.x,
                    p.y,
                    score(&beam[0], stage, &placed)
                );
            }
            if best.tick() - stage_start > 6000 {
                eprintln!("stage {si} failed");
                current = beam.swap_remove(0);
                break 'stages;
            }
        }
    }
    let mut log = InputLog::new();
    let mut sim = Simulation::for_trial(game, &parameter, None, seed).unwrap();
    'replay: for k in &current.keys {
        for _ in 0..DECIDE {
            let input = ControlInput::keys(*k);
            log.push(input);
            if sim.step(input) {
                break 'replay;
            }
        }
    }
    print_won_record(game, None, parameter, seed, &sim, log);
}
