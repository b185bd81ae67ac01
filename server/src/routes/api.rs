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
use std::collections::HashMap;

use serde::{Deserialize, Serialize};
use serde_json::Value;
use sqlx::Row;
use swarm_core::controller::config::Preset;
use swarm_core::controller::layout::MazeLayout;
use swarm_core::game::{GameDefinition, ParameterValue};
use swarm_core::games;
use swarm_core::record::TrialRecord;
use swarm_core::rng::{SimRng, Stream, MAX_SEED};
use swarm_core::time::ticks_to_seconds;
use uuid::Uuid;

use crate::app::AppState;
use crate::error::{ApiError, ApiJson};
use crate::participant::Participant;
use crate::timestamp;
use crate::trial_writer::{NewTrial, Written};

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

#[derive(Serialize)]
struct Assignment {
    trial_id: Uuid,
    game: &'static str,
    variant: &'static str,
    parameter: ParameterValue,
    seed: u64,
    #[serde(skip_serializing_if = "Option::is_none")]
    controller: Option<&'static str>,
}

/// Whether the automatic controller can drive `game`: an S-maze with one object, as the
/// autopilot requires (`MazeLayout::for_scene`).
pub fn drivable(game: &GameDefinition) -> bool {
    game.scene(&game.domain.levels()[0], None, 1)
        .is_ok_and(|scene| scene.workpieces.len() == 1 && MazeLayout::for_scene(&scene).is_some())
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
) -> Result<(StatusCode, Json<Assignment>), ApiError> {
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
    // A drawn seed is given out once (a unique index, whichever server draws it): the
    // rare draw of one already issued is drawn again.
    let mut attempts = 0;
    loop {
        attempts += 1;
        let assignment = assign(&state, game, variant, &request, controller).await?;
        match store_assignment(&state, &participant, &assignment).await {
            Ok(()) => return Ok((StatusCode::CREATED, Json(assignment))),
            Err(sqlx::Error::Database(e)) if e.is_unique_violation() && request.seed.is_none() && attempts < 4 => {
                tracing::warn!("drew seed {} again, already issued", assignment.seed);
            }
            Err(e) => return Err(e.into()),
        }
    }
}

/// The trial's seed and parameter: the OS generator's seed (players must not be able to
/// predict, and pick, their layouts; MAX_SEED + 1 is a power of two, so masking keeps the
/// draw uniform) unless an AI trial chose one, and the parameter drawn from it.
async fn assign(
    state: &AppState,
    game: &'static GameDefinition,
    variant: &'static str,
    request: &StartRequest,
    controller: Option<&'static str>,
) -> Result<Assignment, ApiError> {
    let seed = match request.seed {
        Some(seed) => seed,
        None => getrandom::u64().map_err(ApiError::internal)? & MAX_SEED,
    };
    let mut rng = SimRng::new(seed, Stream::Parameter);
    let parameter = if let Some(parameter) = &request.parameter {
        parameter.clone()
    } else if state.balanced.contains(&game.name) {
        let played = played_per_level(state, game.name).await?;
        game.domain
            .draw_balanced(|level| played.get(level).copied().unwrap_or(0), &mut rng)
    } else {
        game.domain.draw_uniform(&mut rng)
    };
    Ok(Assignment {
        trial_id: Uuid::new_v4(),
        game: game.name,
        variant,
        parameter,
        seed,
        controller,
    })
}

