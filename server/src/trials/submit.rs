//! Storing a finished trial (`POST /api/trials`): its record is checked, must be the
//! trial's that the server handed out to the same participant (game, variant, parameter,
//! seed), and is stored pending its replay (`crate::verification`). A trial has one record:
//! the same one sent again gets its receipt, so retrying is always safe; another one is a
//! conflict.

use swarm_core::game::GameDefinition;
use swarm_core::record::{CheckedRecord, TrialRecord};
use swarm_core::trial_protocol::{Receipt, Submission, TrialStatus};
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

/// What a submission came to.
#[derive(Debug, PartialEq)]
pub enum Submitted {
    /// Stored now, pending its verification.
    New(Receipt),
    /// Stored before (the same record): its status so far.
    Again(Receipt),
}

/// Stores `submission` for `participant`, sent from a browser naming itself `user_agent`.
/// Returns once the trial is committed: an acknowledged trial is on disk.
pub async fn submit(
    store: &Store,
    writer: &TrialWriter,
    participant: &str,
    submission: Submission<Uuid>,
    user_agent: Option<&str>,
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
    let row = NewTrial::submitted(&checked, &assigned, user_agent, diagnostics);
    let receipt = |status| Receipt {
        id: trial_id.clone(),
        status,
    };
    match writer.insert(row).await? {
        Written::Inserted => Ok(Submitted::New(receipt(TrialStatus::Pending))),
        // A client that did not hear the first answer (a dropped connection, a page closed)
        // sends the same record again.
        Written::AlreadyStored => Ok(Submitted::Again(receipt(
            resubmitted(store, &trial_id, participant, &record).await?,
        ))),
    }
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
        let submitted = submit(&t.store, &t.writer, &t.me, sent, Some("UA")).await.unwrap();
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
            refusal(submit(&t.store, &t.writer, &t.me, slow, None).await),
            "diagnostics.ticks_per_second must be between 0 and 1000, not -3"
        );
        // Someone else's trial is as absent as a made-up one.
        let other = testing::participant(&t.store).await;
        let stolen = submit(&t.store, &t.writer, &other, submission(&started, honest), None).await;
        assert!(matches!(stolen, Err(TrialError::NotFound(why)) if why.starts_with("no trial")));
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
