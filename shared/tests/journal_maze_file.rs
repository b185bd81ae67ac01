//! The journal maze is an experiment file with the role `scene`
//! (`shared/experiments/journal-maze.json`): it round-trips and loads with every check like
//! the built-in experiments, is not listed for players, and lays out, for every shape and
//! noise W, the very scene (f32 bits and all) that [`world::scene_for`] builds from
//! the VI+PF+OR configuration with that noise and shape, the Rust the sweeps and `/watch`'s
//! custom worlds keep using.

use serde_json::{json, Value};
use swarm_core::controller::config::{ControllerConfig, ObjectShape, Preset};
use swarm_core::controller::world;
use swarm_core::experiment::{self, canonical_json, format::Experiment, version_of};
use swarm_core::game::{ControllerLimits, ParameterValue, WatchLevel};
use swarm_core::games::{self, journal_maze};

const FILE: &str = include_str!("../experiments/journal-maze.json");

/// The scene the journal maze's Rust builds for noise W and a shape.
fn code_scene(noise: u32, shape: &str) -> swarm_core::game::Scene {
    let object = ObjectShape::from_name(shape).expect("a shape of the sweeps");
    world::scene_for(
        &ControllerConfig {
            noise_w: noise as f32,
            ..Preset::ViPfOr.config()
        }
        .with_object(object),
    )
}

#[test]
fn the_file_round_trips_and_loads_with_every_check() {
    let parsed: Experiment = serde_json::from_str(FILE).unwrap();
    let written: Value = serde_json::from_str(FILE).unwrap();
    assert_eq!(serde_json::to_value(&parsed).unwrap(), written);
    let canonical = canonical_json(&parsed);
    let reparsed: Experiment = serde_json::from_str(&canonical).unwrap();
    assert_eq!(canonical_json(&reparsed), canonical);
    let checked = experiment::load(FILE).unwrap_or_else(|e| panic!("journal-maze: {e}"));
    let game = games::find("journal-maze").unwrap();
    assert!(std::ptr::eq(game, &*journal_maze::GAME));
    assert_eq!(checked.version, game.version);
    assert_eq!(game.version.unwrap(), version_of(&canonical));
    assert_eq!(game.source.unwrap(), canonical);
}

#[test]
fn it_is_a_scene_for_the_controller_not_a_player_experiment() {
    let game = &*journal_maze::GAME;
    assert!(!game.listed);
    assert!(games::all().iter().all(|g| g.name != "journal-maze"));
    assert!(games::controller_worlds().iter().any(|g| g.name == "journal-maze"));
    assert_eq!(game.variants, ObjectShape::NAMES);
    assert_eq!(game.max_ticks, 1000 * 60);
    assert_eq!(game.parameter_label, "Brownian noise W");
    assert_eq!(
        game.automatic_controller,
        Some(ControllerLimits {
            max_robots: 500,
            level: Some(WatchLevel::Noise),
            shape_variants: true,
        })
    );
    assert_eq!(game.domain.levels().len(), 201, "noise W 0 to 200: the sweeps' levels");
}

#[test]
fn every_shape_and_noise_lays_out_the_rust_scene_bit_for_bit() {
    let mut compared = 0;
    for &shape in ObjectShape::NAMES {
        for level in 0..=200 {
            let seeds: &[u64] = if [0, 1, 5, 7, 10, 15, 20, 25, 50, 100, 200].contains(&level) {
                &[1, 2, 3]
            } else {
                &[1]
            };
            let want = code_scene(level, shape);
            for &seed in seeds {
                let got = journal_maze::GAME
                    .scene(&ParameterValue::Integer(level), Some(shape), seed)
                    .unwrap();
                assert_eq!(got, want, "{shape}, W = {level}, seed {seed}");
                // `==` takes 0.0 for -0.0; the shortest round-trip printing of every f32
                // does not.
                assert_eq!(
                    format!("{got:?}"),
                    format!("{want:?}"),
                    "{shape}, W = {level}, seed {seed}"
                );
                compared += 1;
            }
        }
    }
    assert_eq!(compared, 6 * (201 + 2 * 11));
    // The default variant is the hexagon, and `scene` is the VI+PF+OR one.
    let default = journal_maze::GAME.scene(&ParameterValue::Integer(5), None, 1).unwrap();
    assert_eq!(default, world::scene(5));
}

/// The shapes that start on the lower bar need the file's `may_overlap_walls`; without it
/// the load refuses them, and it excuses walls only, not other pieces.
#[test]
fn may_overlap_walls_excuses_the_lower_bar_only() {
    let mut doc: Value = serde_json::from_str(FILE).unwrap();
    for v in doc["variants"].as_array_mut().unwrap() {
        if let Some(piece) = v.pointer_mut("/patch/pieces/0") {
            piece.as_object_mut().unwrap().remove("may_overlap_walls");
        }
    }
    let e = experiment::load(&doc.to_string())
        .map(|g| g.name)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("setup.pieces[0] (variant short-rect, level 0, seed 1): starts overlapping wall 5"),
        "{e}"
    );

    let mut doc: Value = serde_json::from_str(FILE).unwrap();
    doc.as_object_mut().unwrap().remove("automatic_controller");
    let piece = json!({"shape": {"circle": {"radius": 1.5}}, "at": {"point": [7, 15]}, "density": 1,
        "may_overlap_walls": true});
    doc["setup"]["pieces"].as_array_mut().unwrap().push(piece);
    let e = experiment::load(&doc.to_string())
        .map(|g| g.name)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("pieces[1]") && e.contains("starts overlapping piece 0"),
        "{e}"
    );
}
