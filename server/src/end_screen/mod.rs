//! The end screen after a saved trial (`/trials/{id}/end`, an HTML fragment the client puts
//! under the field): the player's time, where it stands among everyone's, a plot of
//! everyone's and the player's own, the stars, and for a participant sent by a recruiting
//! service the study's progress or its completion code.
//!
//! Everyone's trials are the analysable ones (verified here, and the original site's
//! players' of 2013) of the trial's variant within the results page's default cutoff and
//! as it counts them (each participant's first trial per level), read
//! from the same in-memory tables as the results pages, so an end screen costs the same over
//! a thousand trials or a million; the player's own are theirs whatever their status, each
//! marked. A trial awaiting its verdict says so (`data-status="pending"`; the client asks
//! for its status until the verdict is in, then for this again), and a rejected one says
//! why; neither is in anyone else's view.
//!
//! This module gathers what the end screen shows ([`EndScreen`]); `crate::views::end_screen`
//! renders it.

mod plot;
pub mod ranking;

use maud::Markup;
use swarm_core::game::GameDefinition;
use swarm_core::games;

use crate::error::PageError;
use crate::recruitment::completion::Progress;
use crate::recruitment::referral::Service;
use crate::state::AppState;
use crate::trials::analysable::{cutoff_key, result_key};
use crate::trials::filters::ResultsFilter;
use crate::trials::kinds::{Origin, Status};
use crate::trials::own::Wins;
use crate::trials::rows::StoredTrial;
use crate::trials::{analysable, assignments, own};

pub use plot::OwnMark;
use ranking::{rank, Ranking};

/// The player's own wins marked on the plot, at most (newest first).
const OWN_MARKED: i64 = 200;

/// What the end screen of one trial shows.
pub struct EndScreen<'s> {
    pub game: &'static GameDefinition,
    pub trial: StoredTrial,
    /// The study's end, for a participant sent by a recruiting service.
    pub completion: Option<(Service, Progress<'s>)>,
    /// Where its time stands, for a counted win.
    pub ranking: Option<Ranking>,
    /// Everyone's times and the player's ([`plot`]).
    pub plot: Markup,
    /// The cutoff of the trials in the plot and the ranking (a time measure's).
    pub cutoff_seconds: Option<i64>,
    /// Whether the plot holds the original site's players' trials (the legend names them
    /// only then: most experiments have none).
    pub original_players: bool,
    /// The player's wins of the game.
    pub wins: Wins,
    /// The game after this one ("Next experiment").
    pub next: &'static GameDefinition,
}

/// The end screen of trial `trial_id`, if `participant` sent it.
pub async fn of_trial<'s>(
    state: &'s AppState,
    trial_id: &str,
    participant: &str,
) -> Result<Option<EndScreen<'s>>, PageError> {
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
    // The table's trials are each participant's first per level (the results pages'
    // default): which of the player's are among them.
    let counted = ResultsFilter::default().counted;
    let levels = table.variant_of(counted, trial.variant());
    let firsts = analysable::firsts_of_participant(pool, participant, game.name, table.verified_upto()).await?;
    let held = |id: &str, verified_seq: Option<i64>| table.holds(verified_seq) && firsts.contains(id);
    let marks: Vec<OwnMark> = own_results
        .iter()
        .filter(|w| w.status != Status::Rejected)
        .map(|w| OwnMark {
            id: w.id.clone(),
            parameter: w.parameter.clone(),
            result: w.result,
            status: w.status,
            held: held(&w.id, w.verified_seq),
        })
        .collect();
    let mine = result_key(
        measure,
        trial.record.outcome,
        i64::from(trial.record.completion_ticks),
        trial.score,
    );
    let ranking = mine.filter(|_| trial.status != Status::Rejected).map(|mine| {
        rank(
            levels,
            measure,
            &trial.record.parameter,
            mine,
            cutoff,
            held(&trial.id, trial.verified_seq),
        )
    });
    let plot = plot::results(game, levels, cutoff, &marks, Some(&trial.id));
    let original_players = levels.is_some_and(|l| l.values().any(|c| c.of(Origin::Imported).trials > 0));
    drop(table);
    Ok(Some(EndScreen {
        game,
        trial,
        completion,
        ranking,
        plot,
        cutoff_seconds: measure.is_time().then_some(cutoff / 60),
        original_players,
        wins,
        next: next_game(game),
    }))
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
    let Some((recruitment_id, service, recruited_as)) = assignments::recruitment(&state.store.pool, trial_id).await?
    else {
        return Ok(None);
    };
    let Some(service) = Service::from_name(&service) else {
        return Ok(None);
    };
    let trials = analysable::recruited_trials(&state.store.pool, Some(&recruitment_id)).await?;
    let (played, checking) = completion.tally(&trials);
    Ok(Some((service, completion.progress(played, checking, &recruited_as))))
}
