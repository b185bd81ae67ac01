//! Plays the maze with the scripted driver and prints where it got: a development aid for
//! tuning the driver. `SNAP=600,1200` also writes SVG pictures of those ticks to /tmp.
//! `cargo run --release -p swarm-tests --example drive_maze -- 100 [variant]`

use swarm_core::game::{ParameterValue, Shape};
use swarm_core::games::varying_number;
use swarm_core::input::ControlInput;
use swarm_core::sim::Simulation;
use swarm_tests::maze_driver::{swarm_mean, MazeDriver};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: u32 = args.get(1).map_or(100, |a| a.parse().unwrap());
    let variant = args.get(2).map(String::as_str);
    let snaps: Vec<u32> =
        std::env::var("SNAP").map_or(vec![], |s| s.split(',').filter_map(|t| t.parse().ok()).collect());
    let game = &varying_number::GAME;
    let mut sim = Simulation::for_trial(game, &ParameterValue::Integer(n), variant, 1).unwrap();
    let mut driver = MazeDriver::default();
    let mut last = driver.phase();
    while sim.tick() < game.max_ticks {
        let mean = swarm_mean(&sim);
        let (object, _) = sim.workpiece_pose(0);
        let keys = driver.keys(object, mean);
        if driver.phase() != last || sim.tick().is_multiple_of(600) {
            println!(
                "tick {:6} {:<18} object ({:.2},{:.2}) mean ({:.2},{:.2}) keys {}",
                sim.tick(),
                driver.phase(),
                object.x,
                object.y,
                mean.x,
                mean.y,
                keys.0
            );
            last = driver.phase();
        }
        if snaps.contains(&sim.tick()) {
            snapshot(&sim);
        }
        if sim.step(ControlInput {
            keys,
            ..Default::default()
        }) {
            println!("WON at tick {} ({:.1} s)", sim.tick(), sim.tick() as f64 / 60.0);
            return;
        }
    }
    println!("not won");
}

/// Writes the scene as an SVG to /tmp/snap-TICK.svg.
fn snapshot(sim: &Simulation) {
    let mut svg = String::from("<svg xmlns='http://www.w3.org/2000/svg' width='600' height='600' viewBox='0 0 20 20'><rect width='20' height='20' fill='#eee'/>");
    for w in &sim.scene().walls {
        svg += &format!(
            "<rect x='{}' y='{}' width='{}' height='{}' fill='#555'/>",
            w.center.x - w.half.x,
            w.center.y - w.half.y,
            2.0 * w.half.x,
            2.0 * w.half.y
        );
    }
    let (p, a) = sim.workpiece_pose(0);
    if let Shape::Polygon { vertices } = &sim.scene().workpieces[0].shape {
        let (s, c) = (a.sin(), a.cos());
        let pts: Vec<String> = vertices
            .iter()
            .map(|v| format!("{},{}", p.x + c * v.x - s * v.y, p.y + s * v.x + c * v.y))
            .collect();
        svg += &format!("<polygon points='{}' fill='green'/>", pts.join(" "));
    }
    svg += "<circle cx='17' cy='3.35' r='3' fill='none' stroke='green' stroke-width='0.07'/>";
    let mut buf = Vec::new();
    sim.robot_positions_into(&mut buf);
    let r = sim.scene().robots[0].radius;
    for c in buf.chunks(2) {
        svg += &format!("<circle cx='{}' cy='{}' r='{}' fill='blue'/>", c[0], c[1], r);
    }
    svg += "</svg>";
    std::fs::write(format!("/tmp/snap-{}.svg", sim.tick()), svg).unwrap();
}
