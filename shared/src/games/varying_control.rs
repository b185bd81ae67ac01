//! "Varying control" (docs/original.md P2.3): with the mouse or a finger, sixteen robots push
//! blocks onto a pyramid of three goals on the short wall. The parameter is the controller:
//! attractive (robots are pulled toward the pointer), repulsive (pushed away from it) or global
//! (all pushed the same way, toward the pointer as seen from the centre). See [`crate::mouse`] for
//! the force laws.

use crate::game::{robots_at, GameDefinition, InputModel, Materials, ParameterDomain, ParameterValue, Scene, WinTest};
use crate::games::pyramid;
use crate::mouse::MouseController;
use crate::rng::SimRng;
use crate::time::TICK_HZ;
use crate::visualization::Visualization;

pub const ROBOTS: u32 = 16;
pub const RADIUS: f32 = 0.5;

pub static GAME: GameDefinition = GameDefinition {
    name: "varying-control",
    title: "Varying control",
    parameter_label: "Controller",
    how_to_play: &[
        "Hold the mouse button (or touch the field) to move the robots.",
        "Attractive: robots are drawn toward the pointer. Repulsive: they flee from it. Global: they all move the same way, toward the pointer as seen from the centre of the field.",
        "Push the blocks onto the three goal squares on top of the wall.",
        "The timer starts when you first press.",
    ],
    science: &[
        "How should we steer a swarm we can only push as a whole? A magnetic or electric field can pull particles toward a point (like the tip of a scanning tunnelling microscope), push them away, or push them all in one direction.",
        "The attractive and repulsive laws here are the original's model of a microscope tip hovering two units above the field: the force peaks at a distance of two and fades further out and right under the tip.",
        "In the original site's 2013 data, attractive control was fastest and repulsive slowest: its median time was 2.6 times longer (197 s against 76 s).",
    ],
    domain: ParameterDomain::Choice(MouseController::NAMES),
    variants: &["original"],
    max_ticks: 15 * 60 * TICK_HZ,
    build,
};

fn build(value: &ParameterValue, _variant: &str, _layout: &mut SimRng) -> Scene {
    let ParameterValue::Choice(name) = value else {
        unreachable!("the domain check admits only controller names")
    };
    let controller = MouseController::from_name(name).expect("the domain holds only known controllers");
    Scene {
        walls: pyramid::walls(),
        // max_force is unused by the mouse laws; 0 makes that plain.
        robots: robots_at(pyramid::robot_grid(ROBOTS), RADIUS, 0.0),
        workpieces: pyramid::blocks(),
        goals: pyramid::goals(&pyramid::THREE_GOALS),
        input: InputModel::Mouse { controller },
        noise_max_force: 0.0,
        carriers: None,
        win: WinTest::BlocksCoverGoals,
        visualization: Visualization::FullState,
        materials: Materials::SWARMCONTROL,
    }
}
