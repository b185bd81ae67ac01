//! The `dataset_description.json` of a Psych-DS dataset (`/results/<game>/dataset.zip`):
//! schema.org JSON-LD, `@type` Dataset, with the keys Psych-DS requires (`name`,
//! `description`, `variableMeasured`: every column of the data file, described by
//! [`COLUMNS`], the one home of what a column means) and the licence and citation the
//! researcher set (`--dataset-license`, `--dataset-citation`).

use serde_json::{json, Value};
use swarm_core::game::GameDefinition;

use super::download::{unit, COLUMNS};

/// The licence and citation of every dataset this server publishes.
pub struct Terms {
    pub license: String,
    pub citation: String,
}

/// The engine whose replay reproduces the trials: this build's version.
pub const ENGINE_VERSION: &str = env!("CARGO_PKG_VERSION");

/// The columns of the dataset's CSV: the download's, without the input log (the logs are in
/// their own JSON Lines file, where a CSV field would be unreadably long).
pub fn data_columns() -> impl Iterator<Item = (&'static str, &'static str)> {
    COLUMNS.into_iter().filter(|(name, _)| *name != "input_log")
}

/// The description of `game`'s dataset.
pub fn description(game: &GameDefinition, terms: &Terms) -> Value {
    let variables: Vec<Value> = data_columns()
        .map(|(name, meaning)| {
            let mut variable = json!({"@type": "PropertyValue", "name": name, "description": meaning});
            if let Some(unit) = unit(name) {
                variable["unitText"] = json!(unit);
            }
            variable
        })
        .collect();
    json!({
        "@context": "https://schema.org",
        "@type": "Dataset",
        "name": format!("SwarmControl: {}", game.title),
        "description": format!(
            "Trials of the SwarmControl experiment {:?} ({}): one row per trial in data/, each \
             trial's input log in logs/ (JSON Lines, re-verifiable by replay with `swarmcontrol \
             replay`), the experiment's definition for every version its trials were played \
             under in definitions/. See README.md.",
            game.name, game.title
        ),
        "variableMeasured": variables,
        "license": terms.license,
        "citation": terms.citation,
        "keywords": ["swarm robotics", "human-swarm interaction", "online experiment", game.name],
        "isBasedOn": {
            "@type": "SoftwareApplication",
            "name": "SwarmControl (swarm-core)",
            "softwareVersion": ENGINE_VERSION,
        },
    })
}
