-- Every started trial accounted for. A participant's level in an experiment is held until a
-- trial at it is won or reaches the time limit (verified), or a day has passed since it was
-- drawn (server/src/trials/holds.rs): reloading no longer draws another level. Each
-- assignment of one hold carries the hold's id (the trial id of the assignment that drew
-- the level) and when it was drawn; the controller's trials (no random assignment) have
-- neither.
ALTER TABLE trial_assignments ADD COLUMN hold_id TEXT;
ALTER TABLE trial_assignments ADD COLUMN held_since TEXT;
CREATE INDEX trial_assignments_hold ON trial_assignments (participant_id, game, variant, created_at) WHERE controller IS NULL;

-- How an abandoned trial ended: 'time-limit', 'idle' (the idle pause nobody came back
-- from) or 'left' (its page went away while it ran: the browser's word, which a replay
-- cannot check). Claimed by the record, confirmed by the replay where it can be; NULL for
-- wins and for records from before end reasons (the replay fills it when it verifies them).
ALTER TABLE trials ADD COLUMN end_reason TEXT CHECK (end_reason IS NULL OR end_reason IN ('time-limit', 'idle', 'left'));
CREATE INDEX trial_assignments_hold_id ON trial_assignments (hold_id) WHERE hold_id IS NOT NULL;
