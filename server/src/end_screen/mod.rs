//! The end screen after a saved trial (`/trials/{id}/end`, an HTML fragment the client puts
//! under the field): the player's time, where it stands among everyone's, a plot of
//! everyone's and the player's own, the stars, and for a participant sent by a recruiting
//! service the study's progress or its completion code.
//!
//! Everyone's trials are the analysable ones (verified here, and the original site's
//! players' of 2013) of the trial's variant within the results page's default cutoff, read
//! from the same in-memory tables as the results pages, so an end screen costs the same over
//! a thousand trials or a million; the player's own are theirs whatever their status, each
//! marked. A trial awaiting its verdict says so (`data-status="pending"`; the client asks
//! for its status until the verdict is in, then for this again), and a rejected one says
//! why; neither is in anyone else's view.
//!
//! This module gathers what the end screen shows; `crate::views::end_screen` renders it.

mod plot;
pub mod ranking;

use maud::Markup;
use swarm_core::game::GameDefinition;
use swarm_core::games;

use crate::analysis::filters::ResultsFilter;
use crate::error::PageError;
use crate::recruitment::completion::Progress;
use crate::recruitment::referral::Service;
use crate::state::AppState;
use crate::trials::analysable::{cutoff_key, result_key};
use crate::trials::kinds::Status;
use crate::trials::{analysable, assignments, own};
use crate::views::end_screen::{end_screen, EndScreen};

pub use plot::OwnMark;
use ranking::rank;

/// The player's own wins marked on the plot, at most (newest first).
const OWN_MARKED: i64 = 200;

/// The fragment of trial `trial_id`, if `participant` sent it.
pub async fn fragment(state: &AppState, trial_id: &str, participant: &str) -> Result<Option<Markup>, PageError> {
    let pool = &state.store.pool;
    let Some(trial) = own::trial(pool, trial_id, participant).await? else {
        return Ok(None);
    };
    let game = games::find(&trial.record.game).ok_or(PageError::NotFound)?;
    let measure = game.measure;
    let cutoff = cutoff_key(measure, &ResultsFilter::default());
    let own_results =
        own::results_of_variant(pool, game.name, measure, trial.variant(), participant, OWN_MARKED).await?;
    let wins = own::wins_per_game(pool, participant)
        .await?
        .get(game.name)
        .copied()
        .unwrap_or_default();
    let completion = completion(state, trial_id).await?;
    // The table last: it is locked while held, and it must be read after the trials whose
    // place in it (`holds`) decides what counts as everyone's.
    let table = state.results_cache.game(&state.store, game.name).await?;
    let levels = table.variant(trial.variant());
    let marks: Vec<OwnMark> = own_results
        .iter()
        .filter(|w| w.status != Status::Rejected)
        .filter_map(|w| {
            Some(OwnMark {
                id: w.id.clone(),
                parameter: serde_json::from_str(&w.parameter).ok()?,
                parameter_json: w.parameter.clone(),
                result: w.result,
                status: w.status,
                held: table.holds(w.verified_seq),
            })
        })
        .collect();
    let mine = result_key(
        measure,
        trial.record.outcome,
        i64::from(trial.record.completion_ticks),
        trial.score,
    );
    let ranking = mine.filter(|_| trial.status != Status::Rejected).map(|mine| {
        let parameter = crate::trials::rows::parameter_json(&trial.record.parameter);
        rank(
            levels,
            measure,
            &parameter,
            mine,
            cutoff,
            table.holds(trial.verified_seq),
        )
    });
    let plot = plot::results(game, levels, cutoff, &marks, Some(&trial.id));
    drop(table);
    Ok(Some(end_screen(&EndScreen {
        game,
        trial: &trial,
        completion,
        ranking,
        plot,
        cutoff_seconds: measure.is_time().then_some(cutoff / 60),
        wins,
        next: next_game(game),
    })))
}

/// The game after `game` in the landing page's order, wrapping around ("Next experiment").
pub fn next_game(game: &GameDefinition) -> &'static GameDefinition {
    let all = games::all();
    let i = all.iter().position(|g| g.name == game.name).unwrap_or(0);
    all[(i + 1) % all.len()]
}

/// The end of a crowdsourced study on this trial's end screen: the completion code and the
/// way back to the recruiter, or how many trials are left. Only for a trial started under a
/// recruiting service's link, and only when the server has a completion configured. Counts
/// the verified trials: one awaiting its verdict counts once verified.
async fn completion<'s>(state: &'s AppState, trial_id: &str) -> Result<Option<(Service, Progress<'s>)>, PageError> {
    let Some(completion) = &state.completion else {
        return Ok(None);
    };
    let Some((recruitment_id, service)) = assignments::recruitment(&state.store.pool, trial_id).await? else {
        return Ok(None);
    };
    let Some(service) = Service::from_name(&service) else {
        return Ok(None);
    };
    let (played, checking) = analysable::played_under_recruitment(&state.store.pool, &recruitment_id).await?;
    Ok(Some((service, completion.progress(played, checking))))
}
