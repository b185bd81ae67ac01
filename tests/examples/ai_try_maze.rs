use swarm_core::controller::ai_trial::run;
use swarm_core::controller::autopilot::Autopilot;
use swarm_core::controller::config::Preset;
use swarm_core::game::ParameterValue;
use swarm_core::games::varying_number;
fn main() {
    for n in [30u32, 100, 300] {
        for seed in 1..=4u64 {
            let scene = varying_number::GAME.scene(&ParameterValue::Integer(n), None, seed).unwrap();
            let pilot = Autopilot::for_scene(&scene, Preset::ViPfOr.config()).unwrap();
            let t = run(scene, pilot, seed, varying_number::GAME.max_ticks);
            println!("n {n} seed {seed}: {:?} {:.1} s push {} var {} reg {} stuck {}", t.outcome, t.seconds(), t.push_ticks, t.variance_ticks, t.regather_ticks, t.stuck_ticks);
        }
    }
}
