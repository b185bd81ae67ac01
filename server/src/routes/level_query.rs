//! A level named in a query string (`?parameter=…&seed=…`), read the same way by the
//! sandbox (`/sandbox/GAME`) and the start scene's still picture (`/preview/GAME`): the
//! words a bad value gets are the same on both.

use swarm_core::game::{GameDefinition, ParameterDomain, ParameterValue};
use swarm_core::rng::MAX_SEED;

/// A query's parameter text as a value of the game's domain.
pub fn parameter(game: &GameDefinition, text: &str) -> Result<ParameterValue, String> {
    let value = match game.domain {
        ParameterDomain::Integer { .. } => text
            .trim()
            .parse::<u32>()
            .map(ParameterValue::Integer)
            .map_err(|_| format!("{text:?} is not a whole number"))?,
        ParameterDomain::Choice(_) => ParameterValue::Choice(text.to_owned()),
    };
    game.check_parameter(&value).map_err(|e| e.to_string())?;
    Ok(value)
}

/// A query's seed text: a whole number up to [`MAX_SEED`].
pub fn seed(text: &str) -> Result<u64, String> {
    text.trim()
        .parse::<u64>()
        .ok()
        .filter(|s| *s <= MAX_SEED)
        .ok_or_else(|| format!("the seed must be a whole number up to {MAX_SEED}"))
}
