//! The win test of "Varying number" is real: a known winning input log wins, on exactly its
//! last tick, and nothing short of it does. Runs natively and as wasm under Node.

use swarm_core::input::{InputLog, InputRun, Keys};
use swarm_core::record::{replay, Outcome};
use swarm_tests::won_record;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

#[test]
fn the_winning_log_wins_on_its_last_tick() {
    let record = won_record();
    let result = replay(&record).unwrap();
    assert_eq!(result.outcome, Outcome::Won);
    assert_eq!(result.ticks, record.completion_ticks);
    assert_eq!(u64::from(result.ticks), record.input.ticks(), "the log ends at the win");
}

#[test]
fn the_same_log_cut_short_does_not_win() {
    let mut record = won_record();
    let mut runs = record.input.runs().to_vec();
    let last = runs.last_mut().unwrap();
    assert!(last.n > 30, "the last run is long enough to cut");
    last.n -= 30;
    record.input = InputLog::from_runs(runs);
    assert_eq!(replay(&record).unwrap().outcome, Outcome::Abandoned);
}

#[test]
fn doing_nothing_for_as_long_does_not_win() {
    let mut record = won_record();
    record.input = InputLog::from_runs(vec![InputRun {
        n: record.completion_ticks,
        k: Keys::none(),
    }]);
    let result = replay(&record).unwrap();
    assert_eq!(result.outcome, Outcome::Abandoned);
    assert_eq!(result.ticks, record.completion_ticks);
}
