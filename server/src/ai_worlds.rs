//! The worlds the automatic controller can drive: an S-maze with one object, as its
//! autopilot requires. The API checks AI trials against them, /watch offers them and a
//! results page links to the AI's runs on them.

use swarm_core::game::{ControllerLimits, GameDefinition, ParameterValue, WatchLevel};
use swarm_core::games::{self, journal_maze};

/// Whether the automatic controller can drive `game`: a property of its definition (a file
/// says `automatic_controller`, and its load checks the scene is an S-maze with one piece).
pub fn drivable(game: &GameDefinition) -> bool {
    game.automatic_controller.is_some()
}

/// Every such world: the journal maze and every S-maze experiment.
pub fn all() -> Vec<&'static GameDefinition> {
    std::iter::once(&*journal_maze::GAME)
        .chain(games::all())
        .filter(|g| drivable(g))
        .collect()
}

/// Whether an AI start may choose `parameter` in `game` (a drivable one): within the
/// game's domain (checked with every start) and within what /watch offers, which bounds the
/// robots by the world's `max_robots` where the level is their number. The time limit
/// bounds the rest of a replay's cost.
pub fn check_world(game: &GameDefinition, parameter: &ParameterValue) -> Result<(), String> {
    game.automatic_controller
        .map_or(Ok(()), |limits| within(limits, parameter))
        .map_err(|most| format!("the automatic controller takes at most {most} robots in {}", game.name))
}

/// `Err(max_robots)` when `parameter` is a number of robots above it.
fn within(limits: ControllerLimits, parameter: &ParameterValue) -> Result<(), u32> {
    match (limits.level, parameter) {
        (Some(WatchLevel::Robots), ParameterValue::Integer(robots)) if *robots > limits.max_robots => {
            Err(limits.max_robots)
        }
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_ai_world_is_bounded_by_the_robots_watch_offers() {
        let game = games::find("varying-number").unwrap();
        let max = game.automatic_controller.unwrap().max_robots;
        assert_eq!(check_world(game, &ParameterValue::Integer(max)), Ok(()));
        assert_eq!(
            check_world(game, &ParameterValue::Integer(max + 1)),
            Err(format!(
                "the automatic controller takes at most {max} robots in varying-number"
            ))
        );
        let fifty = ControllerLimits {
            max_robots: 50,
            level: Some(WatchLevel::Robots),
            shape_variants: false,
        };
        assert_eq!(within(fifty, &ParameterValue::Integer(51)), Err(50));
        assert_eq!(within(fifty, &ParameterValue::Integer(50)), Ok(()));
        let noise = ControllerLimits {
            level: Some(WatchLevel::Noise),
            ..fifty
        };
        assert_eq!(
            within(noise, &ParameterValue::Integer(200)),
            Ok(()),
            "the level is not robots"
        );
    }
}
