use std::collections::HashSet;

use swarm_core::game::ParameterValue;
use swarm_core::games;
use swarm_core::input::{ControlInput, InputLog};
use swarm_core::record::{replay, Outcome, TrialRecord};
use swarm_core::sim::Simulation;
use swarm_core::Vec2;

const DECIDE: u32 = 15;
const BEAM: usize = 64;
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
];

fn along(path: &[Vec2], p: Vec2) -> (f32, f32, Vec2) {
    let mut best = (f32::INFINITY, 0.0, Vec2::X);
    let mut s = 0.0;
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b - a).length();
        let t = ((p - a).dot(b - a) / (len * len)).clamp(0.0, 1.0);
        let d = (a + (b - a) * t - p).length();
        if d < best.0 {
            best = (d, s + t * len, (b - a) / len);
        }
        s += len;
    }
    best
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

const SWARM_WEIGHT: f32 = 0.3;
const BEHIND: f32 = 1.3;

fn score(sim: &Simulation, stage: &Stage, placed: &[(usize, usize, Vec2)]) -> f32 {
    if sim.is_won() {
        return f32::INFINITY;
    }
    let (p, _) = sim.workpiece_pose(stage.block);
    let (d, s, dir) = along(stage.path, p);
    let behind = p - dir * BEHIND;
    let mut score = s - d - SWARM_WEIGHT * (swarm_mean(sim) - behind).length();
    if covers(sim, stage.block, stage.goal) {
        score += 1.0;
    }
    for &(b, g, at) in placed {
        let q = sim.workpiece_pose(b).0;
        score -= 5.0 * (q - at).length();
        if !covers(sim, b, g) {
            score -= 5.0;
        }
    }
    score
}

fn done(sim: &Simulation, stage: &Stage, placed: &[(usize, usize, Vec2)]) -> bool {
    let all = |s: &Simulation| covers(s, stage.block, stage.goal) && placed.iter().all(|&(b, g, _)| covers(s, b, g));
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
}

fn dump(sim: &Simulation, path: &str) {
    let mut s = String::new();
    for p in sim.robot_positions() {
        s += &format!("R {} {}\n", p.x, p.y);
    }
    for i in 0..6 {
        let (p, a) = sim.workpiece_pose(i);
        s += &format!("B {} {} {}\n", p.x, p.y, a);
    }
    std::fs::write(path, s).unwrap();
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
    };
    let mut placed: Vec<(usize, usize, Vec2)> = vec![];
    let mut frame = 0;
    'stages: for (si, stage) in STAGES.iter().enumerate() {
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
                    let sc = score(&child.sim, stage, &placed);
                    if done(&child.sim, stage, &placed) && finished.as_ref().is_none_or(|f| sc > f.0) {
                        finished = Some((sc, child.clone()));
                    }
                    let p = child.sim.workpiece_pose(stage.block).0;
                    let m = swarm_mean(&child.sim);
                    let bucket = ((along(stage.path, p).1 * 2.0) as i32, m.x as i32, m.y as i32);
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
                placed.push((stage.block, stage.goal, p));
                current = c;
                dump(&current.sim, &format!("/tmp/vn/f{frame:03}.txt"));
                frame += 1;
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
                    score(best, stage, &placed)
                );
                dump(best, &format!("/tmp/vn/f{frame:03}.txt"));
                frame += 1;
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
    let won = sim.is_won();
    let record = TrialRecord {
        game: game.name.into(),
        variant: None,
        parameter,
        seed,
        outcome: if won { Outcome::Won } else { Outcome::Abandoned },
        completion_ticks: sim.tick(),
        input: log,
    };
    let r = replay(&record).unwrap();
    eprintln!("replay {:?} {}", r.outcome, r.ticks);
    println!("{}", serde_json::to_string(&record).unwrap());
}
