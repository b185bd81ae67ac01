//! The JSON API: handing out trials and storing completed ones.
//!
//! The server picks every trial's parameter and seed (`POST /api/trials/start`) and accepts
//! a record only for a trial it handed out to the same participant, so the stored data have
//! the server's uniform parameter distribution, not whatever clients send.
//!
//! Trials of the automatic controller (`/watch`) start with a `"controller"` (a preset name)
//! and may choose their `parameter` and `seed`: there is no random assignment to protect, and
//! the viewer's world is the point. They are stored with `source = 'ai'` and the preset, and
//! the results leave them out unless asked (`source=ai`). A human trial cannot name a
//! parameter or seed, so the human assignment is exactly as before.

use axum::extract::{Path, State};
use axum::http::header::USER_AGENT;
use axum::http::{HeaderMap, StatusCode};
use axum::routing::{get, post};
use axum::{Json, Router};

use serde::{Deserialize, Serialize};
use serde_json::Value;
use swarm_core::controller::config::Preset;
use swarm_core::game::{GameDefinition, ParameterValue};
use swarm_core::games;
use swarm_core::record::TrialRecord;
use swarm_core::rng::{SimRng, Stream, MAX_SEED};
use swarm_core::time::ticks_to_seconds;
use uuid::Uuid;

use crate::ai_worlds::drivable;
use crate::error::{ApiError, ApiJson};
use crate::participant::Participant;
use crate::state::AppState;
use crate::trials::diagnostics::ClientDiagnostics;
use crate::trials::kinds::{Origin, Status};
use crate::trials::rows::NewTrial;
use crate::trials::writes::Written;
use crate::trials::{assignments, holds, own};

/// Longest user-agent string stored, in characters; real ones are far shorter.
const USER_AGENT_MAX_CHARS: usize = 512;

pub fn router() -> Router<AppState> {
    Router::new()
        .route("/trials/start", post(start_trial))
        .route("/trials", post(submit_trial))
        .route("/trials/{id}", get(get_trial))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StartRequest {
    game: String,
    #[serde(default)]
    variant: Option<String>,
    /// An automatic controller's trial: its preset.
    #[serde(default)]
    controller: Option<String>,
    /// AI trials only: the world's parameter and seed (drawn when absent).
    #[serde(default)]
    parameter: Option<ParameterValue>,
    #[serde(default)]
    seed: Option<u64>,
}

/// The answer to a start: the trial handed out.
#[derive(Serialize)]
struct Started {
    trial_id: Uuid,
    game: &'static str,
    variant: &'static str,
    parameter: ParameterValue,
    seed: u64,
    #[serde(skip_serializing_if = "Option::is_none")]
    controller: Option<&'static str>,
}

/// The preset of an AI trial's start, checked: a known preset, on a game the controller can
/// drive ([`drivable`]).
fn ai_controller(game: &GameDefinition, name: &str) -> Result<&'static str, ApiError> {
    let preset = Preset::from_name(name).ok_or_else(|| {
        ApiError::unprocessable(format!(
            "unknown controller {name:?}; the controllers are {}",
            Preset::NAMES.join(", ")
        ))
    })?;
    if !drivable(game) {
        return Err(ApiError::unprocessable(format!(
            "the automatic controller cannot play {}: it drives the S-maze games only",
            game.name
        )));
    }
    Ok(preset.name())
}

