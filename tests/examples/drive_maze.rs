//! Plays the maze with the scripted driver and prints where it got: a development aid for
//! tuning the driver and for regenerating the replay fixtures.
//! `cargo run --release -p swarm-tests --example drive_maze -- 100 42`

use swarm_core::game::ParameterValue;
use swarm_core::games::varying_number;
use swarm_core::input::{ControlInput, InputLog};
use swarm_core::sim::Simulation;
use swarm_core::Vec2;
use swarm_tests::maze_driver::MazeDriver;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: u32 = args.get(1).map_or(100, |a| a.parse().unwrap());
    let seed: u64 = args.get(2).map_or(1, |a| a.parse().unwrap());
    let variant = args.get(3).map(String::as_str);
    let game = &varying_number::GAME;
    let mut sim = Simulation::for_trial(game, &ParameterValue::Integer(n), variant, seed).unwrap();
    let mut driver = MazeDriver::default();
    let mut log = InputLog::new();
    let mut buf = Vec::new();
    let mut last = driver.waypoint;
    while sim.tick() < game.max_ticks {
        sim.robot_positions_into(&mut buf);
        let mean = buf.chunks(2).fold(Vec2::ZERO, |a, p| a + Vec2::new(p[0], p[1])) / sim.robot_count() as f32;
        let (object, _) = sim.workpiece_pose(0);
        let keys = driver.keys(object, mean);
        if driver.waypoint != last {
            println!("tick {:6} {} -> {}  object ({:.2},{:.2}) mean ({:.2},{:.2})", sim.tick(), last, driver.waypoint, object.x, object.y, mean.x, mean.y);
            last = driver.waypoint;
        }
        if sim.tick() % 600 == 0 { println!("  t {:6} wp {} object ({:.2},{:.2}) mean ({:.2},{:.2}) keys {}", sim.tick(), driver.waypoint, object.x, object.y, mean.x, mean.y, keys.0); }
        let input = ControlInput { keys };
        log.push(input);
        if sim.step(input) {
            println!("WON at tick {} ({:.1} s), {} runs, hash {:016x}", sim.tick(), sim.tick() as f64 / 60.0, log.runs().len(), sim.state_hash());
            return;
        }
    }
    let (object, _) = sim.workpiece_pose(0);
    println!("not won; object at ({:.2},{:.2})", object.x, object.y);
}
