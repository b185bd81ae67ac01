-- SwarmControl schema, version 1.
--
-- Written to port to PostgreSQL with few edits: ids are UUIDs as TEXT, timestamps are
-- ISO 8601 UTC TEXT ("2026-12-12T17:03:04.123Z", which sorts chronologically), JSON values
-- (parameters, input logs) are TEXT holding JSON, counts are INTEGER/BIGINT.

-- One anonymous person, known only by the random id in their `participant` cookie.
CREATE TABLE participants (
    id           TEXT PRIMARY KEY NOT NULL,
    created_at   TEXT NOT NULL,
    -- NULL until the participant accepts the consent form.
    consented_at TEXT
);

-- A trial the server handed out: the server, not the client, picks the parameter and seed,
-- so a submitted record must match one of these.
CREATE TABLE trial_assignments (
    trial_id       TEXT PRIMARY KEY NOT NULL,
    participant_id TEXT NOT NULL REFERENCES participants (id),
    game           TEXT NOT NULL CHECK (game <> ''),
    -- Always resolved: the game's default variant is stored by name, never as NULL.
    variant        TEXT NOT NULL CHECK (variant <> ''),
    -- JSON: a bare number or a bare string (swarm_core::game::ParameterValue).
    parameter      TEXT NOT NULL,
    -- 2^53 - 1 is swarm_core::rng::MAX_SEED (seeds must survive JavaScript numbers).
    seed           BIGINT NOT NULL CHECK (seed >= 0 AND seed <= 9007199254740991),
    created_at     TEXT NOT NULL
);

CREATE INDEX trial_assignments_participant ON trial_assignments (participant_id);

-- A completed (won or abandoned) trial. Its id is the assignment's trial_id, so an
-- assignment is submitted at most once.
CREATE TABLE trials (
    id               TEXT PRIMARY KEY NOT NULL REFERENCES trial_assignments (trial_id),
    participant_id   TEXT NOT NULL REFERENCES participants (id),
    game             TEXT NOT NULL CHECK (game <> ''),
    variant          TEXT NOT NULL CHECK (variant <> ''),
    parameter        TEXT NOT NULL,
    seed             BIGINT NOT NULL CHECK (seed >= 0 AND seed <= 9007199254740991),
    outcome          TEXT NOT NULL CHECK (outcome IN ('won', 'abandoned')),
    completion_ticks INTEGER NOT NULL CHECK (completion_ticks >= 0),
    -- JSON: the run-length input log (swarm_core::input::InputLog).
    input_log        TEXT NOT NULL,
    -- The browser's User-Agent header (truncated); NULL when the request had none.
    user_agent       TEXT CHECK (user_agent IS NULL OR length(user_agent) <= 512),
    -- Where the row came from: 'live' for this server; imports of old data may add others.
    source           TEXT NOT NULL CHECK (source <> ''),
    -- Replay verification state: 'unverified' until the record has been re-simulated.
    status           TEXT NOT NULL CHECK (status <> ''),
    created_at       TEXT NOT NULL
);

CREATE INDEX trials_game ON trials (game);
CREATE INDEX trials_game_parameter ON trials (game, parameter);
CREATE INDEX trials_participant ON trials (participant_id);
