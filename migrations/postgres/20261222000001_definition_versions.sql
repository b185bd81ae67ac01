-- Experiments as data (docs/experiments.md "Versions"): every definition a server has
-- served, by its version (the content hash of its canonical JSON), and the version each
-- trial was assigned and is verified under, so editing a file changes new trials only.
-- Trials from before have no version: they were played under the built-in games, whose files
-- lay out the same scenes bit for bit.
CREATE TABLE experiment_definitions (
    version TEXT PRIMARY KEY,
    game TEXT NOT NULL,
    source TEXT NOT NULL,
    first_served_at TEXT NOT NULL
);
ALTER TABLE trial_assignments ADD COLUMN definition_version TEXT;
ALTER TABLE trials ADD COLUMN definition_version TEXT;