async fn start_trial(
    State(state): State<AppState>,
    participant: Participant,
    ApiJson(request): ApiJson<StartRequest>,
) -> Result<(StatusCode, Json<Started>), ApiError> {
    let game = games::find(&request.game)
        .ok_or_else(|| ApiError::unprocessable(format!("unknown game {:?}", request.game)))?;
    let variant = game
        .variant(request.variant.as_deref())
        .map_err(|e| ApiError::unprocessable(e.to_string()))?;
    let controller = match &request.controller {
        Some(name) => Some(ai_controller(game, name)?),
        None if request.parameter.is_some() || request.seed.is_some() => {
            return Err(ApiError::unprocessable(
                "parameter and seed are assigned by the server; only an AI trial (with \"controller\") may choose them",
            ));
        }
        None => None,
    };
    if let Some(seed) = request.seed.filter(|s| *s > MAX_SEED) {
        return Err(ApiError::unprocessable(format!("seed {seed} is above {MAX_SEED}")));
    }
    if let Some(parameter) = &request.parameter {
        game.check_parameter(parameter)
            .map_err(|e| ApiError::unprocessable(e.to_string()))?;
    }
    // A person's level is held until a trial at it is won or reaches the time limit
    // (trials/holds.rs): starting again, in any tab, gives a new trial at the same level.
    let participant_id = participant.id.hyphenated().to_string();
    let held = match controller {
        None => {
            holds::current(
                &state.store.pool,
                &participant_id,
                game.name,
                variant,
                time::OffsetDateTime::now_utc(),
            )
            .await?
        }
        Some(_) => None,
    };
    // A drawn seed is given out once (a unique index, whichever server draws it): the
    // rare draw of one already issued is drawn again.
    let mut attempts = 0;
    loop {
        attempts += 1;
        let started = assign(
            &state,
            game,
            variant,
            &request,
            controller,
            held.as_ref().map(|(_, p)| p),
        )
        .await?;
        let hold = match (&held, controller) {
            (Some((hold, _)), _) => Some(hold.clone()),
            (None, None) => Some(holds::Hold {
                id: started.trial_id.hyphenated().to_string(),
                since: crate::timestamp::now(),
            }),
            (None, Some(_)) => None,
        };
        let stored = assignments::Assignment {
            trial_id: started.trial_id.hyphenated().to_string(),
            participant_id: participant_id.clone(),
            game: started.game.to_owned(),
            variant: started.variant.to_owned(),
            parameter: started.parameter.clone(),
            seed: started.seed,
            controller: started.controller.map(str::to_owned),
            hold,
            definition_version: game.version.map(str::to_owned),
        };
        match assignments::insert(&state.store.pool, &stored).await {
            Ok(()) => return Ok((StatusCode::CREATED, Json(started))),
            Err(sqlx::Error::Database(e)) if e.is_unique_violation() && request.seed.is_none() && attempts < 4 => {
                tracing::warn!("drew seed {} again, already issued", started.seed);
            }
            Err(e) => return Err(e.into()),
        }
    }
}

/// The trial's seed and parameter: the OS generator's seed (players must not be able to
/// predict, and pick, their layouts; MAX_SEED + 1 is a power of two, so masking keeps the
/// draw uniform) unless an AI trial chose one, and the parameter: the one `held`, or drawn
/// from the seed.
async fn assign(
    state: &AppState,
    game: &'static GameDefinition,
    variant: &'static str,
    request: &StartRequest,
    controller: Option<&'static str>,
    held: Option<&ParameterValue>,
) -> Result<Started, ApiError> {
    let seed = match request.seed {
        Some(seed) => seed,
        None => getrandom::u64().map_err(ApiError::internal)? & MAX_SEED,
    };
    let mut rng = SimRng::new(seed, Stream::Parameter);
    let parameter = if let Some(parameter) = request.parameter.as_ref().or(held) {
        parameter.clone()
    } else if state.balanced.contains(&game.name) {
        // The analysable human trials played here at each level (the controller's trials,
        // those awaiting or failing verification and those left while running do not steer
        // the assignment).
        let table = state.results_cache.game(&state.store, game.name).await?;
        game.domain.draw_balanced(|level| table.live_trials_at(level), &mut rng)
    } else {
        game.domain.draw_uniform(&mut rng)
    };
    Ok(Started {
        trial_id: Uuid::new_v4(),
        game: game.name,
        variant,
        parameter,
        seed,
        controller,
    })
}

