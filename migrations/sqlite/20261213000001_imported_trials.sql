-- Trials imported from other platforms (the original SwarmControl.net export of 2013).
--
-- A table of their own, not rows of `trials`: they have no assignment, no seed and no input
-- log, their participant values are the original site's (not our participants), and they
-- can never be verified by replay. The analysis reads both through `analysis_trials`.
CREATE TABLE imported_trials (
    id                 TEXT PRIMARY KEY NOT NULL,
    -- What was imported: e.g. 'swarmcontrol-2013' for show_results1014.csv.
    source             TEXT NOT NULL CHECK (source <> ''),
    -- SHA-256 (hex) of the row's fields as read: the same row is never imported twice,
    -- from the same file or another export holding it.
    row_hash           TEXT NOT NULL UNIQUE,
    -- Line of the file it came from (1 = the header), for tracing a value back.
    source_line        INTEGER NOT NULL,
    game               TEXT NOT NULL CHECK (game <> ''),
    variant            TEXT NOT NULL CHECK (variant <> ''),
    -- JSON, as in trials.parameter.
    parameter          TEXT NOT NULL,
    -- The original values, kept as they were.
    original_task      TEXT NOT NULL,
    original_mode      TEXT NOT NULL,
    original_participant TEXT NOT NULL,
    original_run_time  TEXT NOT NULL,
    original_created_at TEXT NOT NULL,
    original_robot_count TEXT NOT NULL,
    user_agent         TEXT,
    -- The run time in simulated ticks at 60 Hz (rounded), comparable with trials.
    completion_ticks   INTEGER NOT NULL CHECK (completion_ticks >= 0),
    -- ISO 8601 UTC, from original_created_at.
    created_at         TEXT NOT NULL,
    imported_at        TEXT NOT NULL
);

CREATE INDEX imported_trials_game ON imported_trials (game, created_at);

-- Every trial the analysis sees, live and imported, in one shape. `origin` is 'live' or
-- 'imported'; `participant` is our participant id for live trials and the original value
-- for imported ones (never compared across origins).
CREATE VIEW analysis_trials AS
    SELECT id, 'live' AS origin, source, status, participant_id AS participant, game, variant,
           parameter, outcome, completion_ticks, created_at
      FROM trials
    UNION ALL
    SELECT id, 'imported' AS origin, source, 'imported' AS status, original_participant AS participant,
           game, variant, parameter, 'won' AS outcome, completion_ticks, created_at
      FROM imported_trials;
