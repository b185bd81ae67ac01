//! The world of the two block games, "Varying noise" (the original's pyramid building) and "Varying
//! control" (docs/original.md P2.3, P2.4): the outer frame, a short wall across the middle, six
//! square blocks below it and a pyramid of goal squares sitting on top of it. The geometry is
//! in the two games' files; here is what the drawing adds, and the tests of the block cover.

/// The goals are drawn this many times their size (the original's 2.2×, 0.88 units): the
/// tested goal is a 0.4 square a block must contain, the drawn one what a player aims at.
pub const GOAL_DRAW_SCALE: f32 = 2.2;

#[cfg(test)]
mod tests {
    use crate::Vec2;

    /// The six goals of the full pyramid, from the file.
    fn six_goals() -> Vec<Vec2> {
        let scene = varying_noise::GAME.scene(&ParameterValue::Integer(0), None, 1).unwrap();
        scene.goals.iter().map(|g| g.position).collect()
    }
    use crate::game::ParameterValue;
    use crate::games::{varying_control, varying_noise};
    use crate::input::ControlInput;
    use crate::sim::Simulation;

    /// The varying-noise scene (no noise) with block i placed at `place(i)`.
    fn placed(place: impl Fn(usize) -> Option<Vec2>) -> Simulation {
        let mut scene = varying_noise::GAME.scene(&ParameterValue::Integer(0), None, 1).unwrap();
        for (i, block) in scene.workpieces.iter_mut().enumerate() {
            if let Some(p) = place(i) {
                block.position = p;
            }
        }
        Simulation::new(scene, 1)
    }

    #[test]
    fn six_blocks_on_the_six_goals_win_and_five_do_not() {
        let goals = six_goals();
        let goal = |i: usize| goals[i];
        // Each block exactly on its goal (the physics separates touching blocks a little,
        // well within the 0.3 slack).
        let mut sim = placed(|i| Some(goal(i)));
        assert!(sim.step(ControlInput::default()), "all six covered");
        let mut sim = placed(|i| (i != 2).then(|| goal(i)));
        sim.step(ControlInput::default());
        assert!(!sim.is_won());
        let cover = sim.block_cover();
        assert_eq!(cover.goals.iter().filter(|g| **g).count(), 5);
        assert!(!cover.robots[2], "the block left below the wall covers nothing");
    }

    #[test]
    fn a_block_off_by_more_than_the_slack_does_not_cover() {
        // A goal's half is 0.2 and a block's 0.5: the block's centre may be 0.3 off.
        let goals = six_goals();
        let goal = |i: usize| goals[i];
        let sim = placed(|i| {
            Some(if i == 0 {
                goal(0) + Vec2::new(0.35, 0.0)
            } else {
                goal(i)
            })
        });
        assert!(!sim.block_cover().goals[0]);
        let sim = placed(|i| {
            Some(if i == 0 {
                goal(0) + Vec2::new(0.25, 0.0)
            } else {
                goal(i)
            })
        });
        assert!(sim.block_cover().goals[0]);
    }

    #[test]
    fn the_mouse_controllers_pull_push_and_steer_the_swarm() {
        let mean = |sim: &Simulation| sim.swarm_moments().unwrap().mean;
        let run = |name: &str, pointer: Vec2| {
            let scene = varying_control::GAME
                .scene(&ParameterValue::Choice(name.into()), None, 1)
                .unwrap();
            let mut sim = Simulation::new(scene, 1);
            let start = mean(&sim);
            for _ in 0..30 {
                sim.step(ControlInput::pointer(pointer));
            }
            (start, mean(&sim))
        };
        // The grid's mean is (9.8, 5.8); the pointer 3 units to its left.
        let left = Vec2::new(6.8, 5.8);
        let (start, end) = run("attractive", left);
        assert!(
            end.x < start.x - 0.5,
            "attractive pulls toward the pointer: {start} → {end}"
        );
        let (start, end) = run("repulsive", left);
        assert!(end.x > start.x + 0.5, "repulsive pushes away: {start} → {end}");
        // Global: the direction from the field's centre, wherever the robots are.
        let (start, end) = run("global", Vec2::new(10.0, 2.0));
        assert!(
            end.y < start.y - 0.5 && (end.x - start.x).abs() < 0.1,
            "global moves up: {start} → {end}"
        );
        // Button up: no force at all.
        let scene = varying_control::GAME
            .scene(&ParameterValue::Choice("global".into()), None, 1)
            .unwrap();
        let mut sim = Simulation::new(scene, 1);
        let before = sim.state_hash();
        sim.step(ControlInput::default());
        let mut still = Simulation::new(
            varying_control::GAME
                .scene(&ParameterValue::Choice("global".into()), None, 1)
                .unwrap(),
            1,
        );
        still.step(ControlInput::keys(crate::input::Keys::RIGHT));
        assert_eq!(sim.state_hash(), still.state_hash(), "keys do nothing in a mouse game");
        assert_ne!(before, sim.state_hash(), "the tick still counts");
    }
}
