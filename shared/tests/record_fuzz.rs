//! Hostile input at the trial decoder (proptest): arbitrary bytes and generated near-valid
//! records (a test checks that at least a fifth of them are valid and so replayed), whole,
//! truncated and mangled. Decoding a `TrialRecord`, validating it and (when valid)
//! replaying it returns a value or an error, never a panic. The server calls exactly these
//! three on every submission.

use proptest::prelude::*;
use swarm_core::game::ParameterValue;
use swarm_core::games;
use swarm_core::input::{Force, InputLog, InputRun, Keys, Pointer};
use swarm_core::record::{replay, Outcome, TrialRecord};

/// Decode, validate, replay: what a submission goes through.
fn process(bytes: &[u8]) {
    if let Ok(record) = serde_json::from_slice::<TrialRecord>(bytes) {
        exercise(&record);
    }
}

fn exercise(record: &TrialRecord) {
    if record.validate().is_ok() {
        let result = replay(record).expect("a valid record replays");
        assert!(u64::from(result.ticks) <= record.input.ticks());
    }
}

fn known_games() -> Vec<&'static swarm_core::game::GameDefinition> {
    games::all().iter().chain(games::controller_worlds()).copied().collect()
}

/// A game name, its variant and its parameter: mostly valid (a known game, one of its
/// variants or none, a level of its domain), sometimes not.
fn game_variant_parameter() -> impl Strategy<Value = (String, Option<String>, ParameterValue)> {
    let valid = proptest::sample::select(known_games()).prop_flat_map(|g| {
        let variants: Vec<Option<String>> = std::iter::once(None)
            .chain(g.variants.iter().map(|v| Some((*v).to_owned())))
            .collect();
        (
            Just(g.name.to_owned()),
            proptest::sample::select(variants),
            proptest::sample::select(g.domain.levels()),
        )
    });
    let wild = (
        proptest::sample::select(vec!["chess".to_owned(), String::new(), "varying-number".to_owned()]),
        proptest::option::of(proptest::sample::select(vec!["x".to_owned(), "hexagon".to_owned()])),
        prop_oneof![
            any::<u32>().prop_map(ParameterValue::Integer),
            proptest::sample::select(vec!["mean", "attractive", "", "🦀"])
                .prop_map(|s| ParameterValue::Choice(s.to_owned())),
        ],
    );
    prop_oneof![4 => valid, 1 => wild]
}

fn run() -> impl Strategy<Value = InputRun> {
    let n = prop_oneof![9 => 1u32..40, 1 => Just(0u32)];
    let k = prop_oneof![9 => 0u8..16, 1 => any::<u8>()];
    let p = proptest::option::of(prop_oneof![9 => 0u16..=2000, 1 => any::<u16>()]);
    let u = proptest::option::of(prop_oneof![9 => -40_000i32..=40_000, 1 => any::<i32>()]);
    (n, k, p.clone(), p, u.clone(), u).prop_map(|(n, k, px, py, ux, uy)| InputRun {
        n,
        k: Keys(k),
        p: px.zip(py).map(|(x, y)| Pointer(x, y)),
        u: ux.zip(uy).map(|(x, y)| Force(x, y)),
    })
}

fn record() -> impl Strategy<Value = TrialRecord> {
    (
        game_variant_parameter(),
        prop_oneof![9 => 0u64..100, 1 => any::<u64>()],
        proptest::collection::vec(run(), 0..6),
        any::<bool>(),
        prop_oneof![9 => 0u32..400, 1 => any::<u32>()],
    )
        .prop_map(
            |((game, variant, parameter), seed, runs, won, completion_ticks)| TrialRecord {
                game,
                variant,
                parameter,
                seed,
                input: InputLog::from_runs(runs),
                outcome: if won { Outcome::Won } else { Outcome::Abandoned },
                completion_ticks,
                end_reason: None,
            },
        )
}

proptest! {
    // A fixed seed: the same cases every run, so a failure is found again by running again
    // (PROPTEST_RNG_SEED explores others on purpose).
    #![proptest_config(ProptestConfig {
        cases: 256,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5a4d_2013),
        ..ProptestConfig::default()
    })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        process(&bytes);
    }

    #[test]
    fn near_valid_records_never_panic(r in record()) {
        exercise(&r);
        // And as JSON, mangled: truncated, or with a field's value swapped for another type.
        let json = serde_json::to_string(&r).unwrap();
        process(json.as_bytes());
        process(&json.as_bytes()[..json.len() / 2]);
        process(json.replace("\"seed\":", "\"seed\":-").as_bytes());
        process(json.replace("\"n\":", "\"n\":1e9").as_bytes());
    }
}

#[test]
fn a_valid_generated_record_is_replayed_not_just_rejected() {
    // Guards the properties above against a generator that never makes a valid record.
    let r = TrialRecord {
        game: "varying-number".into(),
        variant: None,
        parameter: ParameterValue::Integer(10),
        seed: 1,
        input: InputLog::from_runs(vec![InputRun::keys(30, Keys::UP)]),
        outcome: Outcome::Abandoned,
        completion_ticks: 30,
        end_reason: None,
    };
    assert!(r.validate().is_ok());
    assert_eq!(replay(&r).unwrap().ticks, 30);
}

#[test]
fn the_generator_makes_valid_records_often_enough_to_replay_them() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let strategy = record();
    let valid = (0..2000)
        .filter(|_| strategy.new_tree(&mut runner).unwrap().current().validate().is_ok())
        .count();
    assert!(valid >= 400, "only {valid} of 2000 generated records are valid");
}