/// The definition trial `trial_id` was assigned under, when it is another version than the
/// registered one and accepts `record`.
async fn assigned_definition(
    state: &AppState,
    trial_id: &str,
    participant_id: &str,
    record: &TrialRecord,
) -> Option<&'static GameDefinition> {
    let assigned = assignments::find(&state.store.pool, trial_id, participant_id)
        .await
        .ok()??;
    let version = assigned.definition_version?;
    let current = swarm_core::games::find(&record.game).and_then(|g| g.version);
    if current == Some(version.as_str()) {
        return None;
    }
    let game = crate::experiments::definition_for(&state.store.pool, &record.game, Some(&version))
        .await
        .ok()?;
    record.validate_for(game).ok()
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SubmitRequest {
    trial_id: Uuid,
    record: TrialRecord,
    /// The browser's report of how smoothly it ran (crate::trials::diagnostics); optional.
    #[serde(default)]
    diagnostics: ClientDiagnostics,
}

#[derive(Serialize)]
struct Submitted {
    id: Uuid,
    /// `pending` for a new trial; a resubmission's status so far.
    status: String,
}

async fn submit_trial(
    State(state): State<AppState>,
    participant: Participant,
    headers: HeaderMap,
    ApiJson(request): ApiJson<SubmitRequest>,
) -> Result<(StatusCode, Json<Submitted>), ApiError> {
    let record = &request.record;
    request.diagnostics.validate().map_err(ApiError::unprocessable)?;
    let trial_id = request.trial_id.hyphenated().to_string();
    let participant_id = participant.id.hyphenated().to_string();
    let game = match record.validate() {
        Ok(game) => game,
        // The current definition refuses it; the version it was assigned under may not (its
        // file was edited since the start). Otherwise the record's own error, as before.
        Err(e) => assigned_definition(&state, &trial_id, &participant_id, record)
            .await
            .ok_or_else(|| ApiError::unprocessable(e.to_string()))?,
    };
    let variant = game
        .variant(record.variant.as_deref())
        .map_err(|e| ApiError::unprocessable(e.to_string()))?;

    let assigned = assignments::find(&state.store.pool, &trial_id, &participant_id)
        .await?
        // Someone else's trial gets the same answer as a made-up id: existence is not revealed.
        .ok_or_else(|| ApiError::not_found(format!("no trial {trial_id} was started by this participant")))?;
    if record.game != assigned.game {
        return Err(mismatch("game", &record.game, &assigned.game));
    }
    if variant != assigned.variant {
        return Err(mismatch("variant", variant, &assigned.variant));
    }
    if record.parameter != assigned.parameter {
        return Err(mismatch("parameter", &record.parameter, &assigned.parameter));
    }
    if record.seed != assigned.seed {
        return Err(mismatch("seed", record.seed, assigned.seed));
    }
    let origin = if assigned.controller.is_some() {
        Origin::Ai
    } else {
        Origin::Live
    };

    let user_agent = headers.get(USER_AGENT).map(|v| {
        String::from_utf8_lossy(v.as_bytes())
            .chars()
            .take(USER_AGENT_MAX_CHARS)
            .collect::<String>()
    });
    let row = NewTrial::of_record(
        trial_id.clone(),
        participant_id.clone(),
        record,
        (game.name, variant),
        (origin, assigned.controller),
        user_agent,
        request.diagnostics,
    );
    let written = state.trial_writer.insert(row).await?;
    if written == Written::AlreadyStored {
        // A client that did not hear the first answer (a dropped connection, a page closed)
        // sends the same record again; it gets the stored trial's receipt, so retrying is
        // always safe.
        return resubmission(&state, &trial_id, &participant_id, request.trial_id, record).await;
    }
    // Committed before the answer: an acknowledged trial is on disk. Its verification runs
    // off the request path; `GET /api/trials/{id}` shows the verdict.
    state.verifier.wake();
    Ok((
        StatusCode::CREATED,
        Json(Submitted {
            id: request.trial_id,
            status: Status::Pending.as_str().to_owned(),
        }),
    ))
}

