-- The whole schema for PostgreSQL, the shared store of several servers (issue 8). The same
-- tables, columns, constraints and meaning as SQLite's after all of migrations/sqlite (see
-- the comments there for why each exists); where PostgreSQL says a thing differently:
-- imported_trials numbers its rows in an identity column `seq` (SQLite: its rowid), the
-- epoch triggers call a function, and integers are BIGINT throughout. Text compares
-- byte-wise (COLLATE "C") wherever the server sorts or ranges over it, as SQLite does.

CREATE TABLE participants (
    id           TEXT PRIMARY KEY NOT NULL,
    created_at   TEXT NOT NULL,
    consented_at TEXT
);

CREATE TABLE trial_assignments (
    trial_id       TEXT PRIMARY KEY NOT NULL,
    participant_id TEXT NOT NULL REFERENCES participants (id),
    game           TEXT NOT NULL CHECK (game <> ''),
    variant        TEXT NOT NULL CHECK (variant <> ''),
    parameter      TEXT NOT NULL,
    seed           BIGINT NOT NULL CHECK (seed >= 0 AND seed <= 9007199254740991),
    created_at     TEXT NOT NULL,
    controller     TEXT CHECK (controller IS NULL OR controller <> '')
);
CREATE INDEX trial_assignments_participant ON trial_assignments (participant_id);
CREATE UNIQUE INDEX trial_assignments_drawn_seed ON trial_assignments (seed) WHERE controller IS NULL;

CREATE TABLE trials (
    id               TEXT PRIMARY KEY NOT NULL REFERENCES trial_assignments (trial_id),
    participant_id   TEXT NOT NULL REFERENCES participants (id),
    game             TEXT NOT NULL CHECK (game <> ''),
    variant          TEXT NOT NULL CHECK (variant <> ''),
    parameter        TEXT COLLATE "C" NOT NULL,
    seed             BIGINT NOT NULL CHECK (seed >= 0 AND seed <= 9007199254740991),
    outcome          TEXT NOT NULL CHECK (outcome IN ('won', 'abandoned')),
    completion_ticks BIGINT NOT NULL CHECK (completion_ticks >= 0),
    input_log        TEXT NOT NULL,
    user_agent       TEXT CHECK (user_agent IS NULL OR length(user_agent) <= 512),
    source           TEXT NOT NULL CHECK (source <> ''),
    status           TEXT NOT NULL CHECK (status <> ''),
    created_at       TEXT COLLATE "C" NOT NULL,
    controller       TEXT CHECK (controller IS NULL OR controller <> ''),
    rejection_reason TEXT,
    verified_seq     BIGINT,
    claimed_by       TEXT,
    claim_expires_at TEXT COLLATE "C"
);
CREATE INDEX trials_game ON trials (game);
CREATE INDEX trials_game_parameter ON trials (game, parameter);
CREATE INDEX trials_participant ON trials (participant_id);
CREATE INDEX trials_results ON trials (game, parameter, outcome, completion_ticks, status, source);
CREATE INDEX trials_participant_game ON trials (participant_id, game, outcome, completion_ticks);
CREATE INDEX trials_pending ON trials (created_at, id) WHERE status = 'pending';
CREATE UNIQUE INDEX trials_verified_seq ON trials (verified_seq) WHERE verified_seq IS NOT NULL;
CREATE INDEX trials_unverified ON trials (game, status) WHERE status IN ('pending', 'rejected');

CREATE TABLE imported_trials (
    id                   TEXT PRIMARY KEY NOT NULL,
    seq                  BIGINT GENERATED ALWAYS AS IDENTITY UNIQUE,
    source               TEXT NOT NULL CHECK (source <> ''),
    row_hash             TEXT COLLATE "C" NOT NULL UNIQUE,
    source_line          BIGINT NOT NULL,
    game                 TEXT NOT NULL CHECK (game <> ''),
    variant              TEXT NOT NULL CHECK (variant <> ''),
    parameter            TEXT COLLATE "C" NOT NULL,
    original_task        TEXT NOT NULL,
    original_mode        TEXT NOT NULL,
    original_participant TEXT NOT NULL,
    original_run_time    TEXT NOT NULL,
    original_created_at  TEXT NOT NULL,
    original_robot_count TEXT NOT NULL,
    user_agent           TEXT,
    completion_ticks     BIGINT NOT NULL CHECK (completion_ticks >= 0),
    created_at           TEXT COLLATE "C" NOT NULL,
    imported_at          TEXT NOT NULL
);
CREATE INDEX imported_trials_game ON imported_trials (game, created_at);
CREATE INDEX imported_trials_results ON imported_trials (game, parameter, completion_ticks);

CREATE VIEW analysis_trials AS
    SELECT id, CASE WHEN source = 'ai' THEN 'ai' ELSE 'live' END AS origin, source, status,
           participant_id AS participant, game, variant, parameter, outcome, completion_ticks,
           created_at, controller
      FROM trials
    UNION ALL
    SELECT id, 'imported' AS origin, source, 'imported' AS status, original_participant AS participant,
           game, variant, parameter, 'won' AS outcome, completion_ticks, created_at, NULL::text AS controller
      FROM imported_trials;

CREATE TABLE results_epoch (
    id    BIGINT PRIMARY KEY CHECK (id = 1),
    epoch BIGINT NOT NULL
);
INSERT INTO results_epoch (id, epoch) VALUES (1, 0);

CREATE FUNCTION bump_results_epoch() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
    UPDATE results_epoch SET epoch = epoch + 1 WHERE id = 1;
    RETURN NULL;
END
$$;
CREATE TRIGGER trials_update_epoch AFTER UPDATE ON trials FOR EACH ROW
    WHEN (NOT (OLD.status = 'pending' AND NEW.status IN ('pending', 'verified', 'rejected')))
    EXECUTE FUNCTION bump_results_epoch();
CREATE TRIGGER trials_delete_epoch AFTER DELETE ON trials FOR EACH ROW EXECUTE FUNCTION bump_results_epoch();
CREATE TRIGGER imported_trials_update_epoch AFTER UPDATE ON imported_trials FOR EACH ROW
    EXECUTE FUNCTION bump_results_epoch();
CREATE TRIGGER imported_trials_delete_epoch AFTER DELETE ON imported_trials FOR EACH ROW
    EXECUTE FUNCTION bump_results_epoch();

CREATE TABLE rate_limit_buckets (
    bucket  TEXT PRIMARY KEY NOT NULL,
    tokens  DOUBLE PRECISION NOT NULL,
    at_ms   BIGINT NOT NULL,
    allowed INTEGER NOT NULL
);
