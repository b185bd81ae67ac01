//! Replay verification, natively and as wasm: every won fixture (the six games) and an AI
//! trial verify; a forged completion time, a forged outcome and the same log claimed for
//! another seed are each rejected with the mismatch named. A person's trial must end the
//! way the page ends one (won, the length limit, or ten idle seconds and the pause): each
//! fixture cut short and left idle ten seconds verifies as abandoned, while one claimed
//! abandoned mid-run, or idle past the pause, is rejected with the rule it breaks. End
//! reasons: a fixture cut short and left (mid-run or during the pause's countdown) verifies
//! as `left`, the browser's word; the idle pause is stated and replayed (a record without a
//! reason gets the replay's); the time limit claimed for an idled-out log is rejected;
//! `left` cannot hide a win; and a won record with a reason is invalid.

use swarm_core::controller::ai_trial::run_journal;
use swarm_core::controller::config::Preset;
use swarm_core::controller::hybrid::SolvedPlanner;
use swarm_core::controller::world::scene_for;
use swarm_core::game::ParameterValue;
use swarm_core::games::journal_maze;
use swarm_core::input::{InputLog, InputRun};
use swarm_core::record::{EndReason, Outcome, RecordError, TrialRecord};
use swarm_core::trial_run::End;
use swarm_core::trial_run::{RuleBreach, IDLE_TICKS_BEFORE_PAUSE};
use swarm_core::verify::{verify, verify_ending, Mismatch, PlayedBy, Verdict};
use swarm_tests::{played_by, won_records};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

#[test]
fn honest_records_verify() {
    for r in won_records() {
        assert_eq!(verify(&r, PlayedBy::Person).unwrap(), Verdict::Verified, "{}", r.game);
    }
    let config = Preset::ViPfOr.config();
    let planner = SolvedPlanner::for_scene(&scene_for(&config), &config).unwrap();
    let t = run_journal(&config, &planner, 4);
    let ai = t.to_record(&journal_maze::GAME, None, ParameterValue::Integer(5), 4);
    assert_eq!(verify(&ai, played_by(&ai)).unwrap(), Verdict::Verified);
}

#[test]
fn forgeries_are_rejected_with_the_mismatch() {
    for honest in won_records() {
        let mut faster = honest.clone();
        faster.completion_ticks -= 60;
        assert_eq!(
            verify(&faster, PlayedBy::Person).unwrap(),
            Verdict::Rejected(Mismatch::CompletionTicks {
                claimed: honest.completion_ticks - 60,
                replayed: honest.completion_ticks
            }),
            "{}: a forged time",
            honest.game
        );

        let mut lost = honest.clone();
        lost.outcome = Outcome::Abandoned;
        assert_eq!(
            verify(&lost, PlayedBy::Person).unwrap(),
            Verdict::Rejected(Mismatch::Outcome {
                claimed: Outcome::Abandoned,
                replayed: Outcome::Won
            }),
            "{}: a forged outcome",
            honest.game
        );

        let mut elsewhere = honest.clone();
        elsewhere.seed += 1;
        // A fixture without noise or random layout (the 0 % noise one, the maze without
        // noise) plays the same on every seed; those with them must not verify elsewhere.
        let verdict = verify(&elsewhere, PlayedBy::Person).unwrap();
        if matches!(honest.game.as_str(), "varying-visualization" | "foraging") {
            assert_ne!(verdict, Verdict::Verified, "{}: a log for another seed", honest.game);
        }
    }
    // The controller's trial in noise W = 5, claimed for the next seed.
    let config = Preset::ViPfOr.config();
    let planner = SolvedPlanner::for_scene(&scene_for(&config), &config).unwrap();
    let t = run_journal(&config, &planner, 4);
    let elsewhere = t.to_record(&journal_maze::GAME, None, ParameterValue::Integer(5), 5);
    assert!(matches!(
        verify(&elsewhere, played_by(&elsewhere)).unwrap(),
        Verdict::Rejected(_)
    ));
}