/// Stores the assignment, tied to the participant's current recruitment (the recruiting
/// service's link they arrived with last, see crate::recruitment), so each trial is
/// attributable to the study and submission it was played for. The automatic controller's
/// trials (a controller set) belong to no study.
async fn store_assignment(state: &AppState, participant: &Participant, assignment: &Assignment) -> sqlx::Result<()> {
    sqlx::query(
        "INSERT INTO trial_assignments (trial_id, participant_id, game, variant, parameter, seed, controller, created_at, recruitment_id) \
         VALUES ($1, $2, $3, $4, $5, $6, $7, $8, \
         (SELECT id FROM recruitments WHERE participant_id = $2 AND $7 IS NULL ORDER BY last_seen_at DESC, id DESC LIMIT 1))",
    )
    .bind(assignment.trial_id.hyphenated().to_string())
    .bind(participant.id.hyphenated().to_string())
    .bind(assignment.game)
    .bind(assignment.variant)
    .bind(parameter_json(&assignment.parameter))
    .bind(seed_i64(assignment.seed))
    .bind(assignment.controller)
    .bind(timestamp::now())
    .execute(&state.store.pool)
    .await?;
    Ok(())
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SubmitRequest {
    trial_id: Uuid,
    record: TrialRecord,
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
    let game = record.validate().map_err(|e| ApiError::unprocessable(e.to_string()))?;
    let variant = game
        .variant(record.variant.as_deref())
        .map_err(|e| ApiError::unprocessable(e.to_string()))?;
    let trial_id = request.trial_id.hyphenated().to_string();

    let assigned = sqlx::query(
        "SELECT game, variant, parameter, seed, controller FROM trial_assignments WHERE trial_id = $1 AND participant_id = $2",
    )
    .bind(&trial_id)
    .bind(participant.id.hyphenated().to_string())
    .fetch_optional(&state.store.pool)
    .await?
    // Someone else's trial gets the same answer as a made-up id: existence is not revealed.
    .ok_or_else(|| ApiError::not_found(format!("no trial {trial_id} was started by this participant")))?;

    let assigned_game: String = assigned.try_get("game")?;
    let assigned_variant: String = assigned.try_get("variant")?;
    let assigned_parameter: ParameterValue =
        serde_json::from_str(&assigned.try_get::<String, _>("parameter")?).map_err(ApiError::internal)?;
    let assigned_seed = u64::try_from(assigned.try_get::<i64, _>("seed")?).map_err(ApiError::internal)?;
    let controller: Option<String> = assigned.try_get("controller")?;
    let source = if controller.is_some() { "ai" } else { "live" };
    if record.game != assigned_game {
        return Err(mismatch("game", &record.game, &assigned_game));
    }
    if variant != assigned_variant {
        return Err(mismatch("variant", variant, &assigned_variant));
    }
    if record.parameter != assigned_parameter {
        return Err(mismatch("parameter", &record.parameter, &assigned_parameter));
    }
    if record.seed != assigned_seed {
        return Err(mismatch("seed", record.seed, assigned_seed));
    }

    let user_agent = headers.get(USER_AGENT).map(|v| {
        String::from_utf8_lossy(v.as_bytes())
            .chars()
            .take(USER_AGENT_MAX_CHARS)
            .collect::<String>()
    });
    let input_log = serde_json::to_string(&record.input).map_err(ApiError::internal)?;

    let written = state
        .trial_writer
        .insert(NewTrial {
            id: trial_id.clone(),
            participant_id: participant.id.hyphenated().to_string(),
            game: game.name,
            variant,
            parameter: parameter_json(&record.parameter),
            seed: seed_i64(record.seed),
            outcome: record.outcome.as_str(),
            completion_ticks: i64::from(record.completion_ticks),
            input_log: input_log.clone(),
            user_agent,
            source,
            controller,
            created_at: timestamp::now(),
        })
        .await?;
    if written == Written::AlreadyStored {
        // A client that did not hear the first answer (a dropped connection, a page closed)
        // sends the same record again; it gets the stored trial's receipt, so retrying is
        // always safe.
        return resubmission(&state, &trial_id, request.trial_id, record, &input_log).await;
    }
    // Committed before the answer: an acknowledged trial is on disk. Its verification runs
    // off the request path; `GET /api/trials/{id}` shows the verdict.
    state.verifier.wake();
    Ok((
        StatusCode::CREATED,
        Json(Submitted {
            id: request.trial_id,
            status: "pending".to_owned(),
        }),
    ))
}

/// The answer to a trial id submitted again: the stored receipt (200, with the verification
/// status so far) when the record is the one stored, 409 when it differs — a trial has one
/// record, and the first one stored stays.
async fn resubmission(
    state: &AppState,
    trial_id: &str,
    id: Uuid,
    record: &TrialRecord,
    input_log: &str,
) -> Result<(StatusCode, Json<Submitted>), ApiError> {
    let (outcome, completion_ticks, stored_log, status): (String, i64, String, String) =
        sqlx::query_as("SELECT outcome, completion_ticks, input_log, status FROM trials WHERE id = $1")
            .bind(trial_id)
            .fetch_one(&state.store.pool)
            .await?;
    let same = outcome == record.outcome.as_str()
        && completion_ticks == i64::from(record.completion_ticks)
        && stored_log == input_log;
    if !same {
        return Err(ApiError::conflict(format!(
            "trial {trial_id} was already submitted with a different record"
        )));
    }
    Ok((StatusCode::OK, Json(Submitted { id, status })))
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
    completion_ticks: u32,
    completion_seconds: f64,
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
    let row = sqlx::query(
        "SELECT id, participant_id, game, variant, parameter, seed, outcome, completion_ticks, input_log, \
         user_agent, source, controller, status, rejection_reason, created_at FROM trials \
         WHERE id = $1 AND participant_id = $2",
    )
    .bind(&id)
    .bind(participant.id.hyphenated().to_string())
    .fetch_optional(&state.store.pool)
    .await?
    .ok_or_else(|| ApiError::not_found(format!("no trial {id} of this participant")))?;

    let completion_ticks = u32::try_from(row.try_get::<i64, _>("completion_ticks")?).map_err(ApiError::internal)?;
    let json = |column: &str| -> Result<Value, ApiError> {
        serde_json::from_str(&row.try_get::<String, _>(column)?).map_err(ApiError::internal)
    };
    Ok(Json(TrialView {
        id: row.try_get("id")?,
        participant_id: row.try_get("participant_id")?,
        game: row.try_get("game")?,
        variant: row.try_get("variant")?,
        parameter: json("parameter")?,
        seed: u64::try_from(row.try_get::<i64, _>("seed")?).map_err(ApiError::internal)?,
        outcome: row.try_get("outcome")?,
        completion_ticks,
        completion_seconds: ticks_to_seconds(completion_ticks),
        input: json("input_log")?,
        user_agent: row.try_get("user_agent")?,
        source: row.try_get("source")?,
        controller: row.try_get("controller")?,
        status: row.try_get("status")?,
        rejection_reason: row.try_get("rejection_reason")?,
        created_at: row.try_get("created_at")?,
    }))
}

/// How many trials of `game` were played (submitted, won or abandoned) by people at each
/// level: the controller's trials do not steer the human assignment.
async fn played_per_level(state: &AppState, game: &str) -> Result<HashMap<ParameterValue, u64>, ApiError> {
    let rows: Vec<(String, i64)> =
        sqlx::query_as("SELECT parameter, COUNT(*) FROM trials WHERE game = $1 AND source <> 'ai' GROUP BY parameter")
            .bind(game)
            .fetch_all(&state.store.pool)
            .await?;
    Ok(rows
        .into_iter()
        .filter_map(|(parameter, n)| Some((serde_json::from_str(&parameter).ok()?, n as u64)))
        .collect())
}

fn parameter_json(value: &ParameterValue) -> String {
    serde_json::to_string(value).expect("a parameter value always serializes")
}

/// Seeds are at most MAX_SEED (2^53 - 1), so they fit SQLite's signed 64-bit integers.
fn seed_i64(seed: u64) -> i64 {
    i64::try_from(seed).expect("seeds are at most MAX_SEED")
}
