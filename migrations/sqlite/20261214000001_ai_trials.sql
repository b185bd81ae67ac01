-- Trials of the automatic controller ("Watch the AI play", /watch), stored beside the human
-- ones and kept out of the human analysis by default.
--
-- An AI trial is a row of `trials` like any other (its record replays the same way), with
-- source = 'ai' and the controller's preset in `controller` (vi, vi-pf, vi-or, bfs-pf-or,
-- vi-pf-or); human trials have controller NULL. The assignment carries the preset too, so a
-- record submitted for it is stored as what was started.
ALTER TABLE trial_assignments ADD COLUMN controller TEXT CHECK (controller IS NULL OR controller <> '');
ALTER TABLE trials ADD COLUMN controller TEXT CHECK (controller IS NULL OR controller <> '');

-- The analysis view gains the origin 'ai' (live trials with source 'ai') and the controller.
DROP VIEW analysis_trials;
CREATE VIEW analysis_trials AS
    SELECT id, CASE WHEN source = 'ai' THEN 'ai' ELSE 'live' END AS origin, source, status,
           participant_id AS participant, game, variant, parameter, outcome, completion_ticks,
           created_at, controller
      FROM trials
    UNION ALL
    SELECT id, 'imported' AS origin, source, 'imported' AS status, original_participant AS participant,
           game, variant, parameter, 'won' AS outcome, completion_ticks, created_at, NULL AS controller
      FROM imported_trials;

-- The results' covering index, with the source the in-memory counts now split on.
DROP INDEX trials_results;
CREATE INDEX trials_results ON trials (game, parameter, outcome, completion_ticks, status, source);