/// `honest`'s log cut `short` ticks before its win, then `idle` idle ticks, claimed abandoned.
fn left_early(honest: &TrialRecord, short: u32, idle: u32) -> TrialRecord {
    let mut runs = Vec::new();
    let mut left = honest.completion_ticks - short;
    for run in honest.input.runs() {
        if left == 0 {
            break;
        }
        let n = run.n.min(left);
        runs.push(InputRun { n, ..*run });
        left -= n;
    }
    runs.push(InputRun::keys(idle, 0));
    let mut r = honest.clone();
    r.input = InputLog::from_runs(runs);
    r.outcome = Outcome::Abandoned;
    r.completion_ticks = honest.completion_ticks - short + idle;
    r
}

#[test]
fn a_persons_trial_must_end_the_way_the_page_ends_one() {
    for honest in won_records() {
        // Abandoned by the idle pause: ten idle seconds after the last input.
        let idled_out = left_early(&honest, 30, IDLE_TICKS_BEFORE_PAUSE);
        assert_eq!(
            verify(&idled_out, PlayedBy::Person).unwrap(),
            Verdict::Verified,
            "{}",
            honest.game
        );
        // Claimed abandoned while still running: no rule of the page ends a trial there.
        let stopped = left_early(&honest, 30, 60);
        assert_eq!(
            verify(&stopped, PlayedBy::Person).unwrap(),
            Verdict::Rejected(Mismatch::Rules(RuleBreach::EndsWhileRunning {
                tick: stopped.completion_ticks
            })),
            "{}: a trial stopped mid-run",
            honest.game
        );
        // Idle past the pause: only an input ends the pause, so nothing can follow it.
        let past_pause = left_early(&honest, 30, IDLE_TICKS_BEFORE_PAUSE + 1);
        assert!(
            matches!(
                verify(&past_pause, PlayedBy::Person).unwrap(),
                Verdict::Rejected(Mismatch::Rules(RuleBreach::IdleThroughPause { .. }))
            ),
            "{}: idle through the pause",
            honest.game
        );
    }
}

#[test]
fn a_stated_end_reason_is_checked_where_the_replay_can_see_it() {
    let with = |r: &TrialRecord, reason| TrialRecord {
        end_reason: Some(reason),
        ..r.clone()
    };
    for honest in won_records() {
        // Left mid-run, or during the pause's countdown: the browser's word, believed.
        for idle in [60, IDLE_TICKS_BEFORE_PAUSE] {
            let left = with(&left_early(&honest, 30, idle), EndReason::Left);
            let checked = verify_ending(&left, PlayedBy::Person).unwrap();
            assert_eq!(
                (checked.verdict, checked.end_reason, checked.score),
                (Verdict::Verified, Some(EndReason::Left), None),
                "{}",
                honest.game
            );
        }
        // The idle pause, stated and replayed; the same log cannot claim the time limit.
        let idled = left_early(&honest, 30, IDLE_TICKS_BEFORE_PAUSE);
        assert_eq!(
            verify_ending(&idled, PlayedBy::Person).unwrap().end_reason,
            Some(EndReason::Idle),
            "an old record without a reason gets the replay's"
        );
        assert_eq!(
            verify(&with(&idled, EndReason::TimeLimit), PlayedBy::Person).unwrap(),
            Verdict::Rejected(Mismatch::EndReason {
                claimed: EndReason::TimeLimit,
                replayed: End::Inactivity
            }),
            "{}",
            honest.game
        );
        // "Left" cannot hide a win: the log that won is a win.
        let mut won_then_left = with(&honest, EndReason::Left);
        won_then_left.outcome = Outcome::Abandoned;
        assert_eq!(
            verify(&won_then_left, PlayedBy::Person).unwrap(),
            Verdict::Rejected(Mismatch::Outcome {
                claimed: Outcome::Abandoned,
                replayed: Outcome::Won
            }),
            "{}",
            honest.game
        );
        // A win gives no reason for abandoning.
        assert_eq!(
            with(&honest, EndReason::Left).validate().unwrap_err(),
            RecordError::EndReasonOfAWin(EndReason::Left)
        );
    }
}
