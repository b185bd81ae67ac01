//! The research side: `/results` (every experiment), `/results/<game>` (its statistics and
//! plots, without JavaScript), `/api/results/<game>` (the same numbers as JSON), downloads of
//! every trial (`/results/<game>/trials.csv`, `.jsonl`; `/results/trials.csv` for all games),
//! the Psych-DS dataset (`/results/<game>/dataset.zip`)
//! and the data dictionary (`/results/columns`). The pages are `crate::views::results`'s.

use axum::extract::rejection::QueryRejection;
use axum::extract::{Path, Query, State};
use axum::http::HeaderMap;
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::{Json, Router};
use maud::Markup;
use swarm_core::game::{GameDefinition, ParameterValue};
use swarm_core::games;

use crate::ai_worlds::drivable;
use crate::analysis::dataset;
use crate::analysis::download::{self, Format, COLUMNS};
use crate::analysis::levels::Levels;
use crate::analysis::report::{self, ResultsReport};
use crate::analysis::{attrition, cache, exemplars};
use crate::error::{ApiError, PageError};
use crate::participant::Participant;
use crate::researcher;
use crate::state::AppState;
use crate::trials;
use crate::trials::analysable::{self, Counts};
use crate::trials::attrition::{Fate, FateCount};
use crate::trials::filters::{ResultsFilter, SourceFilter};
use crate::trials::kinds::{Origin, Status};
use crate::trials::own::{self, OwnResult};
use crate::views;
use crate::views::results::IndexRow;

/// Own trials marked on a plot, at most.
const OWN_MARKED: i64 = 200;

pub fn router() -> Router<AppState> {
    Router::new()
        .route("/results", get(index))
        .route("/results/columns", get(columns))
        .route("/results/{name}", get(results_page))
        .route("/results/{name}/{file}", get(game_download))
}

/// Mounted under `/api` with the rest of the API (JSON errors, the API's fallbacks).
pub fn api_router() -> Router<AppState> {
    Router::new().route("/results/{name}", get(results_json))
}

type Pairs = Result<Query<Vec<(String, String)>>, QueryRejection>;

fn pairs(query: Pairs) -> Result<Vec<(String, String)>, String> {
    query
        .map(|Query(p)| p)
        .map_err(|e| format!("the query string cannot be read: {e}"))
}

/// Computes the report of `game` for `filter`, asked by `participant`: from the in-memory
/// counts when the filter keeps every day and every participant, otherwise from a table of
/// the filter's trials read by SQL for this request; counted alike.
async fn report_for(
    state: &AppState,
    game: &'static GameDefinition,
    filter: &ResultsFilter,
    participant: &str,
) -> sqlx::Result<ResultsReport> {
    let mut report = counted_report(state, game, filter, participant).await?;
    let medians: Vec<Option<f64>> = report.levels.iter().map(|l| l.median).collect();
    if let Some(beside) = state
        .references
        .beside(game, &Levels::of(game, filter.bins.as_deref()), &medians)
    {
        report.set_reference(beside);
    }
    Ok(report)
}

/// [`report_for`]'s numbers of the trials counted, before the planner's reference.
async fn counted_report(
    state: &AppState,
    game: &'static GameDefinition,
    filter: &ResultsFilter,
    participant: &str,
) -> sqlx::Result<ResultsReport> {
    let pool = &state.store.pool;
    let (pending, rejected) = analysable::unverified(pool, game.name, filter, participant).await?;
    let levels = Levels::of(game, filter.bins.as_deref());
    // Only people's trials played here have starts: none for imported ones or the
    // controller's (which it registers once they have ended).
    let with_starts = matches!(filter.origin, SourceFilter::All | SourceFilter::Live);
    let now = time::OffsetDateTime::now_utc();
    if filter.from.is_none() && filter.to.is_none() && !filter.mine {
        // Read before the table is locked: the starts not (yet) verified, which are few.
        let unfinished = if with_starts {
            let mut starts = trials::attrition::unfinished(pool, game.name, now).await?;
            starts.extend(trials::withdrawn::starts(pool, game.name, filter).await?);
            Some(starts)
        } else {
            None
        };
        let mut table = state.results_cache.game(&state.store, game.name).await?;
        let memo = exemplars::memo_key(game.measure, filter);
        let found = match table.exemplars.get(&memo) {
            Some(found) => found.clone(),
            None => {
                let found =
                    exemplars::find(pool, game.name, game.measure, filter, participant, &table, &levels).await?;
                if table.exemplars.len() >= cache::EXEMPLAR_MEMOS {
                    table.exemplars.clear();
                }
                table.exemplars.insert(memo, found.clone());
                found
            }
        };
        let attrition = unfinished.map(|u| attrition::build(&levels, table.live_fates().chain(fate_counts(&u))));
        let (counts, won) = cache::select(&table, game.measure, filter);
        let counts = Counts {
            pending,
            rejected,
            ..counts
        };
        return Ok(with_exemplars(
            report::build(game, filter, counts, won, attrition),
            found,
        ));
    }
    let attrition = if with_starts {
        let mut starts = trials::attrition::of_starts(pool, game.name, filter, participant, now).await?;
        starts.extend(trials::withdrawn::starts(pool, game.name, filter).await?);
        Some(attrition::build(&levels, fate_counts(&starts)))
    } else {
        None
    };
    // The filter's own table, counted as the in-memory ones are.
    let tallies = analysable::filtered_tallies(pool, game.name, game.measure, filter, participant).await?;
    let table = cache::GameCounts::of_tallies(tallies, filter.counted);
    let found = exemplars::find(pool, game.name, game.measure, filter, participant, &table, &levels).await?;
    let (counts, won) = cache::select(&table, game.measure, filter);
    let counts = Counts {
        pending,
        rejected,
        ..counts
    };
    Ok(with_exemplars(
        report::build(game, filter, counts, won, attrition),
        found,
    ))
}

