//! Issue 7's physics benchmark, the native half (`bench/physics.sh` runs it all):
//!
//! * `bench_physics --export N` prints the scene with N robots as JSON for the JavaScript
//!   engines (`bench/physics/engines/*.mjs`): walls as boxes, robots, the hexagon, the
//!   materials, the damping each engine needs, the noise and the control vector per tick.
//! * `bench_physics [--n 100,500,2000,10000] [--ticks 3000] [--rounds 3] [--json FILE]`
//!   steps our core natively: per-tick times, the median over the ticks of a run and the
//!   median of those over the runs, the final-state hash (which the wasm builds must
//!   reproduce), and the heap allocations per tick.
//!
//! The scene, the schedule and the stepping are `client/src/bench_physics.rs`, included
//! here by path, so the wasm build and this run cannot drift apart.
//! * `bench_physics --trace N` prints where the swarm and the hexagon are after each phase.
//!
//!   cargo run --release -p swarm-tests --example bench_physics -- --n 500

// Not every item is used natively (the tick counter is for Node).
#[allow(dead_code)]
#[path = "../../client/src/bench_physics.rs"]
mod bench_physics;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use bench_physics::{keys_at, noise_per_force, scene, Bench, SCHEDULE, SEED, TICKS};
use serde_json::{json, Value};
use swarm_core::contact_margins::length_unit;
use swarm_core::dynamics::rapier_damping;
use swarm_core::game::{InputModel, Shape};
use swarm_core::hash::format_hash;
use swarm_core::input::{KeyboardModel, Keys};
use swarm_core::time::DT;

/// Counts heap allocations, to show that a tick allocates nothing (or what it does).
struct CountingAlloc;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

unsafe impl GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: CountingAlloc = CountingAlloc;

fn key_names(keys: u8) -> Vec<&'static str> {
    [
        (Keys::LEFT, "left"),
        (Keys::RIGHT, "right"),
        (Keys::UP, "up"),
        (Keys::DOWN, "down"),
    ]
    .into_iter()
    .filter(|(bit, _)| keys & bit != 0)
    .map(|(_, name)| name)
    .collect()
}

/// The scene with `n` robots as the JavaScript engines build it.
fn export(n: u32, ticks: u32) -> Value {
    let scene = scene(n);
    let m = scene.materials;
    let hexagon = &scene.workpieces[0];
    let Shape::Polygon { vertices } = &hexagon.shape else {
        unreachable!("the hexagon is a polygon")
    };
    let InputModel::Keyboard { ramp_ticks } = scene.input else {
        unreachable!("varying number is a keyboard game")
    };
    let mut keyboard = KeyboardModel::new(ramp_ticks);
    let control: Vec<f32> = (0..ticks)
        .flat_map(|t| {
            let u = keyboard.control(Keys(keys_at(t)));
            [u.x, u.y]
        })
        .collect();
    let radius = scene.robots[0].radius;
    let force = scene.robots[0].max_force;
    // Box2DWeb damps with v *= 1 − dt·c; planck and rapier with v *= 1/(1 + dt·c'), which
    // reach the same terminal speed with c' = c/(1 − dt·c) (docs/decisions.md, "Physics").
    let damping = |c: f32| json!({ "box2d": c, "implicit": rapier_damping(c) });
    json!({
        "n": n,
        "ticks": ticks,
        "dt": DT,
        "seed": SEED,
        "gravity": [0.0, 0.0],
        // Contact margins scaled to the robots, as our core does (shared/src/contact_margins.rs):
        // rapier's lengthUnit, planck's lengthUnitsPerMeter, Box2DWeb's length tolerances.
        "length_unit": length_unit(radius),
        "material": {
            "friction": m.robot.friction,
            "restitution": m.robot.restitution,
            "box2d_mixing": m.box2d_mixing,
        },
        "walls": scene.walls.iter().map(|w| json!({
            "x": w.center.x, "y": w.center.y, "hx": w.half.x, "hy": w.half.y,
        })).collect::<Vec<_>>(),
        "robots": {
            "radius": radius,
            "density": m.robot_density,
            "force": force,
            "damping": damping(m.robot_damping_box2d),
            "positions": scene.robots.iter().flat_map(|r| [r.position.x, r.position.y]).collect::<Vec<_>>(),
        },
        "hexagon": {
            "x": hexagon.position.x,
            "y": hexagon.position.y,
            "angle": hexagon.angle,
            "density": hexagon.density,
            "damping": damping(hexagon.damping_box2d),
            "vertices": vertices.iter().flat_map(|v| [v.x, v.y]).collect::<Vec<_>>(),
        },
        "noise": {
            "max_force": scene.noise_max_force,
            "per_unit_force": noise_per_force(),
            "law": "per robot per tick: magnitude U[0, max_force], direction U[0, 2π), added to the control force",
        },
        "input": {
            "ramp_ticks": ramp_ticks,
            "phases": SCHEDULE.iter().map(|(end, keys, _)| json!({ "until": end, "keys": key_names(*keys) })).collect::<Vec<_>>(),
            "control": control,
            "law": "force on every robot = control[t] · robots.force (+ noise); +y is down",
        },
    })
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let k = values.len() / 2;
    if values.len() % 2 == 1 {
        values[k]
    } else {
        (values[k - 1] + values[k]) / 2.0
    }
}

