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

use crate::dynamics::OBJECT_DAMPING_BOX2D;
use crate::game::{
    robots_at, Carriers, GameDefinition, Goal, InputModel, Materials, ParameterDomain, ParameterValue, Scene, Shape,
    Wall, WinTest, Workpiece,
};
use crate::games::maze;
use crate::mouse::MouseController;
use crate::rng::SimRng;
use crate::time::TICK_HZ;
use crate::visualization::Visualization;
use crate::Vec2;

pub const ROBOTS: u32 = 100;
/// 0.5 · 6/√100.
pub const RADIUS: f32 = 0.3;
pub const FOOD: u32 = 50;
pub const FOOD_HALF: f32 = 0.3;
pub const FOOD_DENSITY: f32 = 5.0;
/// 90 % of the food, as `>=` (the original's commit "Need >= 90% instead of >90%").
pub const NEEDED: u32 = 45;
pub const HOME_CENTER: Vec2 = Vec2::new(3.35, 16.5);
pub const HOME_RADIUS: f32 = 3.25;
pub const CARRIER_GROWTH: f32 = 1.5;

pub static GAME: GameDefinition = GameDefinition {
    name: "foraging",
    title: "Foraging",
    parameter_label: "Controller",
    how_to_play: &[
        "Hold the mouse button (or touch the field) to move the robots; the controller is attractive, repulsive or global, as in Varying control.",
        "A robot that touches a food square picks it up and turns light blue.",
        "Bring the carriers into the home circle, bottom left, to drop the food there.",
        "Collect 90 % of the food (45 of 50) to win. The timer starts when you first press.",
    ],
    science: &[
        "Ants forage by spreading out, picking up food and bringing it home, each ant deciding for itself. Our robots cannot decide anything: they all feel the same field.",
        "Foraging asks whether a swarm under one global input can still do a task spread over the whole map, and which kind of field (attractive, repulsive or global) does it best.",
        "Tasks like this model micro-robots delivering drugs or collecting debris, where every robot hears the same command.",
    ],
    domain: ParameterDomain::Choice(MouseController::NAMES),
    variants: &["original"],
    max_ticks: 15 * 60 * TICK_HZ,
    build,
};

/// Uniform start positions in x ∈ [0.8, 9.8], y ∈ [13.8, 19.8], around home.
pub fn start_positions(layout: &mut SimRng) -> Vec<Vec2> {
    (0..ROBOTS)
        .map(|_| Vec2::new(layout.range_f32(0.8, 9.8), layout.range_f32(13.8, 19.8)))
        .collect()
}

fn in_home_quadrant(p: Vec2) -> bool {
    p.x < 10.0 && p.y > 13.0 && p.y < 20.0
}

fn overlaps_a_wall(p: Vec2, walls: &[Wall]) -> bool {
    walls
        .iter()
        .any(|w| (p.x - w.center.x).abs() < w.half.x + FOOD_HALF && (p.y - w.center.y).abs() < w.half.y + FOOD_HALF)
}

/// Food positions: uniform on [0.5, 19.5]², outside the home quadrant and clear of walls.
pub fn food_positions(layout: &mut SimRng, walls: &[Wall]) -> Vec<Vec2> {
    let mut food = Vec::with_capacity(FOOD as usize);
    while food.len() < FOOD as usize {
        let p = Vec2::new(layout.range_f32(0.5, 19.5), layout.range_f32(0.5, 19.5));
        if !in_home_quadrant(p) && !overlaps_a_wall(p, walls) {
            food.push(p);
        }
    }
    food
}

fn build(value: &ParameterValue, _variant: &str, layout: &mut SimRng) -> Scene {
    let ParameterValue::Choice(name) = value else {
        unreachable!("the domain check admits only controller names")
    };
    let controller = MouseController::from_name(name).expect("the domain holds only known controllers");
    let walls = maze::s_maze();
    let robots = robots_at(start_positions(layout), RADIUS, 0.0);
    let workpieces = food_positions(layout, &walls)
        .into_iter()
        .map(|position| Workpiece {
            shape: Shape::Rect {
                half: Vec2::splat(FOOD_HALF),
            },
            position,
            angle: 0.0,
            density: FOOD_DENSITY,
            damping_box2d: OBJECT_DAMPING_BOX2D,
        })
        .collect();
    Scene {
        walls,
        robots,
        workpieces,
        goals: vec![Goal {
            shape: Shape::Circle { radius: HOME_RADIUS },
            position: HOME_CENTER,
        }],
        input: InputModel::Mouse { controller },
        noise_max_force: 0.0,
        carriers: Some(Carriers {
            home_center: HOME_CENTER,
            home_radius: HOME_RADIUS,
            growth: CARRIER_GROWTH,
        }),
        win: WinTest::FoodHome { needed: NEEDED },
        visualization: Visualization::FullState,
        materials: Materials::SWARMCONTROL,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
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
                assert!(!in_home_quadrant(f.position) && !overlaps_a_wall(f.position, &scene.walls));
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