/// The report with each group's exemplar replays (in the groups' order).
fn with_exemplars(mut report: ResultsReport, found: Vec<Vec<exemplars::Exemplar>>) -> ResultsReport {
    for (level, found) in report.levels.iter_mut().zip(found) {
        level.exemplars = found;
    }
    report
}

/// Starts counted by fate, as (value, fate, how many).
fn fate_counts(fates: &[FateCount]) -> impl Iterator<Item = (&ParameterValue, Fate, u64)> {
    fates.iter().map(|c| (&c.parameter, c.fate, c.n))
}

async fn results_json(
    State(state): State<AppState>,
    participant: Participant,
    Path(name): Path<String>,
    query: Pairs,
) -> Result<Json<ResultsReport>, ApiError> {
    let game = games::find(&name).ok_or_else(|| ApiError::not_found(format!("there is no game {name:?}")))?;
    let filter = ResultsFilter::parse(&pairs(query).map_err(ApiError::bad_request)?, Some(game))
        .map_err(ApiError::bad_request)?;
    let id = participant.id.hyphenated().to_string();
    Ok(Json(report_for(&state, game, &filter, &id).await?))
}

/// `/results/<game>`; `/results/trials.csv` and `.jsonl` are the downloads of all games.
async fn results_page(
    State(state): State<AppState>,
    participant: Participant,
    headers: HeaderMap,
    Path(name): Path<String>,
    query: Pairs,
) -> Result<Response, PageError> {
    let id = participant.id.hyphenated().to_string();
    let pairs = pairs(query).map_err(PageError::BadRequest)?;
    if let Some(format) = name.strip_prefix("trials.").and_then(Format::from_extension) {
        let filter = ResultsFilter::parse(&pairs, None).map_err(PageError::BadRequest)?;
        let recruiting_ids = researcher::may_see_recruiting_ids(state.researcher_key.as_deref(), &headers)?;
        return Ok(download::response(
            state.store.pool.clone(),
            &state.downloads,
            None,
            &filter,
            &id,
            format,
            recruiting_ids,
        ));
    }
    let game = games::find(&name).ok_or(PageError::NotFound)?;
    let filter = ResultsFilter::parse(&pairs, Some(game)).map_err(PageError::BadRequest)?;
    let report = report_for(&state, game, &filter, &id).await?;
    // The player's own wins are marked, those awaiting their verdict too (the statistics
    // count them once verified); rejected ones are in no results view.
    let own: Vec<OwnResult> = own::results(&state.store.pool, game.name, game.measure, &filter, &id, OWN_MARKED)
        .await?
        .into_iter()
        .filter(|w| w.status != Status::Rejected)
        .collect();
    Ok(views::results::game_page(game, &filter, &report, &own, drivable(game)).into_response())
}

/// Downloads of one game: `/results/<game>/trials.csv` and `.jsonl`.
async fn game_download(
    State(state): State<AppState>,
    participant: Participant,
    headers: HeaderMap,
    Path((name, file)): Path<(String, String)>,
    query: Pairs,
) -> Result<Response, PageError> {
    let game = games::find(&name).ok_or(PageError::NotFound)?;
    if file == "dataset.zip" {
        return dataset_download(state, participant, headers, game, query);
    }
    let format = file
        .strip_prefix("trials.")
        .and_then(Format::from_extension)
        .ok_or(PageError::NotFound)?;
    let filter = ResultsFilter::parse(&pairs(query).map_err(PageError::BadRequest)?, Some(game))
        .map_err(PageError::BadRequest)?;
    let recruiting_ids = researcher::may_see_recruiting_ids(state.researcher_key.as_deref(), &headers)?;
    let id = participant.id.hyphenated().to_string();
    Ok(download::response(
        state.store.pool.clone(),
        &state.downloads,
        Some(game.name),
        &filter,
        &id,
        format,
        recruiting_ids,
    ))
}

/// `/results/<game>/dataset.zip`: the same trials as the downloads, as a Psych-DS dataset.
fn dataset_download(
    state: AppState,
    participant: Participant,
    headers: HeaderMap,
    game: &'static GameDefinition,
    query: Pairs,
) -> Result<Response, PageError> {
    let filter = ResultsFilter::parse(&pairs(query).map_err(PageError::BadRequest)?, Some(game))
        .map_err(PageError::BadRequest)?;
    let recruiting_ids = researcher::may_see_recruiting_ids(state.researcher_key.as_deref(), &headers)?;
    let request = dataset::Request {
        game,
        filter,
        participant: participant.id.hyphenated().to_string(),
        recruiting_ids,
        terms: state.dataset_terms.clone(),
    };
    Ok(dataset::response(state.store.pool.clone(), &state.downloads, request))
}

async fn index(State(state): State<AppState>) -> Result<Markup, PageError> {
    let counts = analysable::trials_per_game(&state.store.pool).await?;
    let count = |game: &str, origin: Origin| {
        counts
            .iter()
            .filter(|(g, o, _)| g == game && *o == origin)
            .map(|(_, _, n)| *n)
            .sum::<u64>()
    };
    let rows: Vec<IndexRow> = games::all()
        .iter()
        .map(|game| IndexRow {
            game,
            live: count(game.name, Origin::Live),
            imported: count(game.name, Origin::Imported),
        })
        .collect();
    Ok(views::results::index_page(&rows))
}

async fn columns() -> Markup {
    views::results::columns_page(&COLUMNS)
}
