-- Withdrawn participants' starts per level and day, with no link to anyone: the same table
-- as SQLite's 20261224000002_withdrawn_starts.sql (see the comments there).
CREATE TABLE withdrawn_starts (
    game      TEXT COLLATE "C" NOT NULL,
    variant   TEXT COLLATE "C" NOT NULL,
    parameter TEXT COLLATE "C" NOT NULL,
    day       TEXT COLLATE "C" NOT NULL,
    starts    BIGINT NOT NULL CHECK (starts > 0),
    PRIMARY KEY (game, variant, parameter, day)
);
