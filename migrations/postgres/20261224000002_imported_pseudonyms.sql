-- The import's own pseudonym for each participant of imported trials, which the downloads
-- publish instead of the original value (crate::analysis::pseudonym): 88 rows of the 2013
-- export carry an MD5 of the player's IP address, which hashing every IPv4 address reverses,
-- so no public answer may repeat it. Random (32 hex digits), drawn once per original value:
-- it links a participant's trials and nothing else. The original stays in imported_trials
-- (part of each row's hash); the unknown values ('', '#NAME?') have no participant and none.
CREATE TABLE imported_participants (
    original  TEXT PRIMARY KEY,
    pseudonym TEXT NOT NULL UNIQUE
);
INSERT INTO imported_participants (original, pseudonym)
    SELECT original_participant, replace(gen_random_uuid()::text, '-', '')
      FROM (SELECT DISTINCT original_participant FROM imported_trials
             WHERE original_participant NOT IN ('', '#NAME?')) d;
