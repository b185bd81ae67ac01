-- Every started trial accounted for, on the results pages (server/src/trials/attrition.rs):
-- how each of people's starts ended, per level, without reading a million rows per view.
--
-- A start whose record has been stored is marked when it is stored (the insert's
-- transaction, server/src/trials/writes.rs), so the starts without a record (never
-- reported, or still running) come from a partial index of those alone: few, where the
-- reported ones are many. The results read the reported ones from the in-memory tables.
ALTER TABLE trial_assignments ADD COLUMN reported_at TEXT;
UPDATE trial_assignments SET reported_at = (SELECT t.created_at FROM trials t WHERE t.id = trial_assignments.trial_id)
 WHERE trial_id IN (SELECT id FROM trials);
CREATE INDEX trial_assignments_unreported ON trial_assignments (game, parameter, created_at) WHERE controller IS NULL AND reported_at IS NULL;
-- A date range or "only mine" counts the starts of those days by SQL, from this index (and
-- the participant's own) rather than from every start of every game.
CREATE INDEX trial_assignments_started ON trial_assignments (game, created_at) WHERE controller IS NULL;

-- The downloads carry how an abandoned trial ended (NULL for wins and imported rows).
DROP VIEW analysis_trials;
CREATE VIEW analysis_trials AS
    SELECT id, CASE WHEN source = 'ai' THEN 'ai' ELSE 'live' END AS origin, source, status,
           participant_id AS participant, game, variant, parameter, outcome, completion_ticks,
           created_at, controller, end_reason
      FROM trials
    UNION ALL
    SELECT id, 'imported' AS origin, source, 'imported' AS status,
           CASE WHEN original_participant IN ('', '#NAME?') THEN NULL ELSE original_participant END AS participant,
           game, variant, parameter, 'won' AS outcome, completion_ticks, created_at, NULL AS controller,
           NULL AS end_reason
      FROM imported_trials;
