-- Crowdsourcing (issue 9): the participant ids that recruiting services (Prolific, MTurk)
-- pass in the study link, so every trial is attributable to the service's participant and
-- submission. One row per distinct (participant, service, id, study, session) a browser
-- arrived with: the same person may take part in several studies, or several people may
-- share one browser. Absent study and session ids are '' (not NULL), so the unique index
-- counts them as equal on both stores.
CREATE TABLE recruitments (
    id             TEXT PRIMARY KEY NOT NULL,
    participant_id TEXT NOT NULL REFERENCES participants (id),
    service        TEXT NOT NULL CHECK (service IN ('prolific', 'mturk')),
    -- Checked by the server (server/src/recruitment/referral.rs): 1 to 64 of [A-Za-z0-9_-].
    external_id    TEXT NOT NULL CHECK (external_id <> '' AND length(external_id) <= 64),
    study_id       TEXT NOT NULL DEFAULT '' CHECK (length(study_id) <= 64),
    session_id     TEXT NOT NULL DEFAULT '' CHECK (length(session_id) <= 64),
    first_seen_at  TEXT NOT NULL,
    -- A new trial belongs to the participant's recruitment seen last.
    last_seen_at   TEXT NOT NULL
);
CREATE UNIQUE INDEX recruitments_key ON recruitments (participant_id, service, external_id, study_id, session_id);
CREATE INDEX recruitments_latest ON recruitments (participant_id, last_seen_at);

-- The recruitment a trial was started under (NULL: the participant came on their own, or
-- the trial is the automatic controller's).
ALTER TABLE trial_assignments ADD COLUMN recruitment_id TEXT REFERENCES recruitments (id);
CREATE INDEX trial_assignments_recruitment ON trial_assignments (recruitment_id) WHERE recruitment_id IS NOT NULL;
