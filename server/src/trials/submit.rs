//! Storing a finished trial (`POST /api/trials`): its record is checked, must be the
//! trial's that the server handed out to the same participant (game, variant, parameter,
//! seed), and is stored pending its replay (`crate::verification`). A trial has one record:
//! the same one sent again gets its receipt, so retrying is always safe; another one is a
//! conflict.
//!
//! The real-time rule: a person's trial must have been playable in the time it took. Its
//! simulated time (its ticks at 60 a second) must fit between the trial's start (when the
//! server handed it out) and its arrival here, give or take the slack
//! (`--plausibility-slack-seconds`). The client's clock only ever runs ticks the wall clock
//! has paid for (and the pause and a hidden page stop it), so a real player's trial always
//! fits; one that arrives sooner was not played by a person in real time. It is stored
//! rejected at once, with the reason, costing the verifier no replay, and shown to its
//! sender like any rejected trial. One delivered later (the outbox) is fine. Checked here,
//! where both times are the server's own, rather than from the browser's frame report,
//! which is the client's word and only ever evidence beside it.

use std::time::Duration;

use swarm_core::game::GameDefinition;
use swarm_core::record::{CheckedRecord, TrialRecord};
use swarm_core::time::TICK_HZ;
use swarm_core::trial_protocol::{Receipt, Submission, TrialStatus};
use time::format_description::well_known::Rfc3339;
use time::OffsetDateTime;
use uuid::Uuid;

use super::assignments::{self, Assignment};
use super::error::TrialError;
use super::own;
use super::rows::NewTrial;
use super::writer::TrialWriter;
use super::writes::Written;
use crate::db::Store;

/// Longest user-agent string stored, in characters; real ones are far shorter.
const USER_AGENT_MAX_CHARS: usize = 512;

/// A slack that turns the real-time rule off: for the unit tests' benches, which submit at
/// once (the test servers' flag does the same: `--plausibility-slack-seconds`).
#[cfg(test)]
pub const UNCHECKED: Duration = Duration::MAX;

/// What a submission came to.
#[derive(Debug, PartialEq)]
pub enum Submitted {
    /// Stored now, pending its verification.
    New(Receipt),
    /// Stored before (the same record): its status so far.
    Again(Receipt),
}

/// Stores `submission` for `participant`, sent from a browser naming itself `user_agent`;
/// a person's trial that arrived more than `slack` sooner than it could have been played is
/// stored rejected. Returns once the trial is committed: an acknowledged trial is on disk.
pub async fn submit(
    store: &Store,
    writer: &TrialWriter,
    participant: &str,
    submission: Submission<Uuid>,
    user_agent: Option<&str>,
    slack: Duration,
) -> Result<Submitted, TrialError> {
    let Submission {
        trial_id,
        record,
        diagnostics,
    } = submission;
    let diagnostics = diagnostics.unwrap_or_default();
    diagnostics.validate().map_err(TrialError::Refused)?;
    let trial_id = trial_id.hyphenated().to_string();
    let assigned = assignments::find(&store.pool, &trial_id, participant).await;
    let checked = match record.validate() {
        Ok(checked) => checked,
        // The current definition refuses it; the version it was assigned under may not (its
        // file was edited since the start). Otherwise the record's own error.
        Err(e) => match assigned.as_ref().ok().and_then(Option::as_ref) {
            Some(a) => assigned_definition(store, a, &record)
                .await
                .and_then(|game| record.validate_for(game).ok()),
            None => None,
        }
        .ok_or_else(|| TrialError::refused(e))?,
    };
    // Someone else's trial gets the same answer as a made-up id: existence is not revealed.
    let assigned = assigned?
        .ok_or_else(|| TrialError::NotFound(format!("no trial {trial_id} was started by this participant")))?;
    matches_assignment(&checked, &assigned)?;
    let user_agent = user_agent.map(|ua| ua.chars().take(USER_AGENT_MAX_CHARS).collect());
    let mut row = NewTrial::submitted(&checked, &assigned, user_agent, diagnostics);
    let issued_at = OffsetDateTime::parse(&assigned.started_at, &Rfc3339).ok();
    if let (None, Some(issued_at)) = (&assigned.controller, issued_at) {
        let took = (OffsetDateTime::now_utc() - issued_at)
            .try_into()
            .unwrap_or(Duration::ZERO);
        let played = played(checked.record());
        row.rejected = too_soon(played, took, slack);
        if row.rejected.is_some() {
            // Evidence for the researcher: a participant's repeated attempts show in the log.
            tracing::warn!(
                trial = %trial_id,
                played_s = played.as_secs_f64(),
                took_s = took.as_secs_f64(),
                "trial rejected as implausible"
            );
        }
    }
    let stored_as = row.status().shown().unwrap_or(TrialStatus::Pending);
    let receipt = |status| Receipt {
        id: trial_id.clone(),
        status,
    };
    match writer.insert(row).await? {
        Written::Inserted => Ok(Submitted::New(receipt(stored_as))),
        // A client that did not hear the first answer (a dropped connection, a page closed)
        // sends the same record again.
        Written::AlreadyStored => Ok(Submitted::Again(receipt(
            resubmitted(store, &trial_id, participant, &record).await?,
        ))),
    }
}

