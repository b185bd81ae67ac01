//! Derived measures of a replayed trial (`swarmcontrol replay --measures`): each a small pure
//! function over the replay's per-tick [`TickState`]s, named in [`MEASURES`] and described in
//! docs/data-dictionary.md ("Derived measures"). Adding one is a function here and its line
//! there; a test holds the two lists together.

mod input;
mod paths;
mod progress;
mod spread;
mod tick_state;

pub use tick_state::TickState;

/// A derived measure: its column name and its value over a replay's states (`None` where
/// the trial has nothing to measure, e.g. no object).
pub struct Measure {
    pub name: &'static str,
    pub of: fn(&[TickState]) -> Option<f64>,
}

/// Every derived measure, in the order of the measures CSV's columns.
pub const MEASURES: &[Measure] = &[
    Measure {
        name: "object_path_length",
        of: paths::object_path_length,
    },
    Measure {
        name: "swarm_mean_path_length",
        of: paths::swarm_mean_path_length,
    },
    Measure {
        name: "mean_spread",
        of: spread::mean_spread,
    },
    Measure {
        name: "largest_spread",
        of: spread::largest_spread,
    },
    Measure {
        name: "ticks_to_object_motion",
        of: paths::ticks_to_object_motion,
    },
    Measure {
        name: "input_share",
        of: input::input_share,
    },
    Measure {
        name: "input_changes_per_minute",
        of: input::input_changes_per_minute,
    },
    Measure {
        name: "idle_pauses",
        of: input::idle_pauses,
    },
    Measure {
        name: "goals_held_best",
        of: progress::goals_held_best,
    },
    Measure {
        name: "food_collected",
        of: progress::food_collected,
    },
];

/// The states after each tick, without the start (index 0, before any input).
fn ticks(states: &[TickState]) -> &[TickState] {
    states.get(1..).unwrap_or(&[])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_data_dictionary_describes_every_measure() {
        let doc = include_str!("../../../docs/data-dictionary.md");
        let section = doc
            .split("## Derived measures")
            .nth(1)
            .expect("a Derived measures section");
        for m in MEASURES {
            assert!(section.contains(&format!("| `{}` |", m.name)), "docs lack {}", m.name);
        }
    }
}
