//! The query of a download: the analysable trials of a filter (or with `status=all` every
//! stored one, with its rejection reason), oldest first, each with its place among its
//! participant's trials (`crate::trials::analysable::place_columns`), in the columns of
//! `crate::analysis::download::COLUMNS`. Run as a stream by the caller, never all in memory.
//!
//! The query is a `UNION ALL` of the live and AI trials (`trials`) and the imported ones,
//! each read in the download's order (stored time, then id) from its index
//! (`trials_download`, `imported_trials_download`), so SQLite merges the two as it goes
//! and sorts nothing: the first row goes out at once and the memory stays flat however many
//! trials there are (docs/results.md "The Psych-DS dataset"). A download of all games
//! (`/results/trials.csv`, "my data") has no index in its order: SQLite sorts its rows,
//! spilling to temporary files past its cache (a million trials: 22 s, 2.4 MiB of the
//! server's memory).

use super::analysable::{place_columns, where_clause, Table};
use super::filters::ResultsFilter;
use super::kinds::{Status, ANALYSABLE, ORIGIN_OF_SOURCE};
use super::sql::Bind;

/// The SQL and its values. Each trial's recruiting service comes with it; the service's ids
/// only when `recruiting_ids` (the researcher key, see crate::researcher); the input log of
/// live and AI trials when the filter asks for it.
pub fn download_sql(
    game: Option<&str>,
    filter: &ResultsFilter,
    participant: &str,
    recruiting_ids: bool,
) -> (String, Vec<Bind>) {
    let statuses = if filter.all_statuses { "1 = 1" } else { ANALYSABLE };
    let w = where_clause(statuses, game, filter, participant);
    let rejected = Status::Rejected.as_str();
    let logs = if filter.input_logs { "t.input_log" } else { "NULL" };
    let ids = if recruiting_ids {
        "r.external_id AS recruiter_participant, r.study_id AS recruiter_study, r.session_id AS recruiter_session"
    } else {
        "NULL AS recruiter_participant, NULL AS recruiter_study, NULL AS recruiter_session"
    };
    // Each arm's rows in `analysis_trials`'s columns (as the view gives them), narrowed by
    // the filter, whose columns it names unqualified (the joined tables have columns of the
    // same names). A trial's place among its participant's is counted over all of its
    // participant's trials of its game, whatever the filter's days or statuses.
    let live = format!(
        "SELECT * FROM (SELECT id, {ORIGIN_OF_SOURCE} AS origin, source, status, participant_id AS participant, \
         game, variant, parameter, outcome, completion_ticks, created_at, controller, end_reason, score, started_at \
         FROM trials) v WHERE {}",
        w.sql
    );
    let imported = format!(
        "SELECT * FROM (SELECT id, 'imported' AS origin, source, 'imported' AS status, \
         CASE WHEN original_participant IN ('', '#NAME?') THEN NULL ELSE original_participant END AS participant, \
         game, variant, parameter, 'won' AS outcome, completion_ticks, created_at, original_participant \
         FROM imported_trials) v WHERE {}",
        w.sql
    );
    // The joins find a live or AI trial's stored row (its rejection reason, the browser's
    // report, its input log), its assignment and its recruitment, an imported trial's
    // import's pseudonym of its participant (the original value is published nowhere),
    // each by primary key.
    let sql = format!(
        "SELECT a.id, a.origin, a.source, a.status, a.participant, a.game, a.variant, ta.definition_version, \
         a.parameter, a.outcome, a.end_reason, a.completion_ticks, a.score, a.created_at, {live_place}, a.controller, \
         CASE WHEN a.status = '{rejected}' THEN t.rejection_reason END AS rejection_reason, \
         r.service AS recruiter, {ids}, \
         t.client_ticks_per_second, t.client_frames_per_second, t.seed, t.final_hash, \
         {logs} AS input_log FROM ({live}) a \
         JOIN trials t ON t.id = a.id \
         LEFT JOIN trial_assignments ta ON ta.trial_id = a.id \
         LEFT JOIN recruitments r ON r.id = ta.recruitment_id \
         UNION ALL \
         SELECT a.id, a.origin, a.source, a.status, ip.pseudonym, a.game, a.variant, NULL, \
         a.parameter, a.outcome, NULL, a.completion_ticks, NULL, a.created_at, {imported_place}, NULL, \
         NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL \
         FROM ({imported}) a \
         LEFT JOIN imported_participants ip ON ip.original = a.original_participant \
         ORDER BY created_at, id",
        live_place = place_columns(Table::Trials),
        imported_place = place_columns(Table::Imported),
    );
    // The filter's values for each arm's clause, in order.
    let mut binds = w.binds;
    binds.extend(where_clause(statuses, game, filter, participant).binds);
    (sql, binds)
}

#[cfg(test)]
mod tests {
    use sqlx::Row;

    use super::*;
    use crate::trials::testing;

    /// SQLite's plan of a download: read in order from the indexes, merged, no sort.
    #[tokio::test]
    async fn a_download_is_read_in_order_without_a_sort() {
        let t = testing::bench().await;
        let filters = [
            ResultsFilter::default(),
            ResultsFilter {
                all_statuses: true,
                input_logs: true,
                ..ResultsFilter::default()
            },
        ];
        for filter in filters {
            let (sql, binds) = download_sql(Some("varying-number"), &filter, &t.me, true);
            let sql = format!("EXPLAIN QUERY PLAN {}", crate::db::numbered(&sql));
            let rows = crate::trials::sql::bind_all!(sqlx::query(sqlx::AssertSqlSafe(sql)), binds)
                .fetch_all(&t.store.pool)
                .await
                .unwrap();
            let plan: Vec<String> = rows.iter().map(|r| r.get::<String, _>("detail")).collect();
            eprintln!("{}", plan.join("\n"));
            assert!(!plan.iter().any(|d| d.contains("TEMP B-TREE")), "{plan:#?}");
        }
    }
}
