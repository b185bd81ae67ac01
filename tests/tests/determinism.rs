//! Determinism across targets: each fixture record, replayed here, must give exactly the
//! final-state hash that the native build recorded in tests/fixtures/replays.json.
//! This file runs natively (`cargo test -p swarm-tests`) and as wasm32 under Node
//! (`cargo test -p swarm-tests --target wasm32-unknown-unknown` with wasm-bindgen-test-runner);
//! if the wasm simulation drifts by one bit from the native one, the wasm run fails.

use swarm_core::hash::format_hash;
use swarm_core::record::replay;
use swarm_tests::replay_fixtures;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

#[test]
fn fixture_replays_reproduce_the_native_hashes() {
    let fixtures = replay_fixtures();
    assert!(fixtures.len() >= 3, "the fixtures file lost its records");
    for f in fixtures {
        let result = replay(&f.record).unwrap_or_else(|e| panic!("{}: {e}", f.name));
        assert_eq!(result.ticks, f.expected_ticks, "{}: ticks", f.name);
        assert_eq!(result.outcome, f.expected_outcome, "{}: outcome", f.name);
        assert_eq!(
            format_hash(result.final_hash),
            f.expected_hash,
            "{}: final-state hash differs on this target",
            f.name
        );
    }
}

#[test]
fn the_hash_really_depends_on_the_input() {
    // Guards the test above against a hash that ignores the simulation.
    let mut f = replay_fixtures().remove(0);
    let baseline = replay(&f.record).unwrap().final_hash;
    f.record.seed += 1;
    f.record.parameter = swarm_core::game::ParameterValue::Integer(99);
    assert_ne!(replay(&f.record).unwrap().final_hash, baseline);
}
