//! The query of a download: the analysable trials of a filter (or with `status=all` every
//! stored one, with its rejection reason), oldest first, each with its place among its
//! participant's trials (`crate::trials::analysable::ranked`), in the columns of
//! `crate::analysis::download::COLUMNS`. Run as a stream by the caller, never all in memory.

use super::analysable::{ranked, where_clause};
use super::filters::ResultsFilter;
use super::kinds::{Origin, Status, ANALYSABLE};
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
    // Each trial's place among its participant's is ranked before the filter narrows the
    // trials by day or status (by game only, which the ranking's partitions respect).
    let (ranked_source, mut binds) = match game {
        Some(game) => (
            ranked("SELECT * FROM analysis_trials WHERE game = ?"),
            vec![Bind::Text(game.to_owned())],
        ),
        None => (ranked("SELECT * FROM analysis_trials"), Vec::new()),
    };
    binds.extend(w.binds);
    let imported = Origin::Imported.as_str();
    let rejected = Status::Rejected.as_str();
    let logs = if filter.input_logs { "t.input_log" } else { "NULL" };
    let ids = if recruiting_ids {
        "r.external_id AS recruiter_participant, r.study_id AS recruiter_study, r.session_id AS recruiter_session"
    } else {
        "NULL AS recruiter_participant, NULL AS recruiter_study, NULL AS recruiter_session"
    };
    // The filter is applied inside the subquery, whose columns it names unqualified (the
    // joined tables have columns of the same names); the joins find a live or AI trial's
    // stored row (its rejection reason, the browser's report, its input log), its
    // assignment and its recruitment, an imported trial's row and the import's pseudonym of
    // its participant (the original value is published nowhere), each by primary key.
    let sql = format!(
        "SELECT a.id, a.origin, a.source, a.status, \
         CASE WHEN a.origin = '{imported}' THEN ip.pseudonym ELSE a.participant END AS participant, a.game, a.variant, ta.definition_version, a.parameter, a.outcome, \
         a.end_reason, a.completion_ticks, a.score, a.created_at, a.participant_trial_index, a.first_at_level, a.controller, \
         CASE WHEN a.status = '{rejected}' THEN t.rejection_reason END AS rejection_reason, \
         r.service AS recruiter, {ids}, \
         t.client_ticks_per_second, t.client_frames_per_second, t.seed, t.final_hash, \
         {logs} AS input_log FROM (SELECT * FROM ({ranked_source}) ranked WHERE {}) a \
         LEFT JOIN trials t ON t.id = a.id AND a.origin <> '{imported}' \
         LEFT JOIN trial_assignments ta ON ta.trial_id = a.id AND a.origin <> '{imported}' \
         LEFT JOIN recruitments r ON r.id = ta.recruitment_id \
         LEFT JOIN imported_trials it ON it.id = a.id AND a.origin = '{imported}' \
         LEFT JOIN imported_participants ip ON ip.original = it.original_participant \
         ORDER BY a.created_at, a.id",
        w.sql
    );
    (sql, binds)
}
