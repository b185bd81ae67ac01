//! A participant's view of one of their trials (`GET /api/trials/{id}`) and of its
//! verification alone (`GET /api/trials/{id}/status`, which the end screen asks while the
//! verdict is pending). A trial is shown to its own participant only: the view contains the
//! participant id, which is all it takes to act as that participant.

use swarm_core::time::ticks_to_seconds;
use swarm_core::trial_protocol::{paths, StatusView, TrialStatus, TrialView};
use uuid::Uuid;

use super::error::TrialError;
use super::kinds::Status;
use super::own;
use crate::db::Store;

/// The trial `id` of `participant`, whole.
pub async fn trial(store: &Store, participant: &str, id: &str) -> Result<TrialView, TrialError> {
    let id = trial_id(id)?;
    let trial = own::trial(&store.pool, &id, participant)
        .await?
        .ok_or_else(|| not_found(&id))?;
    let record = &trial.record;
    Ok(TrialView {
        variant: trial.variant().to_owned(),
        game: record.game.clone(),
        parameter: record.parameter.clone(),
        seed: record.seed,
        outcome: record.outcome,
        end_reason: record.end_reason,
        completion_ticks: record.completion_ticks,
        completion_seconds: ticks_to_seconds(record.completion_ticks),
        score: trial.score,
        input: record.input.clone(),
        user_agent: trial.user_agent,
        source: trial.origin.as_str().to_owned(),
        controller: trial.controller,
        status: shown(&id, trial.status)?,
        rejection_reason: trial.rejection_reason,
        created_at: trial.created_at,
        replay_url: paths::replay(&trial.id),
        id: trial.id,
        participant_id: trial.participant_id,
    })
}

/// Where the trial `id` of `participant` is in its verification.
pub async fn status(store: &Store, participant: &str, id: &str) -> Result<StatusView, TrialError> {
    let id = trial_id(id)?;
    let (status, rejection_reason) = own::status(&store.pool, &id, participant)
        .await?
        .ok_or_else(|| not_found(&id))?;
    Ok(StatusView {
        status: shown(&id, status)?,
        rejection_reason,
        id,
    })
}

/// A trial id as stored (hyphenated, lower case), from any spelling of a UUID.
pub(super) fn trial_id(id: &str) -> Result<String, TrialError> {
    let id = Uuid::try_parse(id).map_err(|_| TrialError::Malformed(format!("trial id {id:?} is not a UUID")))?;
    Ok(id.hyphenated().to_string())
}

fn not_found(id: &str) -> TrialError {
    TrialError::NotFound(format!("no trial {id} of this participant"))
}

/// A stored trial's status as the API shows it.
pub(super) fn shown(id: &str, status: Status) -> Result<TrialStatus, TrialError> {
    status
        .shown()
        .ok_or_else(|| TrialError::Internal(format!("trial {id} has the status {}", status.as_str())))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trials::testing;

    #[tokio::test]
    async fn a_participant_reads_their_own_trial_and_no_one_elses() {
        let t = testing::bench().await;
        let started = t.start("varying-number").await;
        let record = testing::abandoned(&started);
        t.submit(&started, record.clone()).await.unwrap();

        let view = trial(&t.store, &t.me, &started.trial_id).await.unwrap();
        assert_eq!((&view.id, &view.participant_id), (&started.trial_id, &t.me));
        assert_eq!(
            (&view.parameter, view.seed, &view.input),
            (&record.parameter, record.seed, &record.input)
        );
        assert_eq!((view.status, view.source.as_str()), (TrialStatus::Pending, "live"));
        let replay = format!("/trials/{}/replay", started.trial_id);
        assert_eq!(view.replay_url, replay, "its sender may watch it while pending");
        let shown = status(&t.store, &t.me, &started.trial_id.to_uppercase()).await.unwrap();
        assert_eq!(
            shown,
            StatusView {
                id: started.trial_id.clone(),
                status: TrialStatus::Pending,
                rejection_reason: None
            },
            "any spelling of the id"
        );

        let other = testing::participant(&t.store).await;
        let theirs = trial(&t.store, &other, &started.trial_id).await;
        let absent = format!("no trial {} of this participant", started.trial_id);
        assert!(matches!(theirs, Err(TrialError::NotFound(why)) if why == absent));
        assert!(matches!(
            status(&t.store, &other, &started.trial_id).await,
            Err(TrialError::NotFound(_))
        ));
        let malformed = status(&t.store, &t.me, "not-a-uuid").await;
        assert!(matches!(malformed, Err(TrialError::Malformed(why)) if why == "trial id \"not-a-uuid\" is not a UUID"));
    }
}
