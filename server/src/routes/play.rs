//! The game pages: `/play/{name}` (a recorded trial), `/sandbox/{name}` (free play in any
//! view, nothing recorded), and `/trials/{id}/end` (the end-screen fragment the client
//! shows after a saved trial).

use axum::extract::{Path, Query, RawQuery, State};
use axum::response::{Html, IntoResponse, Redirect, Response};
use axum::routing::get;
use axum::Router;
use serde::Deserialize;
use swarm_core::game::{GameDefinition, InputModel, ParameterDomain, ParameterValue};
use swarm_core::games;
use swarm_core::rng::MAX_SEED;
use swarm_core::time::ticks_to_seconds;
use swarm_core::visualization::Visualization;
use uuid::Uuid;

use crate::app::AppState;
use crate::error::PageError;
use crate::html::{escape, page};
use crate::participant::Participant;
use crate::recruitment::referral::Arrival;
use crate::{plot, recruitment, results, stars};

pub fn router() -> Router<AppState> {
    Router::new()
        .route("/play/{name}", get(play))
        .route("/sandbox/{name}", get(sandbox))
        .route("/trials/{id}/end", get(end_screen))
}

fn game_or_404(name: &str) -> Result<&'static GameDefinition, PageError> {
    games::find(name).ok_or(PageError::NotFound)
}

/// The game after `game` in the landing page's order, wrapping around ("Next experiment").
pub fn next_game(game: &GameDefinition) -> &'static GameDefinition {
    let all = games::all();
    let i = all.iter().position(|g| g.name == game.name).unwrap_or(0);
    all[(i + 1) % all.len()]
}

fn list(lines: &[&str]) -> String {
    lines.iter().map(|l| format!("<li>{}</li>\n", escape(l))).collect()
}

fn paragraphs(lines: &[&str]) -> String {
    lines.iter().map(|l| format!("<p>{}</p>\n", escape(l))).collect()
}

/// On-screen arrows for keyboard games; the CSS shows them on touch screens only.
fn touch_arrows(game: &GameDefinition, scene_input: InputModel) -> String {
    if !matches!(scene_input, InputModel::Keyboard { .. }) {
        return String::new();
    }
    let _ = game;
    r#"<div class="touch-arrows" aria-label="Direction buttons">
<button type="button" data-arrow="up" aria-label="Up">▲</button>
<button type="button" data-arrow="left" aria-label="Left">◀</button>
<button type="button" data-arrow="down" aria-label="Down">▼</button>
<button type="button" data-arrow="right" aria-label="Right">▶</button>
</div>
"#
    .to_owned()
}

/// The input model of a game (the same for every level; read from its first level's scene).
fn input_of(game: &GameDefinition) -> InputModel {
    let first = &game.domain.levels()[0];
    game.scene(first, None, 1)
        .map(|s| s.input)
        .unwrap_or(InputModel::Keyboard { ramp_ticks: 0 })
}

/// Everything around the canvas, for both the experiment and the sandbox.
fn game_body(game: &GameDefinition, canvas_attributes: &str, intro: &str) -> String {
    let input = input_of(game);
    let mouse_class = if matches!(input, InputModel::Mouse { .. }) {
        " mouse-game"
    } else {
        ""
    };
    format!(
        r#"<h1>{title}</h1>
{intro}<section class="how-to-play">
<h2>How to play</h2>
<ul>
{how_to_play}</ul>
</section>
<div class="game{mouse_class}">
<canvas id="game-canvas" width="600" height="600" {canvas_attributes} tabindex="0"></canvas>
{arrows}<div id="game-status" role="status"></div>
<section id="end-screen" class="end-screen" hidden aria-live="polite"></section>
</div>
<section class="science">
<h2>The science</h2>
{science}</section>
<script type="module" src="/static/js/play.js"></script>"#,
        title = escape(game.title),
        how_to_play = list(game.how_to_play),
        arrows = touch_arrows(game, input),
        science = paragraphs(game.science),
    )
}

