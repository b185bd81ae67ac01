//! Reading results back: the completed trials of a game for plots, and a participant's
//! counts for the stars.

use std::collections::HashMap;

use sqlx::AnyPool;
use swarm_core::game::ParameterValue;
use swarm_core::time::ticks_to_seconds;

/// One won trial, as a plot shows it.
#[derive(Clone, Debug, PartialEq)]
pub struct ResultPoint {
    pub trial_id: String,
    pub parameter: ParameterValue,
    pub seconds: f64,
    /// Played by the participant asking.
    pub mine: bool,
}

/// Every won trial people played of `game`, oldest first, `participant`'s marked (the
/// automatic controller's trials are not "everyone's results").
pub async fn won_results(pool: &AnyPool, game: &str, participant: &str) -> sqlx::Result<Vec<ResultPoint>> {
    let rows: Vec<(String, String, String, i64)> = sqlx::query_as(
        "SELECT id, participant_id, parameter, completion_ticks FROM trials \
         WHERE game = $1 AND outcome = 'won' AND source <> 'ai' ORDER BY created_at, id",
    )
    .bind(game)
    .fetch_all(pool)
    .await?;
    Ok(rows
        .into_iter()
        .filter_map(|(trial_id, who, parameter, ticks)| {
            Some(ResultPoint {
                trial_id,
                parameter: serde_json::from_str(&parameter).ok()?,
                seconds: ticks_to_seconds(u32::try_from(ticks).ok()?),
                mine: who == participant,
            })
        })
        .collect())
}

/// How many games of each kind `participant` has won (the original's stars counted
/// finished games, its only records); watching the AI win earns no stars.
pub async fn wins_per_game(pool: &AnyPool, participant: &str) -> sqlx::Result<HashMap<String, u64>> {
    let rows: Vec<(String, i64)> =
        sqlx::query_as("SELECT game, COUNT(*) FROM trials WHERE participant_id = $1 AND outcome = 'won' AND source <> 'ai' GROUP BY game",
        )
            .bind(participant)
            .fetch_all(pool)
            .await?;
    Ok(rows.into_iter().map(|(g, n)| (g, n.max(0) as u64)).collect())
}
