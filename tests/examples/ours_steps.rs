//! Measures one step of docs/controller.md's "which change buys what" table: the `ours`
//! preset (or PRESET) with its added switches overridden from the environment, over seeds
//! SEED.. (N of them, default 1..=100) on THREADS threads (default 2); prints deliveries, mean ± SD and median
//! of the delivered trials' seconds (as `swarmcontrol sweep` computes them) and the slow or
//! failed seeds, and for the lookahead preset the look-ahead's simulated ticks per trial
//! tick, the wall time per simulated second (per thread) and the longest single tick.
//! Overrides as `swarm_tests::config_overrides` reads them (FALLBACK, RGLIMIT,
//! RHO0; ROBOTS, NOISE, SHAPE).
//! `FALLBACK=1 RGLIMIT=0 RHO0=3 cargo run --release -p swarm-tests --example ours_steps`
use std::sync::atomic::{AtomicU64, Ordering};
use swarm_core::controller::ai_trial::{AiOutcome, AiRun};
use swarm_core::controller::autopilot::Autopilot;
use swarm_core::controller::config::Preset;
use swarm_core::controller::hybrid::SolvedPlanner;
use swarm_core::controller::world::scene_for;
use swarm_tests::config_overrides::{self, env};

fn main() {
    let c = config_overrides::from_env(
        Preset::from_name(&std::env::var("PRESET").unwrap_or("ours".into()))
            .expect("PRESET is a preset name")
            .config(),
    );
    let n: u64 = env("N").unwrap_or(100);
    let first: u64 = env("SEED").unwrap_or(1);
    let scene = scene_for(&c);
    let planner = SolvedPlanner::for_scene(&scene, &c).unwrap();
    let threads: usize = env("THREADS").unwrap_or(2);
    let trace: u32 = env("TRACE").unwrap_or(0);
    let next = AtomicU64::new(0);
    let res = std::sync::Mutex::new(Vec::new());
    let (ticks, ahead, longest) = (AtomicU64::new(0), AtomicU64::new(0), AtomicU64::new(0));
    let wall = std::time::Instant::now();
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= n {
                    break;
                }
                // run_journal's loop, keeping the autopilot to read the look-ahead's cost.
                let pilot = Autopilot::with_planner(c.clone(), planner.clone());
                let mut run = AiRun::new(scene_for(&c), pilot, first + i, c.timeout_ticks);
                loop {
                    let tick_start = std::time::Instant::now();
                    let done = run.step(None).is_some();
                    longest.fetch_max(tick_start.elapsed().as_micros() as u64, Ordering::Relaxed);
                    if done {
                        break;
                    }
                    let sim = run.sim();
                    if trace > 0 && sim.tick().is_multiple_of(trace) {
                        let (o, m) = (sim.workpiece_pose(0).0, sim.swarm_moments().unwrap().mean);
                        let d = run.pilot().decision().unwrap();
                        let push = run.pilot().push();
                        eprintln!(
                            "t {:6.1} object ({:5.2}, {:5.2}) mean ({:5.2}, {:5.2}) {:?} push {:?}",
                            sim.tick() as f32 / 60.0,
                            o.x,
                            o.y,
                            m.x,
                            m.y,
                            d.mode,
                            push
                        );
                    }
                }
                let t = run.trial().unwrap();
                ticks.fetch_add(u64::from(t.ticks), Ordering::Relaxed);
                let la = run.pilot().lookahead().map_or(0, |l| l.cost().0);
                ahead.fetch_add(la, Ordering::Relaxed);
                res.lock().unwrap().push((first + i, t.outcome, t.seconds()));
            });
        }
    });
    let (ticks, ahead) = (ticks.into_inner() as f64, ahead.into_inner() as f64);
    eprintln!(
        "look-ahead: {:.2} simulated ticks per trial tick; {:.3} s wall per simulated second per thread; longest tick {:.1} ms",
        ahead / ticks,
        wall.elapsed().as_secs_f64() * threads as f64 / (ticks / 60.0),
        longest.into_inner() as f64 / 1000.0
    );
    let mut r = res.into_inner().unwrap();
    r.sort_by_key(|x| x.0);
    let ok: Vec<f64> = r.iter().filter(|x| x.1 == AiOutcome::Delivered).map(|x| x.2).collect();
    let m = ok.iter().sum::<f64>() / ok.len() as f64;
    let sd = (ok.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (ok.len() as f64 - 1.0)).sqrt();
    let mut so = ok.clone();
    so.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let med = if so.len() % 2 == 1 {
        so[so.len() / 2]
    } else {
        (so[so.len() / 2 - 1] + so[so.len() / 2]) / 2.0
    };
    let bad: Vec<String> = r
        .iter()
        .filter(|x| x.1 != AiOutcome::Delivered || x.2 > 150.0)
        .map(|x| format!("{}:{}:{:.0}", x.0, x.1.as_str(), x.2))
        .collect();
    println!(
        "delivered {}/{} mean {:.1} ± {:.1} median {:.1} | slow/failed {}",
        ok.len(),
        n,
        m,
        sd,
        med,
        bad.join(" ")
    );
}
