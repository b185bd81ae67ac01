-- The downloads' order without a sort (issue 32: a million trials download in bounded
-- memory; crate::trials::export): each table's trials of a game in the download's order,
-- stored time then id, so the query reads them in order and merges the two tables as it
-- goes; and each participant's trials of a game and level, where a trial's place among its
-- participant's (participant_trial_index, first_at_level) is counted, one lookup per row
-- instead of a window sorting every trial. trials_played covers what the counting reads (its
-- origin, status and order), so the lookup never reads a trial's row: half the query's
-- time over a million trials.
CREATE INDEX trials_download ON trials (game, created_at, id);
CREATE INDEX imported_trials_download ON imported_trials (game, created_at, id);
CREATE INDEX trials_played ON trials (participant_id, game, variant, parameter, source, status, started_at, created_at, id);
CREATE INDEX imported_trials_played ON imported_trials (original_participant, game, variant, parameter, created_at, id);
