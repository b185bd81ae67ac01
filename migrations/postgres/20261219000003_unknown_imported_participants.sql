-- Imported rows whose participant is unknown (`#NAME?` or empty): the same view as SQLite's
-- 20261220000001_unknown_imported_participants.sql (see the comments there). CREATE OR
-- REPLACE keeps the view's columns, their types and any privileges granted on it.
CREATE OR REPLACE VIEW analysis_trials AS
    SELECT id, CASE WHEN source = 'ai' THEN 'ai' ELSE 'live' END AS origin, source, status,
           participant_id AS participant, game, variant, parameter, outcome, completion_ticks,
           created_at, controller
      FROM trials
    UNION ALL
    SELECT id, 'imported' AS origin, source, 'imported' AS status,
           CASE WHEN original_participant IN ('', '#NAME?') THEN NULL ELSE original_participant END AS participant,
           game, variant, parameter, 'won' AS outcome, completion_ticks, created_at, NULL::text AS controller
      FROM imported_trials;
