//! "Foraging" (docs/original.md P2.6): a hundred small robots, steered with the mouse as in
//! "Varying control", gather fifty food items scattered over the S-maze and bring them home. A
//! robot that touches food carries it (it grows 1.5× and turns light blue); a carrier that reaches
//! the home circle drops it. The trial is won when 90 % (45 items) are home.
//!
//! Departures: food is placed uniformly on [0.5, 19.5]² outside the home quadrant as the
//! original did, but a position where the item would overlap a wall is drawn again (the
//! original could put food inside a wall, where no robot reaches it, making 90 % sometimes
//! impossible). A carrier keeps its mass when it grows; a carrier touching more food pushes
//! it (one item per trip).

use crate::game::GameDefinition;

/// The game; its one source of truth is `shared/experiments/foraging.json`.
pub static GAME: std::sync::LazyLock<GameDefinition> =
    std::sync::LazyLock::new(|| crate::games::builtin(include_str!("../../experiments/foraging.json")));

#[cfg(test)]
mod tests {
    use super::*;
    use crate::game::ParameterValue;
    use crate::input::ControlInput;
    use crate::sim::Simulation;

    #[test]
    fn food_lies_outside_home_and_clear_of_walls() {
        for seed in 0..50 {
            let scene = GAME
                .scene(&ParameterValue::Choice("global".into()), None, seed)
                .unwrap();
            assert_eq!(scene.workpieces.len(), 50);
            for f in &scene.workpieces {
                let p = f.position;
                assert!(
                    !(p.x < 10.0 && p.y > 13.0 && p.y < 20.0),
                    "food in the home quadrant at {p}"
                );
                let on_wall = scene
                    .walls
                    .iter()
                    .any(|w| (p.x - w.center.x).abs() < w.half.x + 0.3 && (p.y - w.center.y).abs() < w.half.y + 0.3);
                assert!(!on_wall, "food on a wall at {p}");
                assert!((0.5..19.5).contains(&f.position.x) && (0.5..19.5).contains(&f.position.y));
            }
        }
    }

    #[test]
    fn touching_food_makes_a_carrier_and_home_takes_the_food() {
        // Pull the whole swarm up with the attractive tip above home: robots near food
        // pick it up, and carriers that come back into home drop it.
        let scene = GAME.scene(&ParameterValue::Choice("global".into()), None, 3).unwrap();
        let mut sim = Simulation::new(scene, 3);
        // Global toward the top right: the swarm leaves home and sweeps the bottom corridor.
        for _ in 0..240 {
            sim.step(ControlInput::pointer(crate::Vec2::new(19.0, 10.0)));
        }
        let carriers = (0..100).filter(|&i| sim.is_carrying(i)).count();
        let gone = (0..50).filter(|&i| !sim.workpiece_present(i)).count();
        assert!(carriers > 0, "sweeping the corridor picks food up");
        assert_eq!(carriers, gone, "each item taken makes one carrier");
        let grown = (0..100).find(|&i| sim.is_carrying(i)).unwrap();
        assert!((sim.robot_radius(grown) - 0.45).abs() < 1e-6);
        // And back home (global toward the bottom left).
        for _ in 0..400 {
            sim.step(ControlInput::pointer(crate::Vec2::new(1.0, 19.0)));
        }
        assert!(sim.food_collected() > 0, "carriers back home drop their food");
        let still = (0..100).filter(|&i| sim.is_carrying(i)).count() as u32;
        let gone = (0..50).filter(|&i| !sim.workpiece_present(i)).count() as u32;
        assert_eq!(
            still + sim.food_collected(),
            gone,
            "every item taken is carried or home"
        );
    }
}
