//! The original's tasks and modes onto our games, variants and parameters. Pure; every
//! parameter goes through the game's own domain check ([`GameDefinition::check_parameter`]).
//!
//! | `Task` (spec)                  | game                    | parameter                              | variant |
//! |--------------------------------|-------------------------|----------------------------------------|---------|
//! | `maze_positioning` (P2.1)      | `varying-number`        | `Robot count` (1..=500); Mode `default` | `constant-total-force` before 2013-08-23, `diameter-force` from then on |
//! | `varying_visualization` (P2.2, P3) | `varying-visualization` | Mode: `full-state`, `convex-hull`, `mean`, `mean & variance` → `mean-variance` | `original` |
//! | `varying_control` (P2.3)       | `varying-control`       | Mode: `attractive`, `repulsive`, `global` | `original` |
//! | `pyramid_building` (P2.4)      | `varying-noise`         | Mode = noise level `0.0`..`10.0` → 20 × level percent (0..=200 step 2) | `original` |
//! | `robot_positioning` (P2.5)     | `robot-positioning`     | `Robot count` (1..=10); Mode `default`  | `original` |
//! | `forage` (P2.6, not in the 2013-10-14 export) | `foraging` | Mode: controller name             | `original` |
//!
//! The games with a fixed swarm (visualization 100, control 16, pyramid 8, forage 100 robots)
//! also require `Robot count` to be that number: another count would not be our game.

use swarm_core::game::{GameDefinition, ParameterValue};
use swarm_core::games::{
    foraging, robot_positioning, varying_control, varying_noise, varying_number, varying_visualization,
};
use swarm_core::mouse::MouseController;
use swarm_core::visualization::Visualization;
use time::macros::datetime;
use time::OffsetDateTime;

use super::parse::{self, LegacyRow};
use super::{RejectKind, Rejection};

/// Commit `e669c7c` (2013-08-23) changed Varying number's per-robot force from `r²/0.25` to
/// diameter scaling (docs/original.md P2.1, P7, "we hose the first 26 results"). Rows created before
/// this day ran the older scaling: exactly 26 maze_positioning rows of the export do.
pub const FORCE_SCALING_CHANGE: OffsetDateTime = datetime!(2013-08-23 00:00:00 UTC);

/// A row as a trial of one of our games.
#[derive(Clone, Debug)]
pub struct MappedTrial {
    pub game: &'static GameDefinition,
    pub variant: &'static str,
    pub parameter: ParameterValue,
    /// Run time × 60, rounded.
    pub completion_ticks: i64,
    /// ISO 8601 UTC, as every timestamp we store.
    pub created_at: String,
}

impl MappedTrial {
    /// The parameter as stored: JSON, a bare number or a bare string.
    pub fn parameter_json(&self) -> String {
        serde_json::to_string(&self.parameter).expect("a parameter value always serialises")
    }
}

/// How a task's row becomes a parameter.
enum Source {
    /// `Mode` must be `default`; the parameter is the robot count.
    RobotCount,
    /// The parameter is the visualisation named by `Mode`.
    Visualization,
    /// The parameter is the controller named by `Mode`.
    Controller,
    /// `Mode` is the noise level; the parameter is 20 × level percent.
    NoiseLevel,
}

/// The game of an original task, with how its parameter is read and, for the games with a
/// fixed swarm, the robot count the row must have.
fn task(name: &str) -> Option<(&'static GameDefinition, Source, Option<u32>)> {
    let (game, source): (&'static GameDefinition, Source) = match name {
        "maze_positioning" => (&varying_number::GAME, Source::RobotCount),
        "varying_visualization" => (&varying_visualization::GAME, Source::Visualization),
        "varying_control" => (&varying_control::GAME, Source::Controller),
        "pyramid_building" => (&varying_noise::GAME, Source::NoiseLevel),
        "robot_positioning" => (&robot_positioning::GAME, Source::RobotCount),
        "forage" => (&foraging::GAME, Source::Controller),
        _ => return None,
    };
    Some((game, source, game.fixed_robot_count()))
}

