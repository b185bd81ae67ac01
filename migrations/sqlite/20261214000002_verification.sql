-- Replay verification (issue 6). A submitted trial is 'pending' until the server has
-- re-simulated its input log, then 'verified' (the replay gives the claimed outcome and
-- completion ticks) or 'rejected' with the reason in `rejection_reason`. The queue is the
-- table itself: pending rows found at start are verified then, so a restart loses none.
ALTER TABLE trials ADD COLUMN rejection_reason TEXT;
UPDATE trials SET status = 'pending' WHERE status = 'unverified';
CREATE INDEX trials_pending ON trials (status) WHERE status = 'pending';

-- A confirmation changes nothing the results count (they count every trial not rejected),
-- so it must not make every server rebuild its in-memory tables; any other update still
-- bumps the epoch (a rejection removes a trial from the counts).
DROP TRIGGER trials_update_epoch;
CREATE TRIGGER trials_update_epoch AFTER UPDATE ON trials
WHEN NOT (OLD.status = 'pending' AND NEW.status = 'verified')
BEGIN
    UPDATE results_epoch SET epoch = epoch + 1 WHERE id = 1;
END;
