//! For the trial operations' unit tests: a real store (a SQLite file in a temporary
//! directory, migrated as a server's) with its writer and a participant, their starts and
//! submissions, and records a trial can have.

use std::fmt::Debug;

use swarm_core::game::{GameDefinition, ParameterValue};
use swarm_core::input::{InputLog, InputRun};
use swarm_core::record::{Outcome, TrialRecord};
use swarm_core::rng::SimRng;
use swarm_core::trial_protocol::{StartRequest, Started, Submission};
use swarm_core::trial_run::IDLE_TICKS_BEFORE_PAUSE;
use uuid::Uuid;

use super::error::TrialError;
use super::start::{start, Draw, PlayedLevels};
use super::submit::{submit, Submitted};
use super::writer::TrialWriter;
use crate::db::Store;

/// A store, its writer and a participant, for as long as this value lives (the store's
/// directory is removed after).
pub struct Bench {
    pub store: Store,
    pub writer: TrialWriter,
    /// The participant the helpers act as.
    pub me: String,
    _dir: tempfile::TempDir,
}

pub async fn bench() -> Bench {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let url = format!("sqlite://{}", dir.path().join("trials.db").display());
    let store = crate::db::connect(&url).await.expect("the store opens");
    let me = participant(&store).await;
    Bench {
        writer: TrialWriter::spawn(store.clone()),
        store,
        me,
        _dir: dir,
    }
}

/// A new participant of `store` (as the participant middleware makes one): their id.
pub async fn participant(store: &Store) -> String {
    let id = Uuid::new_v4().hyphenated().to_string();
    sqlx::query("INSERT INTO participants (id, created_at) VALUES ($1, $2)")
        .bind(&id)
        .bind(crate::timestamp::now())
        .execute(&store.pool)
        .await
        .expect("a participant is stored");
    id
}

/// The balanced draw of a table that always says its level.
pub struct Always(pub ParameterValue);

impl PlayedLevels for Always {
    async fn draw_balanced(
        &self,
        _: &Store,
        _: &'static GameDefinition,
        _: &mut SimRng,
    ) -> sqlx::Result<ParameterValue> {
        Ok(self.0.clone())
    }
}

/// Uniform draws for every game.
pub const UNIFORM: Draw<'static, Always> = Draw {
    balanced: &[],
    played: &Always(ParameterValue::Integer(0)),
};

impl Bench {
    /// A person's start of `game`, as [`Self::me`].
    pub async fn start(&self, game: &str) -> Started {
        start(&self.store, UNIFORM, &self.me, StartRequest::person(game))
            .await
            .expect("a person's start")
    }

    /// Submits `record` for `started`, as [`Self::me`].
    pub async fn submit(&self, started: &Started, record: TrialRecord) -> Result<Submitted, TrialError> {
        submit(
            &self.store,
            &self.writer,
            &self.me,
            submission(started, record),
            None,
            super::submit::UNCHECKED,
        )
        .await
    }
}

pub fn submission(started: &Started, record: TrialRecord) -> Submission<Uuid> {
    Submission {
        trial_id: Uuid::parse_str(&started.trial_id).expect("trial ids are UUIDs"),
        record,
        diagnostics: None,
    }
}

/// An honest record of the trial `started`: half a second of one key, then idle until the
/// pause ran out (the page ends the trial so), which verification accepts at any level.
pub fn abandoned(started: &Started) -> TrialRecord {
    let input = InputLog::from_runs(vec![InputRun::keys(30, 2), InputRun::keys(IDLE_TICKS_BEFORE_PAUSE, 0)]);
    TrialRecord {
        game: started.game.clone(),
        variant: None,
        parameter: started.parameter.clone(),
        seed: started.seed,
        completion_ticks: u32::try_from(input.ticks()).expect("a short log"),
        input,
        outcome: Outcome::Abandoned,
        end_reason: None,
    }
}

/// Why an operation refused, which it must have.
pub fn refusal<T: Debug>(result: Result<T, TrialError>) -> String {
    match result {
        Err(TrialError::Refused(why)) => why,
        other => panic!("not refused: {other:?}"),
    }
}
