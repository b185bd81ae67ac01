-- Results that are not a time (docs/experiments.md "Measures"): a verified trial of a game
-- whose measure is the share of robots saved stores that share, as its replay found it.
-- NULL for every other trial (a completion time is its completion_ticks). The analysis view
-- carries it beside the ticks.
ALTER TABLE trials ADD COLUMN score REAL;
DROP VIEW analysis_trials;
CREATE VIEW analysis_trials AS
    SELECT id, CASE WHEN source = 'ai' THEN 'ai' ELSE 'live' END AS origin, source, status,
           participant_id AS participant, game, variant, parameter, outcome, completion_ticks,
           created_at, controller, end_reason, score
      FROM trials
    UNION ALL
    SELECT id, 'imported' AS origin, source, 'imported' AS status,
           CASE WHEN original_participant IN ('', '#NAME?') THEN NULL ELSE original_participant END AS participant,
           game, variant, parameter, 'won' AS outcome, completion_ticks, created_at, NULL AS controller,
           NULL AS end_reason, NULL AS score
      FROM imported_trials;
