-- The verifier's hash of a verified trial's final state (swarm_core::Simulation::state_hash,
-- 16 hex digits), kept at verification so a download carries it and `swarmcontrol replay`
-- can check anyone's replay against it bit for bit. NULL for trials verified before it was
-- kept, and for pending and rejected trials.
ALTER TABLE trials ADD COLUMN final_hash TEXT;