/// The answer to a trial id submitted again: the stored receipt (200, with the verification
/// status so far) when the record is the one stored, 409 when it differs — a trial has one
/// record, and the first one stored stays.
async fn resubmission(
    state: &AppState,
    trial_id: &str,
    participant_id: &str,
    id: Uuid,
    record: &TrialRecord,
) -> Result<(StatusCode, Json<Submitted>), ApiError> {
    let stored = own::trial(&state.store.pool, trial_id, participant_id)
        .await?
        .ok_or_else(|| ApiError::internal(format!("trial {trial_id} is stored but not found")))?;
    let same = stored.record.outcome == record.outcome
        && stored.record.completion_ticks == record.completion_ticks
        && stored.record.input == record.input;
    if !same {
        return Err(ApiError::conflict(format!(
            "trial {trial_id} was already submitted with a different record"
        )));
    }
    Ok((
        StatusCode::OK,
        Json(Submitted {
            id,
            status: stored.status.as_str().to_owned(),
        }),
    ))
}

fn mismatch(field: &str, got: impl std::fmt::Display, assigned: impl std::fmt::Display) -> ApiError {
    ApiError::unprocessable(format!(
        "record.{field} is {got} but trial was assigned {field} {assigned}"
    ))
}

#[derive(Serialize)]
struct TrialView {
    id: String,
    participant_id: String,
    game: String,
    variant: String,
    parameter: Value,
    seed: u64,
    outcome: String,
    /// Why an abandoned trial ended (`time-limit`, `idle`, `left`), once stated or replayed.
    #[serde(skip_serializing_if = "Option::is_none")]
    end_reason: Option<&'static str>,
    completion_ticks: u32,
    completion_seconds: f64,
    /// Where the game's measure is not a time: the share saved, once the replay found it;
    /// absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    score: Option<f64>,
    input: Value,
    user_agent: Option<String>,
    source: String,
    /// The automatic controller's preset (source "ai"); absent for human trials, whose view
    /// is as it always was.
    #[serde(skip_serializing_if = "Option::is_none")]
    controller: Option<String>,
    /// `pending`, `verified` or `rejected` (replay verification).
    status: String,
    /// Why a rejected trial was rejected; absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    rejection_reason: Option<String>,
    created_at: String,
}

async fn get_trial(
    State(state): State<AppState>,
    participant: Participant,
    Path(id): Path<String>,
) -> Result<Json<TrialView>, ApiError> {
    let id = Uuid::try_parse(&id).map_err(|_| ApiError::bad_request(format!("trial id {id:?} is not a UUID")))?;
    let id = id.hyphenated().to_string();
    // A trial is shown to its own participant only: the view contains the participant id,
    // which is all it takes to act as that participant.
    let trial = own::trial(&state.store.pool, &id, &participant.id.hyphenated().to_string())
        .await?
        .ok_or_else(|| ApiError::not_found(format!("no trial {id} of this participant")))?;
    let record = &trial.record;
    Ok(Json(TrialView {
        id: trial.id.clone(),
        participant_id: trial.participant_id.clone(),
        game: record.game.clone(),
        variant: trial.variant().to_owned(),
        parameter: serde_json::to_value(&record.parameter).map_err(ApiError::internal)?,
        seed: record.seed,
        outcome: record.outcome.as_str().to_owned(),
        end_reason: record.end_reason.map(|r| r.as_str()),
        completion_ticks: record.completion_ticks,
        completion_seconds: ticks_to_seconds(record.completion_ticks),
        score: trial.score,
        input: serde_json::to_value(&record.input).map_err(ApiError::internal)?,
        user_agent: trial.user_agent.clone(),
        source: trial.origin.as_str().to_owned(),
        controller: trial.controller.clone(),
        status: trial.status.as_str().to_owned(),
        rejection_reason: trial.rejection_reason.clone(),
        created_at: trial.created_at.clone(),
    }))
}
