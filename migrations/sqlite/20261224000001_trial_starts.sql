-- A trial's start (its assignment's created_at) kept on its row, so the analysis orders a
-- participant's trials (their first per level: crate::trials::analysable::ranked) without
-- joining every trial to its assignment: over a million trials that join and the lookup of
-- the trials to rank made the results' first build take over 30 s. Every stored trial has
-- an assignment; the view gives imported trials none (they have only their stored time).
ALTER TABLE trials ADD COLUMN started_at TEXT;
UPDATE trials SET started_at = (SELECT created_at FROM trial_assignments WHERE trial_id = trials.id);
DROP VIEW analysis_trials;
CREATE VIEW analysis_trials AS
    SELECT id, CASE WHEN source = 'ai' THEN 'ai' ELSE 'live' END AS origin, source, status,
           participant_id AS participant, game, variant, parameter, outcome, completion_ticks,
           created_at, controller, end_reason, score, started_at
      FROM trials
    UNION ALL
    SELECT id, 'imported' AS origin, source, 'imported' AS status,
           CASE WHEN original_participant IN ('', '#NAME?') THEN NULL ELSE original_participant END AS participant,
           game, variant, parameter, 'won' AS outcome, completion_ticks, created_at, NULL AS controller,
           NULL AS end_reason, NULL AS score, NULL AS started_at
      FROM imported_trials;
