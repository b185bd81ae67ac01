# Fills a benchmark's SQLite database with won "Varying number" trials of other participants
# (not the one asking), verified, as the server's replay would leave them: N uniform on
# 1..500 over all participants, times uniform on 20..353 s (about 16 % above the 300 s cutoff), through plain SQL.
# Trial n is participant n mod PARTICIPANTS's (default: a quarter as many participants as
# trials, four trials each), each participant at one N (spread evenly over 1..500), so the
# results' first-trial-per-participant rule (trials=first, the default) counts one trial of
# every four and leaves the others out, as in a study where people play a level again.
# Sourced, not run; needs DB (a database the server has created) and the sqlite3 CLI.
#   fill_won_trials TRIALS [PARTICIPANTS]

fill_won_trials() {
  local trials="$1"
  local participants="${2:-$(( (trials + 3) / 4 ))}"
  echo "filling $trials trials of $participants participants..."
  SECONDS=0
  sqlite3 "$DB" <<SQL
PRAGMA journal_mode = WAL;
PRAGMA synchronous = OFF;
BEGIN;
WITH RECURSIVE p(n) AS (SELECT 0 UNION ALL SELECT n + 1 FROM p WHERE n + 1 < $participants)
INSERT INTO participants (id, created_at, consented_at)
  SELECT printf('00000000-0000-4000-8000-%012d', n), '2026-12-13T00:00:00.000Z', '2026-12-13T00:00:00.000Z'
  FROM p;
WITH RECURSIVE i(n) AS (SELECT 1 UNION ALL SELECT n + 1 FROM i WHERE n < $trials)
-- Each start reported (its trial below is stored), as a submission marks it.
INSERT INTO trial_assignments (trial_id, participant_id, game, variant, parameter, seed, created_at, reported_at)
  SELECT printf('00000000-0000-4000-8000-%012d', n), printf('00000000-0000-4000-8000-%012d', n % $participants), 'varying-number',
         'constant-total-force', CAST(1 + (n % $participants) * 7919 % 500 AS TEXT), n,
         strftime('%Y-%m-%dT%H:%M:%S.000Z', 1765000000 + n * 10, 'unixepoch'),
         strftime('%Y-%m-%dT%H:%M:%S.000Z', 1765000000 + n * 10, 'unixepoch')
  FROM i;
-- Verified, as the server's replay would leave them (the results analyse verified trials).
INSERT INTO trials (id, participant_id, game, variant, parameter, seed, outcome, completion_ticks,
                    input_log, user_agent, source, status, verified_seq, created_at, started_at)
  SELECT trial_id, participant_id, game, variant, parameter, seed, 'won', 1200 + abs(random()) % 20000,
         '[]', NULL, 'live', 'verified', seed, created_at, created_at
  FROM trial_assignments;
COMMIT;
SQL
  echo "filled in ${SECONDS} s ($(du -h "$DB" | cut -f1))"
}
