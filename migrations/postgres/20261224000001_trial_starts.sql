-- A trial's start (its assignment's created_at) kept on its row, so the analysis orders a
-- participant's trials (their first per level: crate::trials::analysable::ranked) without
-- joining every trial to its assignment: over a million trials that join and the lookup of
-- the trials to rank made the results' first build take over 30 s. Every stored trial has
-- an assignment; the view gives imported trials none (they have only their stored time).
ALTER TABLE trials ADD COLUMN started_at TEXT COLLATE "C";
UPDATE trials t SET started_at = a.created_at FROM trial_assignments a WHERE a.trial_id = t.id;
CREATE OR REPLACE VIEW analysis_trials AS
    SELECT id, CASE WHEN source = 'ai' THEN 'ai' ELSE 'live' END AS origin, source, status,
           participant_id AS participant, game, variant, parameter, outcome, completion_ticks,
           created_at, controller, end_reason, score, started_at
      FROM trials
    UNION ALL
    SELECT id, 'imported' AS origin, source, 'imported' AS status,
           CASE WHEN original_participant IN ('', '#NAME?') THEN NULL ELSE original_participant END AS participant,
           game, variant, parameter, 'won' AS outcome, completion_ticks, created_at, NULL::text AS controller,
           NULL::text AS end_reason, NULL::double precision AS score, NULL::text COLLATE "C" AS started_at
      FROM imported_trials;
