//! Measures one step of docs/controller.md's "which change buys what" table: the `ours`
//! preset (or PRESET) with its added switches overridden from the environment, over seeds
//! SEED.. (N of them, default 1..=100) on two threads; prints deliveries, mean ± SD and median
//! of the delivered trials' seconds (as `swarmcontrol sweep` computes them) and the slow or
//! failed seeds. Overrides as `swarm_tests::config_overrides` reads them (FALLBACK, RGLIMIT,
//! RHO0; ROBOTS, NOISE, SHAPE).
//! `FALLBACK=1 RGLIMIT=0 RHO0=3 cargo run --release -p swarm-tests --example ours_steps`
use std::sync::atomic::{AtomicU64, Ordering};
use swarm_core::controller::ai_trial::{run_journal, AiOutcome};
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
    let next = AtomicU64::new(0);
    let res = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= n {
                    break;
                }
                let t = run_journal(&c, &planner, first + i);
                res.lock().unwrap().push((first + i, t.outcome, t.seconds()));
            });
        }
    });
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
