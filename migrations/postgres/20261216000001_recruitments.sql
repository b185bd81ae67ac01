-- Crowdsourcing (issue 9): the same table, columns and indexes as SQLite's
-- 20261216000001_recruitments.sql (see the comments there); timestamps compared byte-wise.
CREATE TABLE recruitments (
    id             TEXT PRIMARY KEY NOT NULL,
    participant_id TEXT NOT NULL REFERENCES participants (id),
    service        TEXT NOT NULL CHECK (service IN ('prolific', 'mturk')),
    external_id    TEXT NOT NULL CHECK (external_id <> '' AND length(external_id) <= 64),
    study_id       TEXT NOT NULL DEFAULT '' CHECK (length(study_id) <= 64),
    session_id     TEXT NOT NULL DEFAULT '' CHECK (length(session_id) <= 64),
    first_seen_at  TEXT NOT NULL,
    last_seen_at   TEXT COLLATE "C" NOT NULL
);
CREATE UNIQUE INDEX recruitments_key ON recruitments (participant_id, service, external_id, study_id, session_id);
CREATE INDEX recruitments_latest ON recruitments (participant_id, last_seen_at);

ALTER TABLE trial_assignments ADD COLUMN recruitment_id TEXT REFERENCES recruitments (id);
CREATE INDEX trial_assignments_recruitment ON trial_assignments (recruitment_id) WHERE recruitment_id IS NOT NULL;