async fn play(
    State(state): State<AppState>,
    participant: Participant,
    Path(name): Path<String>,
    arrival: Arrival,
    RawQuery(query): RawQuery,
) -> Result<Response, PageError> {
    let game = game_or_404(&name)?;
    // Before the consent check: the consent page says what is kept of a recruiting link.
    arrival.record(&state.store.pool, &participant).await?;
    if !participant.consented {
        // The query comes back after consent: recruiting services pass their participant
        // ids in it, and tests their switches.
        let next = match query {
            Some(q) if !q.is_empty() => format!("/play/{}?{q}", game.name),
            _ => format!("/play/{}", game.name),
        };
        return Ok(Redirect::to(&format!("/consent?next={}", super::pages::encode_query_value(&next))).into_response());
    }
    let attributes = format!("data-game=\"{}\"", escape(game.name));
    let intro = format!(
        "<p class=\"game-links\">Want to practise first? <a href=\"/sandbox/{}\">Play in the sandbox</a> (not recorded).</p>\n",
        escape(game.name)
    );
    Ok(page(game.title, &game_body(game, &attributes, &intro)).into_response())
}

#[derive(Deserialize)]
struct SandboxQuery {
    parameter: Option<String>,
    view: Option<String>,
    seed: Option<String>,
}

/// A query's parameter text as a value of the game's domain.
fn parse_parameter(game: &GameDefinition, text: &str) -> Result<ParameterValue, String> {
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

async fn sandbox(Path(name): Path<String>, Query(query): Query<SandboxQuery>) -> Result<Response, PageError> {
    let game = game_or_404(&name)?;
    let parameter = match query.parameter.as_deref().filter(|p| !p.is_empty()) {
        Some(text) => parse_parameter(game, text).map_err(PageError::BadRequest)?,
        None => game.domain.levels()[0].clone(),
    };
    let view = match query.view.as_deref().filter(|v| !v.is_empty()) {
        None => None,
        Some(v) => Some(Visualization::from_name(v).ok_or_else(|| {
            PageError::BadRequest(format!(
                "there is no view {v:?}; the views are {}",
                Visualization::NAMES.join(", ")
            ))
        })?),
    };
    let seed = match query.seed.as_deref().filter(|s| !s.is_empty()) {
        None => 1,
        Some(s) => s
            .trim()
            .parse::<u64>()
            .ok()
            .filter(|s| *s <= MAX_SEED)
            .ok_or_else(|| PageError::BadRequest(format!("the seed must be a whole number up to {MAX_SEED}")))?,
    };
    let parameter_json = serde_json::to_string(&parameter).map_err(PageError::internal)?;
    let attributes = format!(
        "data-game=\"{}\" data-sandbox data-parameter=\"{}\" data-view=\"{}\" data-seed=\"{seed}\"",
        escape(game.name),
        escape(&parameter_json),
        escape(view.map(|v| v.name()).unwrap_or("")),
    );
    let intro = format!(
        "<p class=\"notice\">Sandbox: choose any setting and view; nothing you do here is recorded. <a href=\"/play/{name}\">Play the experiment</a> to take part.</p>\n{form}",
        name = escape(game.name),
        form = sandbox_form(game, &parameter, view, seed),
    );
    Ok(page(
        &format!("{} sandbox", game.title),
        &game_body(game, &attributes, &intro),
    )
    .into_response())
}

/// The sandbox's settings: a plain GET form, so every setting is a shareable URL.
fn sandbox_form(game: &GameDefinition, parameter: &ParameterValue, view: Option<Visualization>, seed: u64) -> String {
    let parameter_field = match (game.domain, parameter) {
        (ParameterDomain::Integer { min, max, step }, ParameterValue::Integer(v)) => format!(
            "<input id=\"sandbox-parameter\" name=\"parameter\" type=\"number\" min=\"{min}\" max=\"{max}\" step=\"{step}\" value=\"{v}\">"
        ),
        _ => {
            let options: String = game
                .domain
                .levels()
                .iter()
                .map(|level| {
                    let selected = if level == parameter { " selected" } else { "" };
                    let name = escape(&level.to_string());
                    format!("<option value=\"{name}\"{selected}>{name}</option>")
                })
                .collect();
            format!("<select id=\"sandbox-parameter\" name=\"parameter\">{options}</select>")
        }
    };
    let mut views = format!(
        "<option value=\"\"{}>the game's own</option>",
        if view.is_none() { " selected" } else { "" }
    );
    for name in Visualization::NAMES {
        let selected = if view.map(|v| v.name()) == Some(name) {
            " selected"
        } else {
            ""
        };
        views.push_str(&format!("<option value=\"{name}\"{selected}>{name}</option>"));
    }
    format!(
        r#"<form class="sandbox-form" method="get">
<label for="sandbox-parameter">{label}</label> {parameter_field}
<label for="sandbox-view">View</label> <select id="sandbox-view" name="view">{views}</select>
<label for="sandbox-seed">Seed</label> <input id="sandbox-seed" name="seed" type="number" min="0" max="{MAX_SEED}" value="{seed}">
<button type="submit">Start</button>
</form>
"#,
        label = escape(game.parameter_label),
    )
}

async fn end_screen(
    State(state): State<AppState>,
    participant: Participant,
    Path(id): Path<String>,
) -> Result<Html<String>, PageError> {
    let id = Uuid::try_parse(&id)
        .map_err(|_| PageError::NotFound)?
        .hyphenated()
        .to_string();
    let me = participant.id.hyphenated().to_string();
    let row: Option<(String, String, i64, String)> = sqlx::query_as(
        "SELECT game, outcome, completion_ticks, parameter FROM trials WHERE id = $1 AND participant_id = $2",
    )
    .bind(&id)
    .bind(&me)
    .fetch_optional(&state.store.pool)
    .await?;
    let (game_name, outcome, ticks, parameter) = row.ok_or(PageError::NotFound)?;
    let game = game_or_404(&game_name)?;
    let points = results::won_results(&state.store.pool, game.name, &me).await?;
    let wins = results::wins_per_game(&state.store.pool, &me)
        .await?
        .get(game.name)
        .copied()
        .unwrap_or(0);
    let seconds = ticks_to_seconds(u32::try_from(ticks).map_err(PageError::internal)?);
    let parameter: ParameterValue = serde_json::from_str(&parameter).map_err(PageError::internal)?;
    let headline = if outcome == "won" {
        format!("You finished in {seconds:.1} seconds!")
    } else {
        format!("This game ended unfinished after {seconds:.1} seconds; it is recorded too.")
    };
    let same_level: Vec<f64> = points
        .iter()
        .filter(|p| p.parameter == parameter)
        .map(|p| p.seconds)
        .collect();
    let comparison = if outcome == "won" && same_level.len() > 1 {
        let faster = same_level.iter().filter(|s| **s > seconds).count();
        format!(
            "<p>You were faster than {faster} of the {} other finished games at {} {}.</p>\n",
            same_level.len() - 1,
            escape(&game.parameter_label.to_lowercase()),
            escape(&parameter.to_string()),
        )
    } else {
        String::new()
    };
    let completion = completion_html(&state, &id).await?;
    let next = next_game(game);
    Ok(Html(format!(
        r#"<h2>{headline}</h2>
{completion}{comparison}<figure>
{plot}
<figcaption>Everyone's finished games of {title}: <span class="key other">others</span>, <span class="key mine">yours</span>, this one ringed.</figcaption>
</figure>
<p class="badges">Your stars for {title}: {stars}</p>
<p class="end-actions"><a class="button" href="/play/{name}">Play again</a> <a class="button" href="/play/{next_name}">Next experiment: {next_title}</a></p>
"#,
        headline = escape(&headline),
        plot = plot::completion_times(game, &points, Some(&id)),
        title = escape(game.title),
        stars = stars::end_of_game_html(wins),
        name = escape(game.name),
        next_name = escape(next.name),
        next_title = escape(next.title),
    )))
}

/// The end of a crowdsourced study on this trial's end screen: the completion code and the
/// way back to the recruiter, or how many trials are left. Only for a trial started under a
/// recruiting service's link, and only when the server has a completion configured.
async fn completion_html(state: &AppState, trial_id: &str) -> Result<String, PageError> {
    let Some(completion) = &state.completion else {
        return Ok(String::new());
    };
    let Some((recruitment_id, service)) = recruitment::store::of_trial(&state.store.pool, trial_id).await? else {
        return Ok(String::new());
    };
    let played = recruitment::store::trials_played(&state.store.pool, &recruitment_id).await?;
    Ok(completion.html(service, played))
}
