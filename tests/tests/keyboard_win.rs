//! The keyboard autopilot wins "Varying number" with keys only
//! (`swarm_tests::keyboard_search` behind `examples/keyboard_win.rs`, which the browser
//! test calls): for a few N the won log holds nothing but key runs, starts with a key,
//! never idles 10 s (what the page needs to play it as it is), ends on its winning tick
//! within the game's limit, verifies, and is the same for another seed (the game has no
//! randomness, so only the record's seed differs). A log that starts idle or idles 10 s is
//! told apart. Native only: the search simulates tens of thousands of ticks, and that the
//! core replays a log bit-identically as wasm is `determinism.rs`'s job.
#![cfg(not(target_arch = "wasm32"))]

use swarm_core::controller::config::Preset;
use swarm_core::controller::keyboard;
use swarm_core::game::ParameterValue;
use swarm_core::games::varying_number;
use swarm_core::input::{ControlInput, InputLog, Keys};
use swarm_core::record::Outcome;
use swarm_core::trial_run::IDLE_TICKS_BEFORE_PAUSE;
use swarm_core::verify::{verify, PlayedBy, Verdict};
use swarm_tests::keyboard_search::{keyboard_win, playable_on_the_page, Plan, Win};

const PLANS: [Plan; 2] = [Plan::ForTheHexagon, Plan::AsCoded];

fn win(n: u32, seed: u64) -> Win {
    let game = &varying_number::GAME;
    keyboard_win(
        game,
        None,
        &ParameterValue::Integer(n),
        seed,
        Preset::ViPfOr.config(),
        &PLANS,
        1.0,
    )
    .unwrap_or_else(|e| panic!("N = {n}: {e}"))
}

fn assert_won_with_keys_only(win: &Win, n: u32) {
    let record = &win.record;
    assert_eq!(record.outcome, Outcome::Won, "N = {n}");
    assert!(record.completion_ticks <= varying_number::GAME.max_ticks, "N = {n}");
    assert!(
        record
            .input
            .runs()
            .iter()
            .all(|r| r.u.is_none() && r.p.is_none() && r.k.is_valid()),
        "N = {n}: a keyboard player's log has keys only"
    );
    assert_eq!(
        record.input.ticks(),
        u64::from(record.completion_ticks),
        "N = {n}: the log ends at the win"
    );
    assert_eq!(verify(record, PlayedBy::Person), Ok(Verdict::Verified), "N = {n}");
    assert_eq!(playable_on_the_page(&record.input), Ok(()), "N = {n}");
    assert_ne!(
        record.input.runs()[0].k,
        Keys::none(),
        "N = {n}: the page starts a trial with a key"
    );
}

fn log(runs: &[(u32, u8)]) -> InputLog {
    let mut log = InputLog::new();
    for &(n, k) in runs {
        for _ in 0..n {
            log.push(ControlInput::keys(k));
        }
    }
    log
}

#[test]
fn a_log_the_page_cannot_play_is_told_apart() {
    assert_eq!(
        playable_on_the_page(&log(&[
            (5, Keys::RIGHT),
            (IDLE_TICKS_BEFORE_PAUSE - 1, 0),
            (1, Keys::UP)
        ])),
        Ok(())
    );
    let late_start = playable_on_the_page(&log(&[(1, 0), (5, Keys::RIGHT)])).unwrap_err();
    assert!(late_start.contains("first tick"), "{late_start}");
    let idle =
        playable_on_the_page(&log(&[(5, Keys::RIGHT), (IDLE_TICKS_BEFORE_PAUSE, 0), (1, Keys::UP)])).unwrap_err();
    assert!(idle.contains("pauses"), "{idle}");
    assert!(playable_on_the_page(&InputLog::new()).is_err());
}

#[test]
fn wins_with_keys_only_and_verifies() {
    for n in N_WINNING {
        assert_won_with_keys_only(&win(n, 1), n);
    }
}

/// N whose search is short (a few detours): the test stays well under half a minute in the
/// test profile.
const N_WINNING: [u32; 2] = [19, 50];

#[test]
fn the_seed_changes_only_the_record_seed() {
    let (a, b) = (win(19, 1), win(19, 987_654));
    assert_eq!((a.record.seed, b.record.seed), (1, 987_654));
    assert_eq!(a.record.input, b.record.input);
    assert_eq!(a.record.completion_ticks, b.record.completion_ticks);
}

#[test]
fn the_plain_keyboard_autopilot_plays_keys_only() {
    // Without detours: one line, which need not win, but holds only keys and replays to
    // where it ended.
    let game = &varying_number::GAME;
    let parameter = ParameterValue::Integer(40);
    let (scene, pilot) = keyboard::for_game(game, None, &parameter, 3, Preset::ViPfOr.config()).unwrap();
    let trial = keyboard::run(scene, pilot, 3, 3_000);
    assert!(trial.input.runs().iter().all(|r| r.u.is_none() && r.p.is_none()));
    let record = trial.to_record(game, None, parameter, 3);
    let replayed = swarm_core::record::replay(&record).unwrap();
    assert_eq!((replayed.outcome, replayed.ticks), (record.outcome, trial.ticks));
    assert_eq!(replayed.final_hash, trial.final_hash);
}
