-- Withdrawals (issue 31): a participant who withdraws has every row about them deleted
-- (crate::withdrawal). What stays is how many trials people had started per level and day
-- before they were withdrawn, so a level's attrition figures do not silently change: no
-- id, no time finer than the day, nothing linking a count to anyone. Several withdrawals
-- of one level and day add up in one row.
CREATE TABLE withdrawn_starts (
    game      TEXT NOT NULL,
    variant   TEXT NOT NULL,
    -- JSON, as trial_assignments.parameter.
    parameter TEXT NOT NULL,
    -- The day of the starts, YYYY-MM-DD (UTC).
    day       TEXT NOT NULL,
    starts    BIGINT NOT NULL CHECK (starts > 0),
    PRIMARY KEY (game, variant, parameter, day)
);
