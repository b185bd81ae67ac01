//! The replay against the verifier: a fixture's replay ends where its record says with the
//! verifier's final hash, a seek anywhere gives the state playing through gives, and the
//! race is the controller's own trial.

use swarm_core::controller::ai_trial::AiOutcome;
use swarm_core::games;
use swarm_core::hash::format_hash;
use swarm_core::record::TrialRecord;
use swarm_core::replay_protocol::{ReplayOverlay, ReplayView};
use swarm_core::trial_protocol::TrialStatus;
use swarm_core::trial_run::End;
use swarm_core::verify::{verify_checked, PlayedBy};

use super::session::ReplaySession;
use super::track::SNAPSHOT_TICKS;

fn session_of(json: &str) -> (ReplaySession, String) {
    let record: TrialRecord = serde_json::from_str(json).unwrap();
    let game = games::find(&record.game).unwrap();
    let checked = record.validate_for(game).unwrap();
    let verified = verify_checked(&checked, PlayedBy::Person).unwrap();
    let hash = format_hash(verified.final_hash.expect("the fixture verifies"));
    let view = ReplayView {
        id: "t".into(),
        record,
        controller: None,
        status: TrialStatus::Verified,
        rejection_reason: None,
        final_hash: Some(hash.clone()),
    };
    (ReplaySession::new(game, view).unwrap(), hash)
}

fn state_hash(s: &ReplaySession) -> u64 {
    s.track().sim().state_hash()
}

const KEYS_WIN: &str = include_str!("../../../tests/fixtures/won-varying-number-n30.json");
const POINTER_WIN: &str = include_str!("../../../tests/fixtures/won-robot-positioning-n1.json");

#[test]
fn a_won_trial_replays_to_its_win_and_the_verifiers_hash() {
    for fixture in [KEYS_WIN, POINTER_WIN] {
        let (mut s, hash) = session_of(fixture);
        let ticks = s.record().completion_ticks;
        assert_eq!(s.last_tick(), ticks);
        s.run_ticks(u32::MAX);
        assert_eq!(s.tick(), ticks);
        let ending = s.track().ending().unwrap();
        assert_eq!(ending.end, Ok(End::Won));
        let a = s.agreement().unwrap();
        assert_eq!(
            (a.outcome_agrees, a.ticks_agree, a.hash_agrees),
            (true, true, Some(true))
        );
        assert_eq!(a.final_hash, hash);
        assert_eq!(s.track().paths().0.len() as u32, ticks + 1, "a mean for every tick");
    }
}

#[test]
fn a_seek_gives_the_state_playing_through_gives() {
    let (mut through, _) = session_of(KEYS_WIN);
    let ticks = through.record().completion_ticks;
    let targets = [
        0,
        1,
        SNAPSHOT_TICKS - 1,
        SNAPSHOT_TICKS,
        SNAPSHOT_TICKS + 7,
        ticks / 2,
        ticks - 1,
        ticks,
    ];
    let mut expected = Vec::new();
    for t in 0..=ticks {
        if targets.contains(&t) {
            expected.push((t, state_hash(&through)));
        }
        through.run_ticks(1);
    }
    let (mut seeker, _) = session_of(KEYS_WIN);
    // Forward from the start, back from the end, then in a jumble, as a scrub bar goes.
    seeker.seek_now(ticks);
    for &(t, hash) in expected.iter().rev().chain(expected.iter()) {
        seeker.seek_now(t);
        assert_eq!((seeker.tick(), state_hash(&seeker)), (t, hash), "seek to {t}");
    }
    seeker.seek_now(SNAPSHOT_TICKS + 8);
    seeker.step_back();
    assert_eq!(seeker.tick(), SNAPSHOT_TICKS + 7);
    assert_eq!(state_hash(&seeker), expected[4].1, "a step back is a seek");
    seeker.seek_now(u32::MAX);
    assert_eq!(seeker.tick(), ticks, "a seek stops at the log's end");
}

#[test]
fn playing_runs_at_the_speed_and_stops_at_the_end() {
    let (mut s, _) = session_of(KEYS_WIN);
    s.set_speed(4.0);
    s.toggle_play();
    let frame = 1000.0 / 60.0;
    s.frame(0.0, |_| true);
    let before = s.tick();
    s.frame(frame, |_| true);
    assert_eq!(s.tick() - before, 4, "4 ticks a frame at 4x");
    s.set_speed(0.25);
    let before = s.tick();
    let ran: u32 = (1..=8).map(|i| s.frame(frame + f64::from(i) * frame, |_| true)).sum();
    assert_eq!((ran, s.tick() - before), (2, 2), "a tick every 4 frames at a quarter");
    s.set_speed(16.0);
    let mut now = 1000.0;
    while s.is_playing() {
        now += frame;
        s.frame(now, |_| true);
    }
    assert_eq!(s.tick(), s.record().completion_ticks, "it pauses at the end");
    s.toggle_play();
    assert_eq!(s.tick(), 0, "play at the end starts again");
}

#[test]
fn the_race_is_the_controllers_own_trial_on_the_level_and_seed() {
    // The journal maze at its default noise, seed 1: VI+PF+OR delivers at tick 3111 with
    // this hash (tests/fixtures/ai-vi-pf-or.json, the headless controller's).
    let json = r#"{"game":"journal-maze","parameter":5,"seed":1,"input":[{"n":600,"k":2}],"outcome":"abandoned","completion_ticks":600}"#;
    let record: TrialRecord = serde_json::from_str(json).unwrap();
    let game = games::find(&record.game).unwrap();
    let view = ReplayView {
        id: "t".into(),
        record,
        controller: None,
        status: TrialStatus::Rejected,
        rejection_reason: None,
        final_hash: None,
    };
    let mut s = ReplaySession::new(game, view).unwrap();
    s.set_overlay(ReplayOverlay::Race, true);
    s.run_ticks(u32::MAX);
    assert_eq!(s.race().unwrap().tick(), 600, "the race keeps to the replay's tick");
    let mut race = s.race().unwrap().clone();
    race.seek(u32::MAX);
    let ending = race.ending().unwrap();
    assert_eq!((race.tick(), ending.end), (3111, Ok(End::Won)));
    assert_eq!(format_hash(ending.final_hash), "ccec49f77056bbfc");
    assert_eq!(s.race_result(), Some((AiOutcome::Delivered, 3111)));
    s.set_overlay(ReplayOverlay::Race, false);
    assert!(s.race().is_none());
}

#[test]
fn a_seek_goes_on_a_budget_at_a_time_and_ends_where_a_seek_at_once_does() {
    let (mut now, _) = session_of(KEYS_WIN);
    let ticks = now.record().completion_ticks;
    now.seek_now(ticks - 5);
    let (mut paced, _) = session_of(KEYS_WIN);
    paced.seek(ticks - 5);
    assert_eq!(paced.shown_tick(), ticks - 5, "the scrub bar shows where it goes");
    let mut frames = 0;
    while paced.seeking().is_some() {
        assert_eq!(paced.frame(0.0, |_| true), 0, "no playing ticks while seeking");
        paced.go_on_seeking(|ran| ran < 100);
        frames += 1;
    }
    assert_eq!(frames, (ticks - 5).div_ceil(100) as usize, "100 ticks a frame");
    assert_eq!((paced.tick(), state_hash(&paced)), (now.tick(), state_hash(&now)));
}
