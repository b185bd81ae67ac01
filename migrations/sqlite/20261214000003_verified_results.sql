-- The results analyse verified trials only (and the imported ones, a labelled source of their
-- own): a trial counts once the server has replayed it, not when it is submitted.
--
-- The servers' in-memory tables of completion times used to pick up new trials by rowid, at
-- insertion. A trial now enters the results at its verification, which happens in another
-- order, so each verified trial gets the next number of `verified_seq` when it is verified
-- (one writer at a time in SQLite, so the numbers are given out in commit order), and the
-- tables read the trials verified since the last number they saw.
ALTER TABLE trials ADD COLUMN verified_seq INTEGER;
UPDATE trials SET verified_seq = rowid WHERE status = 'verified';
CREATE UNIQUE INDEX trials_verified_seq ON trials (verified_seq) WHERE verified_seq IS NOT NULL;

-- The results page says how many of a game's trials await verification or were rejected.
CREATE INDEX trials_unverified ON trials (game, status) WHERE status <> 'verified';

-- A verdict (pending to verified, or pending to rejected) changes nothing already counted: a
-- verified trial arrives through `verified_seq`, a rejected one was never counted. Any other
-- update still makes every server rebuild its tables.
DROP TRIGGER trials_update_epoch;
CREATE TRIGGER trials_update_epoch AFTER UPDATE ON trials
WHEN NOT (OLD.status = 'pending' AND NEW.status IN ('verified', 'rejected'))
BEGIN
    UPDATE results_epoch SET epoch = epoch + 1 WHERE id = 1;
END;
