-- Every started trial accounted for: the same columns, indexes and view as SQLite's
-- 20261219000004_attrition.sql (see the comments there). CREATE OR REPLACE VIEW may add a
-- column at the end, and keeps the others and any privileges granted on the view.
ALTER TABLE trial_assignments ADD COLUMN reported_at TEXT;
UPDATE trial_assignments a SET reported_at = t.created_at FROM trials t WHERE t.id = a.trial_id;
CREATE INDEX trial_assignments_unreported ON trial_assignments (game, parameter, created_at) WHERE controller IS NULL AND reported_at IS NULL;
CREATE INDEX trial_assignments_started ON trial_assignments (game, created_at) WHERE controller IS NULL;

CREATE OR REPLACE VIEW analysis_trials AS
    SELECT id, CASE WHEN source = 'ai' THEN 'ai' ELSE 'live' END AS origin, source, status,
           participant_id AS participant, game, variant, parameter, outcome, completion_ticks,
           created_at, controller, end_reason
      FROM trials
    UNION ALL
    SELECT id, 'imported' AS origin, source, 'imported' AS status,
           CASE WHEN original_participant IN ('', '#NAME?') THEN NULL ELSE original_participant END AS participant,
           game, variant, parameter, 'won' AS outcome, completion_ticks, created_at, NULL::text AS controller,
           NULL::text AS end_reason
      FROM imported_trials;
