//! Handing out a trial (`POST /api/trials/start`). The server picks every trial's parameter
//! and seed and accepts a record only for a trial it handed out to the same participant
//! ([`super::submit`]), so the stored data have the server's parameter distribution, not
//! whatever clients send.
//!
//! Trials of the automatic controller (`/watch`) start with a `controller` (a preset name)
//! and may choose their parameter and seed: there is no random assignment to protect, and
//! the viewer's world is the point. They are stored with their preset (source `ai`), and
//! the results leave them out unless asked. A person's start cannot name a parameter or
//! seed.

use std::future::Future;

use swarm_core::controller::config::Preset;
use swarm_core::game::{GameDefinition, ParameterValue};
use swarm_core::games;
use swarm_core::rng::{SimRng, Stream, MAX_SEED};
use swarm_core::trial_protocol::{StartRequest, Started};
use uuid::Uuid;

use super::assignments::{self, Assignment};
use super::error::TrialError;
use super::holds::{self, Hold};
use crate::ai_worlds::{check_world, drivable};
use crate::db::Store;

/// How often people played each level of a game, which the balanced assignment evens out
/// (`--balanced`): the results' in-memory tables know (`crate::analysis::cache`), and are
/// built on the trials, so they come in from outside.
pub trait PlayedLevels: Sync {
    /// A level of `game` drawn with `rng`, weighted toward the levels people played least.
    fn draw_balanced(
        &self,
        store: &Store,
        game: &'static GameDefinition,
        rng: &mut SimRng,
    ) -> impl Future<Output = sqlx::Result<ParameterValue>> + Send;
}

/// How a person's level is drawn when they hold none: for the games in `balanced`, toward
/// the levels played least (`played`); uniformly for the others.
pub struct Draw<'a, P> {
    pub balanced: &'a [&'static str],
    pub played: &'a P,
}

