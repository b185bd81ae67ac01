//! `/trials/{id}/replay`: a trial's replay page, for whoever may watch it
//! (`crate::trials::replayable` says who), under the definition version it was played
//! under. The page is `crate::views::replay`'s.

use axum::extract::{Path, State};
use axum::routing::get;
use axum::Router;
use maud::Markup;
use swarm_core::trial_protocol::paths;

use crate::ai_worlds;
use crate::error::PageError;
use crate::participant::Participant;
use crate::state::AppState;
use crate::trials::error::TrialError;
use crate::trials::replayable::replayable;
use crate::views::replay::replay_page;

pub fn router() -> Router<AppState> {
    Router::new().route(paths::REPLAY_ROUTE, get(replay))
}

async fn replay(
    State(state): State<AppState>,
    participant: Participant,
    Path(id): Path<String>,
) -> Result<Markup, PageError> {
    let asker = participant.id.hyphenated().to_string();
    let trial = replayable(&state.store.pool, &asker, &id).await.map_err(|e| match e {
        TrialError::NotFound(why) | TrialError::Malformed(why) => PageError::Absent(format!(
            "{why}: a game's replay is public once the server has verified it, and until then only its player's."
        )),
        other => PageError::internal(format!("{other:?}")),
    })?;
    let record = &trial.view.record;
    let game = crate::experiments::definition_for(&state.store.pool, &record.game, trial.definition_version.as_deref())
        .await
        .map_err(PageError::internal)?;
    Ok(replay_page(game, &trial.view, trial.own, ai_worlds::drivable(game)))
}
