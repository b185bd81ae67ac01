//! The experiment format: every built-in file round-trips through the format unchanged and
//! keeps its name, order, domain, version and capabilities, and a variant's patch changes
//! only its variant. Each kind of bad file gets its own message naming the field: a missing
//! field, an unknown win-test kind (listing the known ones), a level outside the domain, a
//! non-convex polygon (with its vertex), overlapping start bodies, 0 or 100,000 robots, bad
//! expressions, unknown views and laws, unknown fields, repeated variants.

use serde_json::{json, Value};
use swarm_core::experiment::{self, canonical_json, format::Experiment, version_of};
use swarm_core::games;

const BUILT_INS: [(&str, &str); 6] = [
    ("varying-number", include_str!("../experiments/varying-number.json")),
    (
        "varying-visualization",
        include_str!("../experiments/varying-visualization.json"),
    ),
    ("varying-noise", include_str!("../experiments/varying-noise.json")),
    ("varying-control", include_str!("../experiments/varying-control.json")),
    (
        "robot-positioning",
        include_str!("../experiments/robot-positioning.json"),
    ),
    ("foraging", include_str!("../experiments/foraging.json")),
];

#[test]
fn every_built_in_file_round_trips_through_the_format_unchanged() {
    for (name, text) in BUILT_INS {
        let parsed: Experiment = serde_json::from_str(text).unwrap();
        let again: Experiment = serde_json::from_str(&serde_json::to_string(&parsed).unwrap()).unwrap();
        assert_eq!(parsed, again, "{name}");
        // The written file and the parsed one say the same (no field dropped or defaulted away).
        let written: Value = serde_json::from_str(text).unwrap();
        assert_eq!(serde_json::to_value(&parsed).unwrap(), written, "{name}");
        let canonical = canonical_json(&parsed);
        let reparsed: Experiment = serde_json::from_str(&canonical).unwrap();
        assert_eq!(
            canonical_json(&reparsed),
            canonical,
            "{name}: the canonical form is a fixed point"
        );
        let game = games::find(name).unwrap();
        // Compiled in without the sampled-scene checks; here they run in full.
        let checked = experiment::load(text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(checked.version, game.version, "{name}");
        assert_eq!(game.version.unwrap(), version_of(&canonical), "{name}");
        assert_eq!(game.source.unwrap(), canonical, "{name}");
    }
}

#[test]
fn the_built_in_games_keep_their_names_order_and_domains() {
    let names: Vec<&str> = games::all().iter().map(|g| g.name).collect();
    assert_eq!(names, BUILT_INS.map(|(n, _)| n));
    let vn = games::find("varying-number").unwrap();
    assert_eq!(vn.variants, ["constant-total-force", "diameter-force"]);
    assert_eq!(vn.max_ticks, 15 * 60 * 60);
    assert_eq!(games::find("varying-visualization").unwrap().landing_stars, 4);
    assert_eq!(games::find("foraging").unwrap().fixed_robot_count(), Some(100));
    assert_eq!(vn.fixed_robot_count(), None);
}

/// The Varying noise file with `change` applied as a merge patch.
fn with(change: Value) -> String {
    let mut doc: Value = serde_json::from_str(BUILT_INS[2].1).unwrap();
    experiment::patch::merge(&mut doc, &change);
    doc["name"] = json!("test-experiment");
    doc.to_string()
}

fn error_of(text: &str) -> String {
    experiment::load(text).map(|g| g.name).unwrap_err().to_string()
}

#[test]
fn a_missing_field_is_named() {
    let mut doc: Value = serde_json::from_str(&with(json!({}))).unwrap();
    doc["setup"]["robots"].as_object_mut().unwrap().remove("force");
    let e = error_of(&doc.to_string());
    assert_eq!(e, "setup.robots: missing field `force`");
    let mut doc: Value = serde_json::from_str(&with(json!({}))).unwrap();
    doc.as_object_mut().unwrap().remove("time_limit_s");
    assert!(error_of(&doc.to_string()).contains("missing field `time_limit_s`"));
}

#[test]
fn an_unknown_win_test_kind_lists_the_known_ones() {
    let e = error_of(&with(json!({"setup": {"win": {"kind": "blocks-on-goals"}}})));
    assert!(
        e.starts_with("setup.win.kind: unknown variant `blocks-on-goals`, expected one of"),
        "{e}"
    );
    assert!(e.contains("`blocks-cover-goals`"), "{e}");
}

#[test]
fn a_level_outside_the_domain_is_refused() {
    // 0, 2, …, 200 holds no 201.
    let e = error_of(&with(
        json!({"parameter": {"integers": {"min": 0, "max": 201, "step": 2}}}),
    ));
    assert!(e.starts_with("parameter.integers: min 0, max 201, step 2"), "{e}");
    // A level whose setup cannot be laid out: more goals asked for than listed.
    let e = error_of(&with(json!({"setup": {"goal_count": "level + 1"}})));
    assert!(
        e.contains("goal_count (variant original, level 50, seed 1)")
            && e.contains("asks for 51 goals; the setup lists 6"),
        "{e}"
    );
}

#[test]
fn a_non_convex_polygon_is_refused_with_its_vertex() {
    let dart = json!({"polygon": {"vertices": [[-1, -1], [1, 0], [-1, 1], [0, 0]]}});
    let e = error_of(&with(
        json!({"setup": {"pieces": [{"shape": dart, "at": {"point": [10, 15]}, "density": 1}], "win": {"kind": "never"}}}),
    ));
    assert!(
        e.contains("pieces[0].shape") && e.contains("not convex at vertex"),
        "{e}"
    );
}

#[test]
fn overlapping_start_bodies_are_refused() {
    let blocks =
        json!([{"shape": {"box": {"half": [0.5, 0.5]}}, "at": {"points": [[5, 15], [5.5, 15]]}, "density": 5}]);
    let never = json!({"kind": "never"});
    let e = error_of(&with(json!({"setup": {"pieces": blocks, "win": never}})));
    assert!(
        e.contains("pieces[1]") && e.contains("starts overlapping piece 0"),
        "{e}"
    );
    let e = error_of(&with(
        json!({"setup": {"pieces": [{"shape": {"box": {"half": [0.5, 0.5]}}, "at": {"point": [10, 10]}, "density": 5}], "win": never}}),
    ));
    assert!(e.contains("starts overlapping wall 4"), "{e}");
    // A robot of the grid on a block.
    let e = error_of(&with(
        json!({"setup": {"robots": {"spawn": {"grid": {"per_row": 4, "x": "4.5 + col", "y": "15"}}}}}),
    ));
    assert!(
        e.contains("robots.spawn") && e.contains("starts overlapping piece"),
        "{e}"
    );
}

#[test]
fn robot_counts_of_zero_and_a_hundred_thousand_are_refused() {
    assert!(error_of(&with(json!({"setup": {"robots": {"count": 0}}}))).contains("robots.count"));
    let e = error_of(&with(json!({"setup": {"robots": {"count": 0}}})));
    assert!(e.contains("0 robots; an experiment has 1 to 1000"), "{e}");
    let e = error_of(&with(
        json!({"setup": {"robots": {"count": 100000, "spawn": {"grid": null, "uniform": {"min": [1, 1], "max": [5, 5]}}}}}),
    ));
    assert!(e.contains("100000 robots; an experiment has 1 to 1000"), "{e}");
}

#[test]
fn more_bad_files_each_say_what_is_wrong() {
    let cases = [
        (json!({"format": 2}), "format: this server reads format 1, not 2"),
        (
            json!({"time_limit_s": 0}),
            "time_limit_s: must be 1 to 3600 seconds, not 0",
        ),
        (
            json!({"setup": {"robots": {"radius": "2 / sqrt(m)"}}}),
            "unknown name \"m\"",
        ),
        (
            json!({"setup": {"robots": {"radius": "2 +"}}}),
            "setup.robots.radius: bad expression",
        ),
        (json!({"setup": {"visualization": "blur"}}), "unknown view \"blur\""),
        (
            json!({"setup": {"input": {"keys": null, "pointer": {"law": "magnetic"}}}}),
            "unknown law \"magnetic\"",
        ),
        (
            json!({"setup": {"input": {"pointer": {"law": "global"}}}}),
            "must remove the old kind with null",
        ),
        (
            json!({"setup": {"win": {"kind": "object-in-goal", "piece": 9, "goal": 0}}}),
            "piece 9 does not exist",
        ),
        (json!({"setup": {"colour": "red"}}), "unknown field `colour`"),
        (
            json!({"variants": [{"name": "a"}, {"name": "a"}]}),
            "variants[1].name: \"a\" is listed twice",
        ),
    ];
    for (change, expected) in cases {
        let e = error_of(&with(change.clone()));
        assert!(e.contains(expected), "{change}: {e}");
    }
}

#[test]
fn a_variant_patch_changes_only_its_variant() {
    let text = with(json!({"variants": [
        {"name": "eight"},
        {"name": "four", "patch": {"robots": {"count": 4}}}
    ]}));
    let game = experiment::load(&text).unwrap();
    let level = swarm_core::game::ParameterValue::Integer(0);
    assert_eq!(game.scene(&level, None, 1).unwrap().robots.len(), 8);
    assert_eq!(game.scene(&level, Some("four"), 1).unwrap().robots.len(), 4);
    assert_ne!(game.version, games::find("varying-noise").unwrap().version);
}
