//! What the 2017 games' tests share: a scene's pieces set at given poses and tested once.

use swarm_core::game::Scene;
use swarm_core::input::ControlInput;
use swarm_core::sim::Simulation;
use swarm_core::Vec2;

/// One tick of `scene` with its pieces placed at (position, angle), one robot at
/// `robot_at` (out of the pieces' way) and no noise: whether it is won.
pub fn won_with(mut scene: Scene, poses: &[(Vec2, f32)], robot_at: Vec2) -> bool {
    for (piece, &(position, angle)) in scene.workpieces.iter_mut().zip(poses) {
        piece.position = position;
        piece.angle = angle;
    }
    scene.robots.truncate(1);
    scene.robots[0].position = robot_at;
    scene.noise_max_force = 0.0;
    let mut sim = Simulation::new(scene, 1);
    sim.step(ControlInput::default())
}
