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
