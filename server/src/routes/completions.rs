//! `GET /results/completions.csv`, the researchers' only (`Authorization: Bearer <researcher
//! key>`): every recruited participant (one row per recruitment: service, the service's
//! participant, study and session ids, first arrival), how many of their trials count toward
//! the completion and how many await their verdict, whether they earned the code, and the
//! code they were shown (their own with `--completion-secret`, else the static one). A
//! researcher checks the codes participants hand in against it, or with `swarmcontrol
//! check-code`.

use std::collections::HashMap;

use axum::extract::State;
use axum::http::header::{CACHE_CONTROL, CONTENT_DISPOSITION, CONTENT_TYPE};
use axum::http::HeaderMap;
use axum::response::{IntoResponse, Response};

use crate::error::PageError;
use crate::recruitment::store;
use crate::researcher;
use crate::state::AppState;
use crate::trials::analysable::{self, RecruitedTrial};

/// The columns, in order.
pub const COLUMNS: [&str; 9] = [
    "service",
    "participant",
    "study",
    "session",
    "first_seen_at",
    "trials_counted",
    "trials_checking",
    "earned",
    "code",
];

pub async fn download(State(state): State<AppState>, headers: HeaderMap) -> Result<Response, PageError> {
    researcher::require_key(state.researcher_key.as_deref(), &headers)?;
    let Some(completion) = &state.completion else {
        return Err(PageError::NotFound);
    };
    let pool = &state.store.pool;
    let recruitments = store::all(pool).await?;
    let mut trials: HashMap<String, Vec<RecruitedTrial>> = HashMap::new();
    for t in analysable::recruited_trials(pool, None).await? {
        trials.entry(t.recruitment_id.clone()).or_default().push(t);
    }
    let mut csv = csv::Writer::from_writer(Vec::new());
    let internal = PageError::internal;
    csv.write_record(COLUMNS).map_err(internal)?;
    for r in &recruitments {
        let (counted, checking) = completion.tally(trials.get(&r.id).into_iter().flatten());
        let earned = completion.earned(counted);
        let code = completion.code_for(&r.participant).unwrap_or_default();
        csv.write_record([
            r.service.as_str(),
            &r.participant,
            &r.study,
            &r.session,
            &r.first_seen_at,
            &counted.to_string(),
            &checking.to_string(),
            if earned { "yes" } else { "no" },
            &code,
        ])
        .map_err(internal)?;
    }
    let body = csv.into_inner().map_err(PageError::internal)?;
    Ok((
        [
            (CONTENT_TYPE, "text/csv; charset=utf-8"),
            (CONTENT_DISPOSITION, "attachment; filename=\"completions.csv\""),
            // Recruiters' ids: no cache keeps them.
            (CACHE_CONTROL, "no-store"),
        ],
        body,
    )
        .into_response())
}
