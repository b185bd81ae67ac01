-- Issue 8: what several servers sharing one store need. PostgreSQL's schema
-- (migrations/postgres) has the same columns from its start.

-- Verification work is claimed: the server verifying a pending trial and until when its
-- claim holds (a lease: the claims of a server that crashed are taken again once it has
-- passed). The claim stays on the row after the verdict, as a record of who verified it.
ALTER TABLE trials ADD COLUMN claimed_by TEXT;
ALTER TABLE trials ADD COLUMN claim_expires_at TEXT;

-- Pending trials are taken in submission order, from an index of the pending ones only
-- (the table's rowid order is SQLite's own; created_at, id means the same on both stores).
DROP INDEX trials_pending;
CREATE INDEX trials_pending ON trials (created_at, id) WHERE status = 'pending';

-- A claim or a verdict changes nothing the results tables hold (they hold verified trials,
-- which a verdict adds by its verified_seq), so only updates of trials that are no longer
-- pending bump the epoch that makes every server rebuild its tables.
DROP TRIGGER trials_update_epoch;
CREATE TRIGGER trials_update_epoch AFTER UPDATE ON trials
WHEN NOT (OLD.status = 'pending' AND NEW.status IN ('pending', 'verified', 'rejected'))
BEGIN
    UPDATE results_epoch SET epoch = epoch + 1 WHERE id = 1;
END;

-- Every seed the server draws for a player is given out once, whichever server draws it
-- (AI trials may choose a world's seed again, to replay it).
CREATE UNIQUE INDEX trial_assignments_drawn_seed ON trial_assignments (seed) WHERE controller IS NULL;

-- Rate limits shared by servers on one PostgreSQL (a token bucket per key, refilled at the
-- limit's rate). A SQLite store is one server's, which keeps its buckets in memory; the
-- table exists on both so the schemas stay the same.
CREATE TABLE rate_limit_buckets (
    bucket  TEXT PRIMARY KEY NOT NULL,
    tokens  DOUBLE PRECISION NOT NULL,
    at_ms   BIGINT NOT NULL,
    allowed INTEGER NOT NULL
);
