use std::collections::HashSet;
use swarm_core::game::ParameterValue;
use swarm_core::games;
use swarm_core::input::{ControlInput, InputLog};
use swarm_core::sim::Simulation;
use swarm_core::Vec2;

const HOLD: u32 = 6;
const STEP: f32 = 0.4;
const DECIDE: u32 = 10;
const BEAM: usize = 24;

#[derive(Clone)]
struct Cand {
    sim: Simulation,
    log: InputLog,
    pointer: Vec2,
}

fn progress(path: &[Vec2], p: Vec2) -> (f32, f32, Vec2) {
    let mut best = (f32::INFINITY, 0.0, Vec2::ZERO);
    let mut along = 0.0;
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b - a).length();
        let t = ((p - a).dot(b - a) / (len * len)).clamp(0.0, 1.0);
        let d = (a + (b - a) * t - p).length();
        if d < best.0 {
            best = (d, along + t * len, (b - a) / len);
        }
        along += len;
    }
    (best.1 - best.0, along, best.2)
}

fn run(c: &mut Cand, input: ControlInput, ticks: u32) -> bool {
    for _ in 0..ticks {
        c.log.push(input);
        if c.sim.step(input) {
            return true;
        }
    }
    false
}

fn transit(c: &mut Cand, waypoints: &[Vec2], dwell: u32) {
    for &w in waypoints {
        loop {
            let d = w - c.pointer;
            let l = d.length();
            c.pointer = if l <= STEP { w } else { c.pointer + d * (STEP / l) };
            run(c, ControlInput::pointer(c.pointer), HOLD);
            if l <= STEP {
                break;
            }
        }
    }
    run(c, ControlInput::pointer(c.pointer), dwell);
}

fn covered(sim: &Simulation, block: usize, goal: usize, margin: f32) -> bool {
    let b = sim.workpiece_bounds(block);
    let g = sim.scene().goals[goal].position;
    let h = 0.2 + margin;
    b.min.x <= g.x - h && b.min.y <= g.y - h && b.max.x >= g.x + h && b.max.y >= g.y + h
}

fn score(sim: &Simulation, block: usize, path: &[Vec2]) -> f32 {
    let b = sim.workpiece_pose(block).0;
    let (prog, _, tangent) = progress(path, b);
    let mean = sim.swarm_moments().unwrap().mean;
    let stage = b - tangent * 2.0;
    prog - 0.15 * (mean - stage).length()
}

fn push(start: Cand, block: usize, goal: usize, path: &[Vec2], max_ticks: u32) -> Option<Cand> {
    let mut beam = vec![start];
    let t0 = beam[0].sim.tick();
    while beam[0].sim.tick() < t0 + max_ticks {
        let mut next = Vec::new();
        for c in &beam {
            let b = c.sim.workpiece_pose(block).0;
            let mut actions: Vec<Option<Vec2>> = vec![None];
            for k in 0..16 {
                let a = k as f32 * std::f32::consts::PI / 8.0;
                for r in [0.8f32, 1.6, 2.6] {
                    actions.push(Some(b + Vec2::new(a.cos(), a.sin()) * r));
                }
            }
            for a in actions {
                let mut child = c.clone();
                let input = match a {
                    Some(p) => {
                        child.pointer = p;
                        ControlInput::pointer(p)
                    }
                    None => ControlInput::default(),
                };
                let won = run(&mut child, input, DECIDE);
                if won || covered(&child.sim, block, goal, 0.08) {
                    return Some(child);
                }
                let s = score(&child.sim, block, path);
                let bp = child.sim.workpiece_pose(block).0;
                let m = child.sim.swarm_moments().unwrap().mean;
                let bucket = ((bp.x * 4.0) as i32, (bp.y * 4.0) as i32, (m.x) as i32, (m.y) as i32);
                next.push((s, bucket, child));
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
        if best.tick() % 120 == 0 {
            eprintln!(
                "  tick {} block {:?} swarm {:?} score {:.2}",
                best.tick(),
                best.workpiece_pose(block).0,
                best.swarm_moments().unwrap().mean,
                score(best, block, path)
            );
        }
    }
    None
}

fn show(sim: &Simulation) {
    eprintln!("tick {} swarm {:?}", sim.tick(), sim.swarm_moments().unwrap().mean);
    for i in 0..6 {
        let (p, a) = sim.workpiece_pose(i);
        eprintln!("   block {i} ({:.2},{:.2}) {a:.2}", p.x, p.y);
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let ctl = args.get(1).cloned().unwrap_or("attractive".into());
    let sim = Simulation::for_trial(
        &games::varying_control::GAME,
        &ParameterValue::Choice(ctl.clone()),
        None,
        1,
    )
    .unwrap();
    let pointer = sim.swarm_moments().unwrap().mean;
    let mut c = Cand {
        sim,
        log: InputLog::new(),
        pointer,
    };
    let v = Vec2::new;
    transit(&mut c, &[v(16.5, 6.0), v(17.3, 11.0), v(17.3, 17.8), v(14.8, 17.8)], 30);
    show(&c.sim);
    let c = push(
        c,
        5,
        2,
        &[v(14.5, 15.0), v(15.5, 11.5), v(15.5, 9.2), v(10.5, 9.2)],
        3000,
    )
    .expect("push 1");
    show(&c.sim);
    let mut c = c;
    transit(
        &mut c,
        &[v(13.0, 6.0), v(3.0, 6.0), v(2.2, 11.0), v(2.2, 17.8), v(4.6, 17.8)],
        30,
    );
    show(&c.sim);
    let c = push(c, 0, 1, &[v(4.5, 15.0), v(4.0, 11.5), v(4.0, 9.2), v(9.5, 9.2)], 3000).expect("push 2");
    show(&c.sim);
}
