//! The win tests of every game are real: a known winning input log of each of the six games
//! wins on exactly its last tick; cut 30 ticks short, or replaced by as many idle ticks, it
//! does not. Runs natively and as wasm under Node.

use swarm_core::input::{InputLog, InputRun, Keys};
use swarm_core::record::{replay, Outcome};
use swarm_tests::won_records;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

#[test]
fn the_winning_logs_win_on_their_last_tick() {
    let records = won_records();
    assert_eq!(
        records
            .iter()
            .map(|r| r.game.as_str())
            .collect::<std::collections::BTreeSet<_>>()
            .len(),
        swarm_core::games::all().len(),
        "a won record for every game"
    );
    for record in records {
        let result = replay(&record).unwrap();
        assert_eq!(result.outcome, Outcome::Won, "{}", record.game);
        assert_eq!(result.ticks, record.completion_ticks, "{}", record.game);
        assert_eq!(
            u64::from(result.ticks),
            record.input.ticks(),
            "{}: the log ends at the win",
            record.game
        );
    }
}

#[test]
fn the_same_logs_cut_short_do_not_win() {
    for mut record in won_records() {
        let cut = record.input.ticks() as usize - 30;
        record.input = record.input.first(cut as u64);
        assert_eq!(replay(&record).unwrap().outcome, Outcome::Abandoned, "{}", record.game);
    }
}

#[test]
fn doing_nothing_for_as_long_does_not_win() {
    for mut record in won_records() {
        record.input = InputLog::from_runs(vec![InputRun {
            n: record.completion_ticks,
            k: Keys::none(),
            p: None,
            u: None,
        }]);
        let result = replay(&record).unwrap();
        assert_eq!(result.outcome, Outcome::Abandoned, "{}", record.game);
        assert_eq!(result.ticks, record.completion_ticks);
    }
}