/// The simulated time `record` covers: its ticks (its log's, or its end's if later) at 60 a
/// second.
fn played(record: &TrialRecord) -> Duration {
    let ticks = record.input.ticks().max(u64::from(record.completion_ticks));
    Duration::from_millis(ticks.saturating_mul(1000) / u64::from(TICK_HZ))
}

/// Why a trial of `played` simulated time that arrived `took` after its start could not
/// have been played in real time; `None` when it could (within `slack`).
fn too_soon(played: Duration, took: Duration, slack: Duration) -> Option<String> {
    (played > took.saturating_add(slack)).then(|| {
        format!(
            "implausible: the record covers {:.1} s of play but arrived {:.1} s after the trial's start \
             (a trial cannot be played faster than real time; slack {} s)",
            played.as_secs_f64(),
            took.as_secs_f64(),
            slack.as_secs()
        )
    })
}

/// The definition `assigned` was assigned under, when it is another version than the
/// registered one.
async fn assigned_definition(
    store: &Store,
    assigned: &Assignment,
    record: &TrialRecord,
) -> Option<&'static GameDefinition> {
    let version = assigned.definition_version.as_deref()?;
    let current = swarm_core::games::find(&record.game).and_then(|g| g.version);
    if current == Some(version) {
        return None;
    }
    crate::experiments::definition_for(&store.pool, &record.game, Some(version))
        .await
        .ok()
}

/// Refuses a record of another game, variant, parameter or seed than its trial's.
fn matches_assignment(checked: &CheckedRecord<'_>, assigned: &Assignment) -> Result<(), TrialError> {
    let record = checked.record();
    if record.game != assigned.game {
        return Err(mismatch("game", &record.game, &assigned.game));
    }
    if checked.variant() != assigned.variant {
        return Err(mismatch("variant", checked.variant(), &assigned.variant));
    }
    if record.parameter != assigned.parameter {
        return Err(mismatch("parameter", &record.parameter, &assigned.parameter));
    }
    if record.seed != assigned.seed {
        return Err(mismatch("seed", record.seed, assigned.seed));
    }
    Ok(())
}

fn mismatch(field: &str, got: impl std::fmt::Display, assigned: impl std::fmt::Display) -> TrialError {
    TrialError::Refused(format!(
        "record.{field} is {got} but trial was assigned {field} {assigned}"
    ))
}

