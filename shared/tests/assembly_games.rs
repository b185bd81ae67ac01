//! The 2017 games written as experiment files (`experiments/peg-in-hole.json`,
//! `assembly.json`): their compound pieces weigh what Box2D's overlapping fixtures did
//! (6.755, 6.509), the dished goal is a static body, and their win tests compare body
//! origins: peg-in-hole is won with the block seated in the notch and not 0.2 short,
//! assembly with the origins 0.03 apart and not 0.15. Assembly labels its noise with the
//! true ratio to its control force of 8 (625 %).

mod common;

use swarm_core::experiment;
use swarm_core::game::{GameDefinition, ParameterValue, Scene};
use swarm_core::sim::Simulation;
use swarm_core::Vec2;

const PEG_IN_HOLE: &str = include_str!("../../experiments/peg-in-hole.json");
const ASSEMBLY: &str = include_str!("../../experiments/assembly.json");

fn scene(game: &GameDefinition, level: u32) -> Scene {
    game.scene(&ParameterValue::Integer(level), None, 1).unwrap()
}

/// One tick of `scene` with its pieces placed at (position, angle).
fn won_with(scene: Scene, poses: &[(Vec2, f32)]) -> bool {
    common::won_with(scene, poses, Vec2::new(2.0, 10.0))
}

#[test]
fn peg_in_hole_is_won_with_the_block_seated_in_the_notch() {
    let game = experiment::load(PEG_IN_HOLE).unwrap();
    let s = scene(&game, 40);
    assert_eq!((s.robots.len(), s.obstacles.len(), s.workpieces.len()), (40, 3, 1));
    let quarter = -std::f32::consts::FRAC_PI_2;
    assert!(won_with(s.clone(), &[(Vec2::new(18.0, 3.5), quarter)]), "seated");
    assert!(
        !won_with(s.clone(), &[(Vec2::new(17.8, 3.5), quarter)]),
        "0.2 short of the notch"
    );
    // Area 5.196 + 1.559 at density 1.
    let sim = Simulation::new(s, 1);
    assert!(
        (sim.workpiece_mass(0) - 6.755).abs() < 0.01,
        "{}",
        sim.workpiece_mass(0)
    );
}

#[test]
fn assembly_is_won_when_the_origins_meet_and_its_pieces_weigh_as_in_box2d() {
    let game = experiment::load(ASSEMBLY).unwrap();
    let s = scene(&game, 0);
    let pi = std::f32::consts::PI;
    let at = Vec2::new(10.0, 10.0);
    assert!(
        won_with(s.clone(), &[(at, 0.0), (at + Vec2::new(0.03, 0.0), pi)]),
        "interlocked"
    );
    assert!(
        !won_with(s.clone(), &[(at, 0.0), (at + Vec2::new(0.15, 0.0), pi)]),
        "0.15 apart"
    );
    // The four fixtures overlap; Box2D counted the overlaps twice (6.509 against a true 5.115).
    let sim = Simulation::new(s, 1);
    assert!(
        (sim.workpiece_mass(0) - 6.509).abs() < 0.01,
        "{}",
        sim.workpiece_mass(0)
    );
    assert!((sim.workpiece_mass(1) - 6.509).abs() < 0.01);
}

#[test]
fn assembly_labels_its_noise_with_the_true_ratio_to_the_control_force() {
    let game = experiment::load(ASSEMBLY).unwrap();
    let s = scene(&game, 625);
    let control = s.robots[0].max_force;
    assert!((control - 8.0).abs() < 1e-5, "50 · r²/0.25 at r = 0.2: {control}");
    assert!(
        (s.noise_max_force - 50.0).abs() < 1e-4,
        "the original's largest noise, 10 · 5.0"
    );
    assert!((s.noise_max_force / control - 6.25).abs() < 1e-5);
}
