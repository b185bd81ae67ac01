-- The browser's own report of how smoothly a trial ran (crate::trials::diagnostics):
-- simulated ticks per wall second and frames per second over the running phase. Outside
-- the replayed record and never verified; NULL when the client sent none (older clients,
-- the automatic controller's runs on /watch).
ALTER TABLE trials ADD COLUMN client_ticks_per_second REAL;
ALTER TABLE trials ADD COLUMN client_frames_per_second REAL;