/// The trial a row records, or why it cannot be imported.
pub fn map_row(row: &LegacyRow) -> Result<MappedTrial, Rejection> {
    if row.task.is_empty() && row.mode.is_empty() && row.run_time.is_empty() {
        return Err(Rejection::new(RejectKind::EmptyRow, String::new()));
    }
    let (game, source, fixed_robots) =
        task(&row.task).ok_or_else(|| Rejection::new(RejectKind::UnknownTask, format!("{:?}", row.task)))?;
    let completion_ticks = parse::run_time_ticks(&row.run_time)
        .ok_or_else(|| Rejection::new(RejectKind::BadRunTime, format!("{:?}", row.run_time)))?;
    let created = parse::created_at(&row.created_at)
        .ok_or_else(|| Rejection::new(RejectKind::BadCreatedAt, format!("{:?}", row.created_at)))?;
    let robots = parse::count(&row.robot_count)
        .ok_or_else(|| Rejection::new(RejectKind::BadRobotCount, format!("{:?}", row.robot_count)))?;
    if let Some(expected) = fixed_robots {
        if robots != expected {
            return Err(Rejection::new(
                RejectKind::RobotCountMismatch,
                format!("{} has {expected} robots, the row {robots}", game.name),
            ));
        }
    }

    let unknown_mode = || Rejection::new(RejectKind::UnknownMode, format!("{:?} for {}", row.mode, row.task));
    let parameter = match source {
        Source::RobotCount => {
            if row.mode != "default" {
                return Err(unknown_mode());
            }
            ParameterValue::Integer(robots)
        }
        Source::Visualization => {
            let v = Visualization::from_name(&row.mode).ok_or_else(unknown_mode)?;
            ParameterValue::Choice(v.name().to_owned())
        }
        Source::Controller => {
            let c = MouseController::from_name(&row.mode).ok_or_else(unknown_mode)?;
            ParameterValue::Choice(c.name().to_owned())
        }
        Source::NoiseLevel => ParameterValue::Integer(
            noise_percent(&row.mode)
                .ok_or_else(|| Rejection::new(RejectKind::BadNoiseLevel, format!("{:?}", row.mode)))?,
        ),
    };
    game.check_parameter(&parameter)
        .map_err(|e| Rejection::new(RejectKind::OutsideDomain, e.to_string()))?;

    let variant_name = if game.name == varying_number::GAME.name {
        if created < FORCE_SCALING_CHANGE {
            varying_number::CONSTANT_TOTAL_FORCE
        } else {
            varying_number::DIAMETER_FORCE
        }
    } else {
        game.default_variant()
    };
    let variant = game
        .variant(Some(variant_name))
        .expect("the mapping names only existing variants");

    Ok(MappedTrial {
        game,
        variant,
        parameter,
        completion_ticks,
        created_at: crate::timestamp::format(created),
    })
}

