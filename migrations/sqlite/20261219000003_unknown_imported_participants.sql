-- Imported rows whose participant is unknown. The 2013 export holds two values that name
-- nobody in particular: `#NAME?` (a spreadsheet's rendering of every cookie that began with
-- `-`, so several people share it: 167 rows) and the empty value (2 rows). Grouping by them
-- made each one person. `imported_trials.original_participant` keeps them verbatim (the raw
-- data, part of the row hash and so of the ids); the view gives such rows no participant
-- (NULL), which every reader of `analysis_trials` (downloads, groupings) then sees.
-- A view only: no row changes, so no epoch bump and no rebuild of the results tables.
DROP VIEW analysis_trials;
CREATE VIEW analysis_trials AS
    SELECT id, CASE WHEN source = 'ai' THEN 'ai' ELSE 'live' END AS origin, source, status,
           participant_id AS participant, game, variant, parameter, outcome, completion_ticks,
           created_at, controller
      FROM trials
    UNION ALL
    SELECT id, 'imported' AS origin, source, 'imported' AS status,
           CASE WHEN original_participant IN ('', '#NAME?') THEN NULL ELSE original_participant END AS participant,
           game, variant, parameter, 'won' AS outcome, completion_ticks, created_at, NULL AS controller
      FROM imported_trials;
