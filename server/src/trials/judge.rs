//! Replay verification's two steps on the trials (the worker that runs them is
//! `crate::verification`): [`claim`] takes pending trials for a lease and readies each for
//! its replay, under the rules of who played it and the definition it was assigned under;
//! [`judge`] replays one and gives its verdict, as stored
//! ([`TrialVerdict`], through [`super::writer`]).

use sqlx::AnyPool;
use swarm_core::game::GameDefinition;
use swarm_core::record::TrialRecord;
use swarm_core::verify::{verify_checked, PlayedBy};

use super::rows::ClaimedTrial;
use super::writer::TrialWriter;
use super::writes::{Claim, TrialVerdict};

/// A claimed trial ready for its replay: its record, who played it and the definition of
/// its game it is replayed under; or why it cannot be replayed (its row does not read back,
/// its controller or definition is unknown), which rejects it.
pub struct Replay {
    pub id: String,
    pub input: Result<(TrialRecord, PlayedBy, &'static GameDefinition), String>,
}

impl Replay {
    /// Whether it is an AI trial (the automatic controller played it).
    pub fn by_controller(&self) -> bool {
        matches!(self.input, Ok((_, PlayedBy::Controller { .. }, _)))
    }
}

/// Claims pending trials as `claim` says and readies them for their replay.
pub async fn claim(pool: &AnyPool, writer: &TrialWriter, claim: Claim) -> sqlx::Result<Vec<Replay>> {
    let claimed = writer.claim(claim).await?;
    let mut replays = Vec::with_capacity(claimed.len());
    for trial in claimed {
        replays.push(ready(pool, trial).await);
    }
    Ok(replays)
}

async fn ready(pool: &AnyPool, trial: ClaimedTrial) -> Replay {
    let input = match trial
        .record
        .and_then(|record| Ok((record, PlayedBy::of_controller(trial.controller.as_deref())?)))
    {
        // Verified under the definition the trial was assigned under.
        Ok((record, by)) => crate::experiments::definition_for(pool, &record.game, trial.definition_version.as_deref())
            .await
            .map(|game| (record, by, game)),
        Err(e) => Err(e),
    };
    Replay { id: trial.id, input }
}

/// The verdict on a claimed trial: its replay's (CPU-bound: run it off the async threads).
pub fn judge(replay: Replay) -> TrialVerdict {
    let verdict = replay
        .input
        .map_err(|e| format!("the stored trial does not parse: {e}"))
        .and_then(|(record, by, game)| {
            let checked = record.validate_for(game).map_err(|e| e.to_string())?;
            verify_checked(&checked, by).map_err(|e| e.to_string())
        });
    TrialVerdict { id: replay.id, verdict }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trials::kinds::Status;
    use crate::trials::own;
    use crate::trials::testing;
    use swarm_core::record::{EndReason, Outcome};
    use swarm_core::verify::{Checked, Verdict};

    fn claim_of(by: &str) -> Claim {
        let now = time::OffsetDateTime::now_utc();
        Claim {
            by: by.into(),
            until: crate::timestamp::format(now + time::Duration::minutes(5)),
            now: crate::timestamp::format(now),
            limit: 10,
            max_ticks: u64::MAX,
            people_only: false,
        }
    }

    #[tokio::test]
    async fn claimed_trials_are_replayed_and_their_verdicts_stored_as_found() {
        let t = testing::bench().await;
        let honest = t.start("varying-number").await;
        let forged = t.start("varying-number").await;
        t.submit(&honest, testing::abandoned(&honest)).await.unwrap();
        let forged_record = TrialRecord {
            outcome: Outcome::Won,
            ..testing::abandoned(&forged)
        };
        t.submit(&forged, forged_record).await.unwrap();

        let replays = claim(&t.store.pool, &t.writer, claim_of("me")).await.unwrap();
        assert_eq!(replays.len(), 2);
        let again = claim(&t.store.pool, &t.writer, claim_of("another")).await.unwrap();
        assert!(again.is_empty(), "held by the lease");
        let verdicts: Vec<TrialVerdict> = replays.into_iter().map(judge).collect();
        let of = |id: &str| verdicts.iter().find(|v| v.id == id).unwrap();
        let honest_checked = of(&honest.trial_id).verdict.clone().unwrap();
        assert_eq!(
            (honest_checked.verdict, honest_checked.end_reason, honest_checked.score),
            (Verdict::Verified, Some(EndReason::Idle), None)
        );
        assert!(
            honest_checked.final_hash.is_some(),
            "a verified trial's final hash is kept"
        );
        assert!(
            matches!(
                &of(&forged.trial_id).verdict,
                Ok(Checked {
                    verdict: Verdict::Rejected(_),
                    ..
                })
            ),
            "{:?}",
            of(&forged.trial_id)
        );
        let reason = of(&forged.trial_id).rejection_reason();
        t.writer.record_verdicts(verdicts).await.unwrap();

        let stored = own::trial(&t.store.pool, &honest.trial_id, &t.me)
            .await
            .unwrap()
            .unwrap();
        assert_eq!(
            (stored.status, stored.record.end_reason),
            (Status::Verified, Some(EndReason::Idle))
        );
        assert!(stored.verified_seq.is_some());
        let stored = own::trial(&t.store.pool, &forged.trial_id, &t.me)
            .await
            .unwrap()
            .unwrap();
        assert_eq!((stored.status, stored.rejection_reason), (Status::Rejected, reason));
    }

    #[test]
    fn a_trial_that_cannot_be_replayed_is_rejected_saying_why() {
        let verdict = judge(Replay {
            id: "t".into(),
            input: Err("unknown controller \"hal\"".into()),
        });
        assert_eq!(verdict.status(), Status::Rejected);
        assert_eq!(
            verdict.rejection_reason().as_deref(),
            Some("the stored trial does not parse: unknown controller \"hal\"")
        );
        assert_eq!(
            PlayedBy::of_controller(Some("hal")),
            Err("unknown controller \"hal\"".into())
        );
    }
}
