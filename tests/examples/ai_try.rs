use swarm_core::controller::ai_trial::run_journal;
use swarm_core::controller::config::Preset;
use swarm_core::controller::hybrid::SolvedPlanner;
use swarm_core::games::journal_maze;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let preset = Preset::from_name(args.get(1).map(String::as_str).unwrap_or("vi-pf-or")).unwrap();
    let n: u64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(10);
    let mut cfg = preset.config();
    if std::env::var("AS_CODED").is_ok() { cfg.fix_undefined_corner = false; cfg.fix_regather_latch = false; }
    let scene = journal_maze::scene_for(&cfg);
    let planner = SolvedPlanner::for_scene(&scene, &cfg).unwrap();
    for seed in 1..=n {
        let t0 = std::time::Instant::now();
        let t = run_journal(&cfg, &planner, seed);
        println!("seed {seed}: {:?} {:.1} s push {} var {} reg {} stuck {} ({:.1?})", t.outcome, t.seconds(), t.push_ticks, t.variance_ticks, t.regather_ticks, t.stuck_ticks, t0.elapsed());
    }
}
