use std::time::Instant;
use swarm_core::game::ParameterValue;
use swarm_core::games;
use swarm_core::input::ControlInput;
use swarm_core::sim::Simulation;

fn main() {
    let game = &games::varying_noise::GAME;
    let mut sim = Simulation::for_trial(game, &ParameterValue::Integer(0), None, 1).unwrap();
    let t = Instant::now();
    for i in 0..6000 {
        sim.step(ControlInput::keys(if i % 200 < 100 { 5 } else { 10 }));
    }
    eprintln!("6000 steps {:?}", t.elapsed());
    let t = Instant::now();
    let mut v = Vec::new();
    for _ in 0..1000 {
        v.push(sim.clone());
    }
    eprintln!("1000 clones {:?}", t.elapsed());
    for i in 0..8 {
        eprintln!("robot {i} {:?}", sim.robot_position(i));
    }
    for i in 0..6 {
        eprintln!("block {i} {:?}", sim.workpiece_pose(i));
    }
}
