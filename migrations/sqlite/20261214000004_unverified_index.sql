-- The count of a game's trials awaiting verification or rejected, on every results view,
-- must read only those (a handful) and never the game's million verified ones: SQLite uses a
-- partial index only when the query repeats its condition, and cannot derive
-- `status <> 'verified'` from `status IN (...)`, so the index takes the query's own term.
DROP INDEX trials_unverified;
CREATE INDEX trials_unverified ON trials (game, status) WHERE status IN ('pending', 'rejected');
