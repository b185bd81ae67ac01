//! Plays "Robot positioning" with one robot by holding the arrows toward the goal (the mean
//! controller, per axis with a 0.05 dead band) and prints the won record as JSON on stdout.
//! With one robot the obstacle does not matter; with more, one global input has to use it
//! to pull the robots apart, which is the game. `cargo run --release -p swarm-tests
//! --example plan_robot_positioning > tests/fixtures/won-robot-positioning-n1.json`

use swarm_core::game::ParameterValue;
use swarm_core::games::robot_positioning;
use swarm_core::input::{ControlInput, InputLog, Keys};
use swarm_core::sim::Simulation;
use swarm_tests::planning::print_won_record;

fn main() {
    let game = &robot_positioning::GAME;
    let parameter = ParameterValue::Integer(1);
    let seed = 1;
    let mut sim = Simulation::for_trial(game, &parameter, None, seed).expect("a valid trial");
    let goal = sim.scene().goals[0].position;
    let mut log = InputLog::new();
    while sim.tick() < game.max_ticks {
        let d = goal - sim.robot_position(0);
        let mut keys = 0;
        if d.x.abs() > 0.05 {
            keys |= if d.x > 0.0 { Keys::RIGHT } else { Keys::LEFT };
        }
        if d.y.abs() > 0.05 {
            keys |= if d.y > 0.0 { Keys::DOWN } else { Keys::UP };
        }
        let input = ControlInput::keys(keys);
        log.push(input);
        if sim.step(input) {
            break;
        }
    }
    print_won_record(game, None, parameter, seed, &sim, log);
}
