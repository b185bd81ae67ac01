//! The published JSON Schema of the experiment format (docs/experiment.schema.json) is the one
//! the format's types generate, so an editor's completion and the server never disagree.
//! After a change to the format: `SWARM_WRITE_SCHEMA=1 cargo test -p swarm-core --features
//! schema --test experiment_schema` rewrites the file.
#![cfg(feature = "schema")]

use swarm_core::experiment::format::Experiment;

#[test]
fn the_published_schema_is_the_generated_one() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/experiment.schema.json");
    let mut schema = schemars::schema_for!(Experiment);
    schema.insert("title".into(), "SwarmControl experiment, format 1".into());
    let generated = serde_json::to_string_pretty(&schema).unwrap() + "\n";
    if std::env::var_os("SWARM_WRITE_SCHEMA").is_some() {
        std::fs::write(path, &generated).unwrap();
    }
    let published = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        published == generated,
        "docs/experiment.schema.json is not what the format generates; rewrite it with SWARM_WRITE_SCHEMA=1"
    );
}