struct Run {
    median_ms: f64,
    mean_ms: f64,
    allocations_per_tick: f64,
    hash: u64,
    summary: [f32; 5],
}

fn run(n: u32, ticks: u32) -> Run {
    let mut bench = Bench::new(n);
    let mut times = Vec::with_capacity(ticks as usize);
    let allocations = ALLOCATIONS.load(Ordering::Relaxed);
    for _ in 0..ticks {
        let started = Instant::now();
        bench.step(1);
        times.push(started.elapsed().as_secs_f64() * 1e3);
    }
    let allocations = ALLOCATIONS.load(Ordering::Relaxed) - allocations;
    let mean_ms = times.iter().sum::<f64>() / times.len() as f64;
    Run {
        median_ms: median(&mut times),
        mean_ms,
        allocations_per_tick: allocations as f64 / f64::from(ticks),
        hash: bench.state_hash(),
        summary: bench.summary(),
    }
}

/// Where the swarm and the hexagon are at the end of each phase of the schedule.
fn trace(n: u32) {
    let mut bench = Bench::new(n);
    for (end, keys, name) in SCHEDULE {
        bench.step(end - bench.tick());
        let [mx, my, hx, hy, angle] = bench.summary();
        println!("tick {end:5} after {name:<5} (keys {keys:2}): swarm mean ({mx:5.2}, {my:5.2}), hexagon ({hx:5.2}, {hy:5.2}) at {angle:+.2} rad");
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let value = |flag: &str| args.iter().position(|a| a == flag).map(|i| args[i + 1].clone());
    let ticks: u32 = value("--ticks").map_or(TICKS, |t| t.parse().expect("--ticks TICKS"));
    if let Some(n) = value("--export") {
        let n = n.parse().expect("--export N");
        println!("{}", export(n, ticks));
        return;
    }
    if let Some(n) = value("--trace") {
        trace(n.parse().expect("--trace N"));
        return;
    }
    let ns: Vec<u32> = value("--n").map_or(vec![100, 500, 2000, 10_000], |list| {
        list.split(',').map(|n| n.parse().expect("--n N,N,…")).collect()
    });
    let rounds: usize = value("--rounds").map_or(3, |r| r.parse().expect("--rounds R"));

    println!("| n | median ms/tick | per round | mean ms/tick | allocations/tick | final hash |");
    println!("|---|---|---|---|---|---|");
    let mut results = Vec::new();
    for &n in &ns {
        let runs: Vec<Run> = (0..rounds).map(|_| run(n, ticks)).collect();
        assert!(
            runs.windows(2).all(|w| w[0].hash == w[1].hash),
            "n = {n}: the native runs disagree"
        );
        let mut medians: Vec<f64> = runs.iter().map(|r| r.median_ms).collect();
        let per_round: Vec<String> = medians.iter().map(|m| format!("{m:.3}")).collect();
        let median_ms = median(&mut medians);
        let mean_ms = runs.iter().map(|r| r.mean_ms).sum::<f64>() / runs.len() as f64;
        let last = &runs[runs.len() - 1];
        println!(
            "| {n} | {median_ms:.3} | {} | {mean_ms:.3} | {:.2} | {} |",
            per_round.join(", "),
            last.allocations_per_tick,
            format_hash(last.hash)
        );
        results.push(json!({
            "n": n,
            "ticks": ticks,
            "median_ms": median_ms,
            "round_medians_ms": runs.iter().map(|r| r.median_ms).collect::<Vec<_>>(),
            "mean_ms": mean_ms,
            "allocations_per_tick": last.allocations_per_tick,
            "hash": format_hash(last.hash),
            "summary": last.summary,
        }));
    }
    if let Some(path) = value("--json") {
        std::fs::write(&path, serde_json::to_string_pretty(&results).unwrap()).expect("write --json FILE");
    }
}
