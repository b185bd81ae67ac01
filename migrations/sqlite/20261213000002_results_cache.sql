-- What the results pages need to be fast over a million trials.
--
-- A covering index in the order the results read a game's trials (grouped by parameter,
-- outcome and completion time), so that read needs no sort.
CREATE INDEX trials_results ON trials (game, parameter, outcome, completion_ticks, status);
CREATE INDEX imported_trials_results ON imported_trials (game, parameter, completion_ticks);
-- "Only mine": a participant's trials of one game, whatever the planner thinks of `game`.
CREATE INDEX trials_participant_game ON trials (participant_id, game, outcome, completion_ticks);

-- The servers keep each game's frequency table of completion times in memory, derived from
-- these tables and never the only copy. New rows are picked up by rowid (rowids only grow
-- while nothing is deleted); any other change (an update, a delete) bumps `epoch`, and a
-- server that sees a new epoch rebuilds its tables from scratch.
CREATE TABLE results_epoch (
    id    INTEGER PRIMARY KEY CHECK (id = 1),
    epoch INTEGER NOT NULL
);
INSERT INTO results_epoch (id, epoch) VALUES (1, 0);

CREATE TRIGGER trials_update_epoch AFTER UPDATE ON trials
BEGIN
    UPDATE results_epoch SET epoch = epoch + 1 WHERE id = 1;
END;
CREATE TRIGGER trials_delete_epoch AFTER DELETE ON trials
BEGIN
    UPDATE results_epoch SET epoch = epoch + 1 WHERE id = 1;
END;
CREATE TRIGGER imported_trials_update_epoch AFTER UPDATE ON imported_trials
BEGIN
    UPDATE results_epoch SET epoch = epoch + 1 WHERE id = 1;
END;
CREATE TRIGGER imported_trials_delete_epoch AFTER DELETE ON imported_trials
BEGIN
    UPDATE results_epoch SET epoch = epoch + 1 WHERE id = 1;
END;
