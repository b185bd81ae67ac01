//! Each message of the trial API held to its JSON, byte for byte: what the server has always
//! sent and the client has always sent. A sample read and written again must give the same
//! text, so a change of field order, of a name or of when a field is left out fails here.

use serde::de::DeserializeOwned;
use serde::Serialize;

use super::*;
use crate::game::ParameterValue;

fn same_bytes<T: Serialize + DeserializeOwned>(json: &str) -> T {
    let value: T = serde_json::from_str(json).unwrap_or_else(|e| panic!("{json}: {e}"));
    assert_eq!(serde_json::to_string(&value).unwrap(), json);
    value
}

const RECORD: &str = r#"{"game":"varying-number","variant":"constant-total-force","parameter":137,"seed":5,"input":[{"n":3,"k":4}],"outcome":"won","completion_ticks":3}"#;

#[test]
fn start_requests() {
    let person = same_bytes::<StartRequest>(r#"{"game":"varying-number"}"#);
    assert_eq!(person, StartRequest::person("varying-number"));
    let ai = same_bytes::<StartRequest>(
        r#"{"game":"journal-maze","controller":"vi-pf-or","variant":"hexagon","parameter":5,"seed":3}"#,
    );
    assert_eq!(ai.parameter, Some(ParameterValue::Integer(5)));
    let unknown = serde_json::from_str::<StartRequest>(r#"{"game":"x","level":3}"#).unwrap_err();
    assert!(unknown.to_string().contains("unknown field `level`"), "{unknown}");
}

#[test]
fn start_answers() {
    let person = same_bytes::<Started>(
        r#"{"trial_id":"0b9c5f3e-6d0e-4c3a-9a53-0c6c6c1d2e3f","game":"varying-number","variant":"constant-total-force","parameter":137,"seed":9007199254740991}"#,
    );
    assert_eq!(person.seed, (1u64 << 53) - 1);
    assert_eq!(person.controller, None);
    same_bytes::<Started>(
        r#"{"trial_id":"x","game":"journal-maze","variant":"hexagon","parameter":5,"seed":3,"controller":"vi-pf-or"}"#,
    );
    // A client reads an answer without the variant, or with fields it does not know.
    let lean: Started =
        serde_json::from_str(r#"{"trial_id":"x","game":"foraging","parameter":"global","seed":1,"issued_at":"now"}"#)
            .unwrap();
    assert_eq!(lean.variant, None);
    assert_eq!(lean.parameter, ParameterValue::Choice("global".into()));
}

#[test]
fn submissions() {
    let plain = same_bytes::<Submission>(&format!(r#"{{"trial_id":"t-1","record":{RECORD}}}"#));
    assert_eq!(plain.diagnostics, None);
    let reported = same_bytes::<Submission>(&format!(
        r#"{{"trial_id":"t-1","record":{RECORD},"diagnostics":{{"ticks_per_second":59.5,"frames_per_second":30.0}}}}"#
    ));
    assert_eq!(reported.diagnostics.and_then(|d| d.ticks_per_second), Some(59.5));
    same_bytes::<FrameReport>(r#"{"frames_per_second":12.5}"#);
    let unknown = serde_json::from_str::<Submission>(&format!(r#"{{"trial_id":"t","record":{RECORD},"x":1}}"#));
    assert!(unknown.is_err());
    // A report that is `null` is no report (the server has always refused it).
    let null =
        serde_json::from_str::<Submission>(&format!(r#"{{"trial_id":"t","record":{RECORD},"diagnostics":null}}"#));
    assert!(null.unwrap_err().to_string().contains("invalid type: null"));
}

#[test]
fn frame_reports_out_of_range_are_named() {
    let ok = FrameReport {
        ticks_per_second: Some(59.9),
        frames_per_second: Some(0.0),
    };
    assert_eq!(ok.validate(), Ok(()));
    assert_eq!(FrameReport::default().validate(), Ok(()));
    let slow = FrameReport {
        frames_per_second: Some(-1.0),
        ..ok
    };
    assert_eq!(
        slow.validate(),
        Err("diagnostics.frames_per_second must be between 0 and 1000, not -1".into())
    );
    let fast = FrameReport {
        ticks_per_second: Some(1000.5),
        ..ok
    };
    assert!(fast.validate().unwrap_err().starts_with("diagnostics.ticks_per_second"));
}

#[test]
fn receipts_statuses_and_errors() {
    let receipt = same_bytes::<Receipt>(r#"{"id":"abc","status":"pending"}"#);
    assert_eq!(receipt.status, TrialStatus::Pending);
    for s in TrialStatus::ALL {
        assert_eq!(TrialStatus::from_name(s.as_str()), Some(s));
        assert_eq!(serde_json::to_string(&s).unwrap(), format!("\"{}\"", s.as_str()));
    }
    same_bytes::<StatusView>(r#"{"id":"abc","status":"verified"}"#);
    same_bytes::<StatusView>(r#"{"id":"abc","status":"rejected","rejection_reason":"the replay ended at tick 90"}"#);
    same_bytes::<ErrorBody>(r#"{"error":"unknown game \"chess\""}"#);
}

#[test]
fn a_trials_view() {
    let view = same_bytes::<TrialView>(
        r#"{"id":"t","participant_id":"p","game":"varying-number","variant":"constant-total-force","parameter":137,"seed":5,"outcome":"abandoned","end_reason":"idle","completion_ticks":600,"completion_seconds":10.0,"input":[{"k":0,"n":600}],"user_agent":null,"source":"live","status":"rejected","rejection_reason":"why","created_at":"2026-12-24T10:00:00Z","replay_url":"/trials/t/replay"}"#,
    );
    assert_eq!(view.input.runs()[0].n, 600);
    assert_eq!(view.replay_url, paths::replay(&view.id));
    same_bytes::<TrialView>(
        r#"{"id":"t","participant_id":"p","game":"foraging","variant":"standard","parameter":"global","seed":5,"outcome":"won","completion_ticks":3,"completion_seconds":0.05,"score":0.9,"input":[{"k":0,"n":3,"p":[1000,930]}],"user_agent":"UA","source":"ai","controller":"vi","status":"verified","created_at":"x","replay_url":"/trials/t/replay"}"#,
    );
}