/// Pyramid building's noise level (`"2.5"`, `"9"`) as the percent of control force players
/// were shown, 20 × level (docs/original.md P2.4), if that is a whole number. Whether it is one of the
/// game's levels is the domain check's business.
pub fn noise_percent(level: &str) -> Option<u32> {
    let (digits, scale) = parse::decimal(level)?;
    let unit = 10u128.pow(scale);
    let twenty_times = digits.checked_mul(20)?;
    if twenty_times % unit != 0 {
        return None;
    }
    u32::try_from(twenty_times / unit).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(task: &str, mode: &str, run_time: &str, created_at: &str, robot_count: &str) -> LegacyRow {
        LegacyRow {
            line: 2,
            task: task.into(),
            mode: mode.into(),
            participant: "QYmsicrjz7zLB38sqelnUw".into(),
            run_time: run_time.into(),
            created_at: created_at.into(),
            robot_count: robot_count.into(),
            user_agent: String::new(),
        }
    }

    const LATE: &str = "2013-09-20 10:00:00 UTC";

    fn mapped(task: &str, mode: &str, robots: &str) -> MappedTrial {
        map_row(&row(task, mode, "10.5", LATE, robots)).unwrap_or_else(|r| panic!("{task} {mode}: {r}"))
    }

    fn rejected(r: LegacyRow) -> RejectKind {
        map_row(&r).expect_err("should be rejected").kind
    }

    #[test]
    fn maze_positioning_is_varying_number_with_the_robot_count() {
        let t = mapped("maze_positioning", "default", "386");
        assert_eq!(t.game.name, "varying-number");
        assert_eq!(t.parameter, ParameterValue::Integer(386));
        assert_eq!(t.parameter_json(), "386");
        assert_eq!(t.completion_ticks, 630);
        assert_eq!(t.created_at, "2013-09-20T10:00:00.000Z");
        assert_eq!(
            mapped("maze_positioning", "default", "1").parameter,
            ParameterValue::Integer(1)
        );
        assert_eq!(
            mapped("maze_positioning", "default", "500").parameter,
            ParameterValue::Integer(500)
        );
    }

    #[test]
    fn maze_rows_before_the_force_change_get_the_constant_total_force_variant() {
        let variant = |at: &str| {
            map_row(&row("maze_positioning", "default", "1", at, "200"))
                .unwrap()
                .variant
        };
        assert_eq!(variant("2013-08-07 19:30:02 UTC"), varying_number::CONSTANT_TOTAL_FORCE);
        assert_eq!(variant("2013-08-22 23:59:59 UTC"), varying_number::CONSTANT_TOTAL_FORCE);
        assert_eq!(variant("2013-08-23 00:00:00 UTC"), varying_number::DIAMETER_FORCE);
        assert_eq!(variant("2013-10-14 12:40:48 UTC"), varying_number::DIAMETER_FORCE);
        // The cutoff matters for varying number only.
        let other = map_row(&row(
            "robot_positioning",
            "default",
            "1",
            "2013-08-07 19:46:15 UTC",
            "3",
        ))
        .unwrap();
        assert_eq!(other.variant, "original");
    }

    #[test]
    fn every_variant_named_is_one_of_the_games() {
        assert!(varying_number::GAME
            .variants
            .contains(&varying_number::CONSTANT_TOTAL_FORCE));
        assert!(varying_number::GAME.variants.contains(&varying_number::DIAMETER_FORCE));
    }

    #[test]
    fn visualization_modes_map_to_our_names() {
        for (mode, ours) in [
            ("full-state", "full-state"),
            ("convex-hull", "convex-hull"),
            ("mean", "mean"),
            ("mean & variance", "mean-variance"),
        ] {
            let t = mapped("varying_visualization", mode, "100");
            assert_eq!(t.game.name, "varying-visualization");
            assert_eq!(t.variant, "original");
            assert_eq!(t.parameter, ParameterValue::Choice(ours.into()));
        }
        assert_eq!(
            mapped("varying_visualization", "mean & variance", "100").parameter_json(),
            "\"mean-variance\""
        );
        assert_eq!(
            rejected(row("varying_visualization", "graph", "1", LATE, "100")),
            RejectKind::UnknownMode
        );
        assert_eq!(
            rejected(row("varying_visualization", "default", "1", LATE, "100")),
            RejectKind::UnknownMode
        );
    }

    #[test]
    fn controllers_map_for_varying_control_and_forage() {
        for controller in ["attractive", "repulsive", "global"] {
            let t = mapped("varying_control", controller, "16");
            assert_eq!(t.game.name, "varying-control");
            assert_eq!(t.parameter, ParameterValue::Choice(controller.into()));
            let f = mapped("forage", controller, "100");
            assert_eq!(f.game.name, "foraging");
            assert_eq!(f.parameter, ParameterValue::Choice(controller.into()));
        }
        assert_eq!(
            rejected(row("varying_control", "magnetic", "1", LATE, "16")),
            RejectKind::UnknownMode
        );
    }

    #[test]
    fn noise_levels_become_twenty_times_percent() {
        for (level, percent) in [
            ("0", 0),
            ("0.0", 0),
            ("0.1", 2),
            ("2.5", 50),
            ("8.4", 168),
            ("9", 180),
            ("9.9", 198),
            ("10", 200),
            ("10.0", 200),
        ] {
            let t = mapped("pyramid_building", level, "8");
            assert_eq!(t.game.name, "varying-noise");
            assert_eq!(t.parameter, ParameterValue::Integer(percent), "level {level}");
        }
        assert_eq!(noise_percent("2.55"), Some(51));
        assert_eq!(noise_percent("2.525"), None);
        // Outside the domain 0..=200 step 2: the game's own check rejects them.
        assert_eq!(
            rejected(row("pyramid_building", "10.5", "1", LATE, "8")),
            RejectKind::OutsideDomain
        );
        assert_eq!(
            rejected(row("pyramid_building", "2.55", "1", LATE, "8")),
            RejectKind::OutsideDomain
        );
        for bad in ["2.525", "-1", "high", "", "default"] {
            assert_eq!(
                rejected(row("pyramid_building", bad, "1", LATE, "8")),
                RejectKind::BadNoiseLevel,
                "{bad}"
            );
        }
    }

    #[test]
    fn robot_positioning_takes_the_count_and_mode_default() {
        let t = mapped("robot_positioning", "default", "10");
        assert_eq!(t.game.name, "robot-positioning");
        assert_eq!(t.parameter, ParameterValue::Integer(10));
        assert_eq!(
            rejected(row("robot_positioning", "default", "1", LATE, "11")),
            RejectKind::OutsideDomain
        );
        assert_eq!(
            rejected(row("robot_positioning", "default", "1", LATE, "0")),
            RejectKind::OutsideDomain
        );
        assert_eq!(
            rejected(row("robot_positioning", "hollow", "1", LATE, "3")),
            RejectKind::UnknownMode
        );
    }

    #[test]
    fn robot_counts_outside_the_domain_or_not_the_fixed_swarm_are_rejected() {
        let err = map_row(&row("maze_positioning", "default", "1", LATE, "501")).unwrap_err();
        assert_eq!(err.kind, RejectKind::OutsideDomain);
        assert!(err.detail.contains("1..=500"), "{}", err.detail);
        assert_eq!(
            rejected(row("maze_positioning", "default", "1", LATE, "0")),
            RejectKind::OutsideDomain
        );
        assert_eq!(
            rejected(row("maze_positioning", "default", "1", LATE, "")),
            RejectKind::BadRobotCount
        );
        assert_eq!(
            rejected(row("maze_positioning", "default", "1", LATE, "12.5")),
            RejectKind::BadRobotCount
        );
        assert_eq!(
            rejected(row("varying_control", "global", "1", LATE, "8")),
            RejectKind::RobotCountMismatch
        );
        assert_eq!(
            rejected(row("varying_visualization", "mean", "1", LATE, "16")),
            RejectKind::RobotCountMismatch
        );
        assert_eq!(
            rejected(row("pyramid_building", "1.0", "1", LATE, "16")),
            RejectKind::RobotCountMismatch
        );
    }

    #[test]
    fn empty_unknown_and_malformed_rows_are_rejected_with_their_reason() {
        // The export's five rows with nothing but a participant, a date and a user agent.
        assert_eq!(
            rejected(row("", "", "", "2013-09-17 18:35:31 UTC", "")),
            RejectKind::EmptyRow
        );
        assert_eq!(rejected(row("", "default", "12.0", LATE, "3")), RejectKind::UnknownTask);
        assert_eq!(
            rejected(row("taskOpenLoop", "default", "12.0", LATE, "5")),
            RejectKind::UnknownTask
        );
        assert_eq!(
            rejected(row("maze_positioning", "default", "", LATE, "3")),
            RejectKind::BadRunTime
        );
        assert_eq!(
            rejected(row("maze_positioning", "default", "-1", LATE, "3")),
            RejectKind::BadRunTime
        );
        assert_eq!(
            rejected(row("maze_positioning", "default", "NaN", LATE, "3")),
            RejectKind::BadRunTime
        );
        assert_eq!(
            rejected(row("maze_positioning", "default", "1", "yesterday", "3")),
            RejectKind::BadCreatedAt
        );
        assert_eq!(
            rejected(row("maze_positioning", "fast", "1", LATE, "3")),
            RejectKind::UnknownMode
        );
    }
}
