//! Searches for a winning input log of the maze by beam search: every DECIDE ticks each of
//! the BEAM best candidates (clones of the simulation) tries every key combination, and the
//! best children by progress along the maze, one per (progress, swarm position) bucket, go on. It proves that a game is winnable through the keyboard input path and
//! produces won records for the replay fixtures. Prints the record as JSON on stdout.
//! `cargo run --release -p swarm-tests --example plan_maze -- 30` (varying number, N = 30),
//! `… -- mean varying-visualization 7` (a game of the maze with its parameter and seed).

use swarm_core::game::ParameterValue;
use swarm_core::games;
use swarm_core::input::{ControlInput, InputLog};
use swarm_core::record::{Outcome, TrialRecord};
use swarm_core::sim::Simulation;
use swarm_core::Vec2;
use swarm_tests::maze_driver::swarm_mean;

const DECIDE: u32 = 60;
const BEAM: usize = 64;
const KEYS: [u8; 9] = [0, 1, 2, 4, 8, 5, 6, 9, 10];

/// The hexagon's way through the S-maze, corridor by corridor.
const PATH: [Vec2; 6] = [
    Vec2::new(10.0, 16.5),
    Vec2::new(17.3, 16.3),
    Vec2::new(17.3, 9.6),
    Vec2::new(2.7, 9.6),
    Vec2::new(2.7, 3.4),
    Vec2::new(17.6, 3.4),
];

/// How far along PATH the point is (arc length of its closest point), minus its distance
/// from the path.
fn progress(p: Vec2) -> f32 {
    let (along, off) = swarm_tests::planning::along(&PATH, p);
    along - off
}

fn run(sim: &mut Simulation, keys: u8, ticks: u32) -> bool {
    (0..ticks).any(|_| sim.step(ControlInput::keys(keys)))
}

fn score(sim: &Simulation) -> f32 {
    if sim.is_won() {
        return f32::INFINITY;
    }
    // The hexagon's progress, and a little for the swarm being just behind it along the
    // path: that term is what lets the search regroup when pushing gains nothing.
    let object = progress(sim.workpiece_pose(0).0);
    object - SWARM_WEIGHT * (swarm_mean(sim) - point_at(object - BEHIND)).length()
}

/// The point of PATH at arc length `s`.
fn point_at(mut s: f32) -> Vec2 {
    for w in PATH.windows(2) {
        let len = (w[1] - w[0]).length();
        if s <= len {
            return w[0] + (w[1] - w[0]) * (s.max(0.0) / len);
        }
        s -= len;
    }
    PATH[PATH.len() - 1]
}

/// How much a unit of the swarm's distance from its best place costs, against a unit of the
/// hexagon's progress.
const SWARM_WEIGHT: f32 = 0.15;
/// Where along the path (behind the hexagon) the swarm is best placed.
const BEHIND: f32 = 2.5;

/// One candidate of the beam: a simulation and the keys that led to it.
#[derive(Clone)]
struct Candidate {
    sim: Simulation,
    keys: Vec<u8>,
}

fn main() {
    // Arguments: PARAMETER [GAME [SEED [VARIANT]]]; the game defaults to varying-number.
    let args: Vec<String> = std::env::args().collect();
    let game = games::find(args.get(2).map_or("varying-number", String::as_str)).expect("a maze game");
    let raw = args.get(1).map_or("30", String::as_str);
    let parameter = raw
        .parse()
        .map_or_else(|_| ParameterValue::Choice(raw.to_owned()), ParameterValue::Integer);
    let seed: u64 = args.get(3).map_or(1, |s| s.parse().unwrap());
    let variant = args.get(4).cloned();
    let start = Simulation::for_trial(game, &parameter, variant.as_deref(), seed).unwrap();
    let mut beam = vec![Candidate {
        sim: start,
        keys: vec![],
    }];
    let mut winner = None;
    'search: while beam[0].sim.tick() < game.max_ticks {
        let mut next: Vec<(f32, (i32, i32, i32), Candidate)> = Vec::new();
        for c in &beam {
            for &k in &KEYS {
                let mut child = c.clone();
                child.keys.push(k);
                if run(&mut child.sim, k, DECIDE) {
                    winner = Some(child);
                    break 'search;
                }
                let object = progress(child.sim.workpiece_pose(0).0);
                let mean = swarm_mean(&child.sim);
                // Diversity: one candidate per (hexagon progress, swarm cell), so the beam
                // keeps swarms that are regrouping instead of only the greediest pushes.
                let bucket = ((object * 2.0) as i32, mean.x as i32, mean.y as i32);
                next.push((score(&child.sim), bucket, child));
            }
        }
        next.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut seen = std::collections::HashSet::new();
        beam = next
            .into_iter()
            .filter(|(_, bucket, _)| seen.insert(*bucket))
            .take(BEAM)
            .map(|(_, _, c)| c)
            .collect();
        let best = &beam[0].sim;
        if best.tick().is_multiple_of(600) {
            let o = best.workpiece_pose(0).0;
            eprintln!(
                "tick {:6} best object ({:.2},{:.2}) progress {:.2}",
                best.tick(),
                o.x,
                o.y,
                progress(o)
            );
        }
    }
    let (won, c) = match winner {
        Some(c) => (true, c),
        None => (false, beam.swap_remove(0)),
    };
    eprintln!("{} at tick {}", if won { "WON" } else { "not won" }, c.sim.tick());
    let mut log = InputLog::new();
    let mut sim = Simulation::for_trial(game, &parameter, variant.as_deref(), seed).unwrap();
    'replay: for k in c.keys {
        for _ in 0..DECIDE {
            let input = ControlInput::keys(k);
            log.push(input);
            if sim.step(input) {
                break 'replay;
            }
        }
    }
    assert_eq!(sim.is_won(), won, "the replayed log must reach the searched state");
    let record = TrialRecord {
        game: game.name.into(),
        variant,
        parameter,
        seed,
        outcome: if won { Outcome::Won } else { Outcome::Abandoned },
        completion_ticks: sim.tick(),
        input: log,
        end_reason: None,
    };
    println!("{}", serde_json::to_string(&record).unwrap());
}
