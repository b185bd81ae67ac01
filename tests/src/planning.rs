//! Pieces every planner in `examples/` needs: the geometry test for paths around walls and
//! blocks, and turning a finished search into a checked, printed trial record.

use swarm_core::game::{GameDefinition, ParameterValue};
use swarm_core::input::InputLog;
use swarm_core::record::{replay, Outcome, TrialRecord};
use swarm_core::sim::Simulation;
use swarm_core::Vec2;

/// Whether the segment a–b passes through the inside of the rectangle `min`–`max` (slab
/// test; touching an edge or a corner does not count).
pub fn segment_crosses_rect(a: Vec2, b: Vec2, min: Vec2, max: Vec2) -> bool {
    let eps = 1e-3;
    let (lo, hi) = (min + Vec2::splat(eps), max - Vec2::splat(eps));
    let d = b - a;
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    for (p, dp, l, h) in [(a.x, d.x, lo.x, hi.x), (a.y, d.y, lo.y, hi.y)] {
        if dp.abs() < 1e-9 {
            if p <= l || p >= h {
                return false;
            }
        } else {
            let (u0, u1) = ((l - p) / dp, (h - p) / dp);
            t0 = t0.max(u0.min(u1));
            t1 = t1.min(u0.max(u1));
            if t0 >= t1 {
                return false;
            }
        }
    }
    true
}

/// The record of a planned trial that ended in `sim` after `log`: it must be won within
/// the game's time limit and replay to the same win, or the planner panics. Printed as JSON
/// on stdout (the fixture), the result on stderr.
pub fn print_won_record(
    game: &GameDefinition,
    variant: Option<&str>,
    parameter: ParameterValue,
    seed: u64,
    sim: &Simulation,
    log: InputLog,
) -> TrialRecord {
    assert!(
        sim.is_won(),
        "{}: the plan did not win (tick {})",
        game.name,
        sim.tick()
    );
    assert!(sim.tick() <= game.max_ticks);
    let record = TrialRecord {
        game: game.name.into(),
        variant: variant.map(str::to_owned),
        parameter,
        seed,
        outcome: Outcome::Won,
        completion_ticks: sim.tick(),
        input: log,
        end_reason: None,
    };
    let replayed = replay(&record).expect("the record replays");
    assert_eq!(
        (replayed.outcome, replayed.ticks),
        (Outcome::Won, record.completion_ticks),
        "the replay must win on the same tick"
    );
    eprintln!("{}: won at tick {}", game.name, record.completion_ticks);
    println!("{}", serde_json::to_string(&record).expect("a record serialises"));
    record
}

/// Length of the shortest way from `a` to `b` that passes through the inside of none of the
/// rectangles (`min`, `max`): straight if nothing is in the way, else over the rectangles'
/// corners (a visibility graph). Touching a rectangle's side is allowed, so `b` may lie on
/// one. A start inside a rectangle first leaves it by its nearest side. Infinite if there is
/// no way.
pub fn geodesic_around(rects: &[(Vec2, Vec2)], a: Vec2, b: Vec2) -> f32 {
    let mut a = a;
    let mut extra = 0.0;
    for &(min, max) in rects {
        if a.x > min.x && a.x < max.x && a.y > min.y && a.y < max.y {
            let exits = [
                (a.x - min.x, Vec2::new(min.x, a.y)),
                (max.x - a.x, Vec2::new(max.x, a.y)),
                (a.y - min.y, Vec2::new(a.x, min.y)),
                (max.y - a.y, Vec2::new(a.x, max.y)),
            ];
            let (d, out) = exits
                .into_iter()
                .min_by(|p, q| p.0.total_cmp(&q.0))
                .expect("four sides");
            extra += d;
            a = out;
        }
    }
    let clear = |p: Vec2, q: Vec2| rects.iter().all(|&(min, max)| !segment_crosses_rect(p, q, min, max));
    if clear(a, b) {
        return extra + (b - a).length();
    }
    let mut nodes = vec![a, b];
    nodes.extend(
        rects
            .iter()
            .flat_map(|&(min, max)| [min, Vec2::new(max.x, min.y), max, Vec2::new(min.x, max.y)]),
    );
    let n = nodes.len();
    let mut dist = vec![f32::INFINITY; n];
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
            if !done[w] && clear(nodes[u], nodes[w]) {
                dist[w] = dist[w].min(dist[u] + (nodes[w] - nodes[u]).length());
            }
        }
    }
    extra + dist[1]
}

/// Arc length along `path` of the point's closest point, and its distance from the path.
pub fn along(path: &[Vec2], p: Vec2) -> (f32, f32) {
    let mut best = (f32::INFINITY, 0.0);
    let mut s = 0.0;
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b - a).length();
        let t = ((p - a).dot(b - a) / (len * len)).clamp(0.0, 1.0);
        let d = (a + (b - a) * t - p).length();
        if d < best.0 {
            best = (d, s + t * len);
        }
        s += len;
    }
    (best.1, best.0)
}