/// Hands `participant` a trial as `request` asks: a person's at the level they hold, or a
/// drawn one; an AI trial at the world it names, or a drawn one.
pub async fn start(
    store: &Store,
    draw: Draw<'_, impl PlayedLevels>,
    participant: &str,
    request: StartRequest,
) -> Result<Started, TrialError> {
    let game =
        games::find(&request.game).ok_or_else(|| TrialError::refused(format!("unknown game {:?}", request.game)))?;
    let variant = game.variant(request.variant.as_deref()).map_err(TrialError::refused)?;
    let controller = match &request.controller {
        Some(name) => Some(ai_controller(game, name)?),
        None if request.parameter.is_some() || request.seed.is_some() => {
            return Err(TrialError::refused(
                "parameter and seed are assigned by the server; only an AI trial (with \"controller\") may choose them",
            ));
        }
        None => None,
    };
    if let Some(seed) = request.seed.filter(|s| *s > MAX_SEED) {
        return Err(TrialError::refused(format!("seed {seed} is above {MAX_SEED}")));
    }
    if let Some(parameter) = &request.parameter {
        game.check_parameter(parameter).map_err(TrialError::refused)?;
        check_world(game, parameter).map_err(TrialError::refused)?;
    }
    // A person's level is held until a trial at it is won or reaches the time limit
    // (super::holds): starting again, in any tab, gives a new trial at the same level.
    let held = match controller {
        None => {
            holds::current(
                &store.pool,
                participant,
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
        let seed = match request.seed {
            Some(seed) => seed,
            None => drawn_seed()?,
        };
        let parameter = match request.parameter.as_ref().or(held.as_ref().map(|(_, p)| p)) {
            Some(parameter) => parameter.clone(),
            None => draw_parameter(store, &draw, game, seed).await?,
        };
        let trial_id = Uuid::new_v4().hyphenated().to_string();
        let hold = match (&held, controller) {
            (Some((hold, _)), _) => Some(hold.clone()),
            (None, None) => Some(Hold {
                id: trial_id.clone(),
                since: crate::timestamp::now(),
            }),
            (None, Some(_)) => None,
        };
        let assignment = Assignment {
            trial_id,
            participant_id: participant.to_owned(),
            game: game.name.to_owned(),
            variant: variant.to_owned(),
            parameter,
            seed,
            controller: controller.map(str::to_owned),
            hold,
            definition_version: game.version.map(str::to_owned),
            started_at: crate::timestamp::now(),
        };
        match assignments::insert(&store.pool, &assignment).await {
            Ok(()) => return Ok(started(assignment)),
            Err(sqlx::Error::Database(e)) if e.is_unique_violation() && request.seed.is_none() && attempts < 4 => {
                tracing::warn!("drew seed {} again, already issued", assignment.seed);
            }
            Err(e) => return Err(e.into()),
        }
    }
}

/// The preset of an AI trial's start, checked: a known preset, on a game the controller can
/// drive ([`drivable`]).
fn ai_controller(game: &GameDefinition, name: &str) -> Result<&'static str, TrialError> {
    let preset = Preset::from_name(name).ok_or_else(|| {
        TrialError::refused(format!(
            "unknown controller {name:?}; the controllers are {}",
            Preset::NAMES.join(", ")
        ))
    })?;
    if !drivable(game) {
        return Err(TrialError::refused(format!(
            "the automatic controller cannot play {}: it drives the S-maze games only",
            game.name
        )));
    }
    Ok(preset.name())
}

/// A seed from the OS generator: players must not be able to predict, and pick, their
/// layouts. MAX_SEED + 1 is a power of two, so masking keeps the draw uniform.
fn drawn_seed() -> Result<u64, TrialError> {
    #[cfg(debug_assertions)]
    if let Some(seed) = test_seed() {
        return Ok(seed);
    }
    Ok(getrandom::u64().map_err(|e| TrialError::Internal(e.to_string()))? & MAX_SEED)
}

/// Debug builds only (the ones `cargo test` runs): with `SWARMCONTROL_TEST_SEEDS_FROM=S` the
/// drawn seeds are S, S + 1, S + 2 … in the order the starts come, so the browser suite, one
/// start at a time, draws the same levels and layouts on every run and its time is not
/// chance (docs/testing.md). A release build, the one `scripts/serve` and a deployment
/// run, has no such switch.
#[cfg(debug_assertions)]
fn test_seed() -> Option<u64> {
    use std::sync::atomic::{AtomicU64, Ordering};
    use std::sync::OnceLock;
    static NEXT: OnceLock<Option<AtomicU64>> = OnceLock::new();
    let next = NEXT.get_or_init(|| {
        let from = std::env::var("SWARMCONTROL_TEST_SEEDS_FROM").ok()?;
        let from = from.parse::<u64>().expect("SWARMCONTROL_TEST_SEEDS_FROM is a seed");
        Some(AtomicU64::new(from))
    });
    next.as_ref().map(|n| n.fetch_add(1, Ordering::Relaxed) & MAX_SEED)
}

/// A level drawn from the trial's seed: balanced or uniform, as `draw` says for `game`.
async fn draw_parameter(
    store: &Store,
    draw: &Draw<'_, impl PlayedLevels>,
    game: &'static GameDefinition,
    seed: u64,
) -> Result<ParameterValue, TrialError> {
    let mut rng = SimRng::new(seed, Stream::Parameter);
    if draw.balanced.contains(&game.name) {
        Ok(draw.played.draw_balanced(store, game, &mut rng).await?)
    } else {
        Ok(game.domain.draw_uniform(&mut rng))
    }
}

/// The answer to a start: the trial handed out, as stored.
fn started(a: Assignment) -> Started {
    Started {
        trial_id: a.trial_id,
        game: a.game,
        variant: Some(a.variant),
        parameter: a.parameter,
        seed: a.seed,
        controller: a.controller,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trials::testing::{self, refusal, Always, UNIFORM};

    #[tokio::test]
    async fn a_start_hands_out_a_trial_and_holds_its_level() {
        let t = testing::bench().await;
        let started = t.start("varying-number").await;
        let game = games::find("varying-number").unwrap();
        assert_eq!(started.variant.as_deref(), Some(game.default_variant()));
        assert!(game.domain.contains(&started.parameter) && started.seed <= MAX_SEED);
        assert_eq!(started.controller, None);
        let stored = assignments::find(&t.store.pool, &started.trial_id, &t.me)
            .await
            .unwrap()
            .unwrap();
        assert_eq!((&stored.parameter, stored.seed), (&started.parameter, started.seed));
        assert_eq!(
            stored.hold.map(|h| h.id),
            Some(started.trial_id.clone()),
            "the level's first trial"
        );
        // Starting again gives a new trial at the same level.
        let again = t.start("varying-number").await;
        assert_ne!((&again.trial_id, again.seed), (&started.trial_id, started.seed));
        assert_eq!(again.parameter, started.parameter);
    }

    #[tokio::test]
    async fn a_balanced_game_draws_from_the_played_levels() {
        let t = testing::bench().await;
        let draw = Draw {
            balanced: &["varying-number"],
            played: &Always(ParameterValue::Integer(137)),
        };
        let started = start(&t.store, draw, &t.me, StartRequest::person("varying-number"))
            .await
            .unwrap();
        assert_eq!(started.parameter, ParameterValue::Integer(137));
    }

    #[tokio::test]
    async fn a_person_may_not_choose_the_world_and_an_ai_trial_may() {
        let t = testing::bench().await;
        let seeded = StartRequest {
            seed: Some(3),
            ..StartRequest::person("varying-number")
        };
        assert_eq!(
            refusal(start(&t.store, UNIFORM, &t.me, seeded).await),
            "parameter and seed are assigned by the server; only an AI trial (with \"controller\") may choose them"
        );
        assert_eq!(
            refusal(start(&t.store, UNIFORM, &t.me, StartRequest::person("chess")).await),
            "unknown game \"chess\""
        );
        let ai = StartRequest {
            controller: Some(Preset::NAMES[0].to_owned()),
            parameter: Some(ParameterValue::Integer(5)),
            seed: Some(3),
            ..StartRequest::person("journal-maze")
        };
        let started = start(&t.store, UNIFORM, &t.me, ai.clone()).await.unwrap();
        assert_eq!((&started.parameter, started.seed), (&ParameterValue::Integer(5), 3));
        assert_eq!(started.controller.as_deref(), Some(Preset::NAMES[0]));
        let unknown = StartRequest {
            controller: Some("hal".into()),
            ..ai
        };
        assert!(refusal(start(&t.store, UNIFORM, &t.me, unknown).await).starts_with("unknown controller \"hal\""));
    }
}
