# Fills a benchmark's SQLite database with won "Varying number" trials of one participant
# (not the one asking), verified, as the server's replay would leave them: N uniform on
# 1..500, times uniform on 20..353 s (about 16 % above the 300 s cutoff), through plain SQL.
# Sourced, not run; needs DB (a database the server has created) and the sqlite3 CLI.
#   fill_won_trials TRIALS

fill_won_trials() {
  local trials="$1"
  echo "filling $trials trials..."
  SECONDS=0
  sqlite3 "$DB" <<SQL
PRAGMA journal_mode = WAL;
PRAGMA synchronous = OFF;
BEGIN;
INSERT INTO participants (id, created_at, consented_at)
  VALUES ('00000000-0000-4000-8000-000000000000', '2026-12-13T00:00:00.000Z', '2026-12-13T00:00:00.000Z');
WITH RECURSIVE i(n) AS (SELECT 1 UNION ALL SELECT n + 1 FROM i WHERE n < $trials)
-- Each start reported (its trial below is stored), as a submission marks it.
INSERT INTO trial_assignments (trial_id, participant_id, game, variant, parameter, seed, created_at, reported_at)
  SELECT printf('00000000-0000-4000-8000-%012d', n), '00000000-0000-4000-8000-000000000000', 'varying-number',
         'constant-total-force', CAST(1 + abs(random()) % 500 AS TEXT), n,
         strftime('%Y-%m-%dT%H:%M:%S.000Z', 1765000000 + n * 10, 'unixepoch'),
         strftime('%Y-%m-%dT%H:%M:%S.000Z', 1765000000 + n * 10, 'unixepoch')
  FROM i;
-- Verified, as the server's replay would leave them (the results analyse verified trials).
INSERT INTO trials (id, participant_id, game, variant, parameter, seed, outcome, completion_ticks,
                    input_log, user_agent, source, status, verified_seq, created_at)
  SELECT trial_id, participant_id, game, variant, parameter, seed, 'won', 1200 + abs(random()) % 20000,
         '[]', NULL, 'live', 'verified', seed, created_at
  FROM trial_assignments;
COMMIT;
SQL
  echo "filled in ${SECONDS} s ($(du -h "$DB" | cut -f1))"
}