/// The status of a trial submitted again, when the record is the one stored; a conflict
/// when it differs (a trial has one record, and the first one stored stays).
async fn resubmitted(
    store: &Store,
    trial_id: &str,
    participant: &str,
    record: &TrialRecord,
) -> Result<TrialStatus, TrialError> {
    let stored = own::trial(&store.pool, trial_id, participant)
        .await?
        .ok_or_else(|| TrialError::Internal(format!("trial {trial_id} is stored but not found")))?;
    let same = stored.record.outcome == record.outcome
        && stored.record.completion_ticks == record.completion_ticks
        && stored.record.input == record.input;
    if !same {
        return Err(TrialError::Conflict(format!(
            "trial {trial_id} was already submitted with a different record"
        )));
    }
    super::read::shown(trial_id, stored.status)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trials::testing::{self, refusal, submission};
    use swarm_core::game::ParameterValue;
    use swarm_core::input::{InputLog, InputRun};
    use swarm_core::trial_protocol::FrameReport;

    #[tokio::test]
    async fn a_record_is_stored_as_sent_and_pending() {
        let t = testing::bench().await;
        let started = t.start("varying-number").await;
        let record = testing::abandoned(&started);
        let mut sent = submission(&started, record.clone());
        sent.diagnostics = Some(FrameReport {
            ticks_per_second: Some(59.5),
            frames_per_second: None,
        });
        let submitted = submit(&t.store, &t.writer, &t.me, sent, Some("UA"), UNCHECKED)
            .await
            .unwrap();
        assert_eq!(
            submitted,
            Submitted::New(Receipt {
                id: started.trial_id.clone(),
                status: TrialStatus::Pending
            })
        );
        let stored = own::trial(&t.store.pool, &started.trial_id, &t.me)
            .await
            .unwrap()
            .unwrap();
        let game = swarm_core::games::find("varying-number").unwrap();
        assert_eq!(
            stored.record,
            TrialRecord {
                variant: Some(game.default_variant().to_owned()),
                ..record
            },
            "read back as written, the variant resolved"
        );
        assert_eq!(stored.user_agent.as_deref(), Some("UA"));
    }

    #[tokio::test]
    async fn a_record_that_is_not_the_trials_is_refused_naming_what_differs() {
        let t = testing::bench().await;
        let started = t.start("varying-number").await;
        let honest = testing::abandoned(&started);
        let ParameterValue::Integer(n) = started.parameter else {
            panic!("a number of robots")
        };
        let other_level = if n == 500 { 1 } else { n + 1 };
        let variant = started.variant.clone().unwrap();
        let cases = [
            (
                TrialRecord {
                    game: "varying-noise".into(),
                    parameter: ParameterValue::Integer(0),
                    ..honest.clone()
                },
                "record.game is varying-noise but trial was assigned game varying-number".to_owned(),
            ),
            (
                TrialRecord {
                    variant: Some("diameter-force".into()),
                    ..honest.clone()
                },
                format!("record.variant is diameter-force but trial was assigned variant {variant}"),
            ),
            (
                TrialRecord {
                    parameter: ParameterValue::Integer(other_level),
                    ..honest.clone()
                },
                format!("record.parameter is {other_level} but trial was assigned parameter {n}"),
            ),
            (
                TrialRecord {
                    seed: started.seed ^ 1,
                    ..honest.clone()
                },
                format!(
                    "record.seed is {} but trial was assigned seed {}",
                    started.seed ^ 1,
                    started.seed
                ),
            ),
            (
                TrialRecord {
                    input: InputLog::from_runs(vec![InputRun::keys(0, 1)]),
                    ..honest.clone()
                },
                "input run 0 has n = 0; every run covers at least one tick".to_owned(),
            ),
        ];
        for (record, why) in cases {
            assert_eq!(refusal(t.submit(&started, record).await), why);
        }
        let mut slow = submission(&started, honest.clone());
        slow.diagnostics = Some(FrameReport {
            ticks_per_second: Some(-3.0),
            frames_per_second: None,
        });
        assert_eq!(
            refusal(submit(&t.store, &t.writer, &t.me, slow, None, UNCHECKED).await),
            "diagnostics.ticks_per_second must be between 0 and 1000, not -3"
        );
        // Someone else's trial is as absent as a made-up one.
        let other = testing::participant(&t.store).await;
        let stolen = submit(
            &t.store,
            &t.writer,
            &other,
            submission(&started, honest),
            None,
            UNCHECKED,
        )
        .await;
        assert!(matches!(stolen, Err(TrialError::NotFound(why)) if why.starts_with("no trial")));
    }

    #[test]
    fn a_trial_arriving_sooner_than_it_could_be_played_is_implausible() {
        let s = Duration::from_secs;
        assert_eq!(too_soon(s(50), s(60), s(3)), None, "delivered later: fine");
        assert_eq!(too_soon(s(50), s(48), s(3)), None, "within the slack");
        let why = too_soon(s(50), Duration::from_millis(100), s(3)).unwrap();
        assert_eq!(
            why,
            "implausible: the record covers 50.0 s of play but arrived 0.1 s after the trial's start \
             (a trial cannot be played faster than real time; slack 3 s)"
        );
        assert_eq!(too_soon(s(50), s(0), UNCHECKED), None);
        let record = TrialRecord {
            completion_ticks: 90,
            input: InputLog::from_runs(vec![InputRun::keys(60, 1)]),
            ..testing_record()
        };
        assert_eq!(played(&record), Duration::from_millis(1500));
    }

    fn testing_record() -> TrialRecord {
        TrialRecord {
            game: "varying-number".into(),
            variant: None,
            parameter: ParameterValue::Integer(1),
            seed: 1,
            input: InputLog::new(),
            outcome: swarm_core::record::Outcome::Abandoned,
            completion_ticks: 0,
            end_reason: None,
        }
    }

    #[tokio::test]
    async fn the_same_record_again_gets_its_receipt_and_another_one_is_a_conflict() {
        let t = testing::bench().await;
        let started = t.start("varying-number").await;
        let record = testing::abandoned(&started);
        let first = t.submit(&started, record.clone()).await.unwrap();
        let Submitted::New(receipt) = first else {
            panic!("{first:?}")
        };
        assert_eq!(
            t.submit(&started, record.clone()).await.unwrap(),
            Submitted::Again(receipt)
        );
        let other = TrialRecord {
            completion_ticks: record.completion_ticks - 1,
            ..record
        };
        let conflict = t.submit(&started, other).await;
        assert!(
            matches!(&conflict, Err(TrialError::Conflict(why)) if why.ends_with("was already submitted with a different record")),
            "{conflict:?}"
        );
    }
}
