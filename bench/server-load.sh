#!/usr/bin/env bash
# Benchmark: trial submissions per second and their latency at 50 and 200 concurrent
# clients, with wrk (Debian's) against the release server on 127.0.0.1.
#   bench/server-load.sh            (DURATION=10 seconds per run; needs wrk and sqlite3)
# Prepares 1,000 participants and PREPARED started trials (of robot positioning) directly in
# a fresh database, then each wrk run submits distinct ones (POST /api/trials with the
# participant's cookie: validation, the assignment check, the insert and its commit, the
# answer). Rate limits are off (the benchmark measures capacity from one address);
# verification is queued as always and runs beside the load on the same two cores. After
# each run: the trials stored, and how long the server took to verify the queue.
set -euo pipefail
cd "$(dirname "$0")/.."
DURATION="${DURATION:-10}"
PREPARED="${PREPARED:-450000}"
TARGET="${CARGO_TARGET_DIR:-$PWD/target}"
command -v wrk >/dev/null || { echo "needs wrk (apt-get install wrk)" >&2; exit 1; }
command -v sqlite3 >/dev/null || { echo "needs sqlite3 (apt-get install sqlite3)" >&2; exit 1; }
cargo build -q -p swarm-server --release
BIN="$TARGET/release/swarmcontrol"
DIR="$(mktemp -d)"
trap '[ -z "${PID:-}" ] || kill "$PID" 2>/dev/null || true; grep -m5 -i "error\|panic" "$DIR/err" >&2 || true; rm -rf "$DIR"' EXIT
DB="$DIR/bench.db"

source bench/lib/server.sh
start() { start_server --rate-limit-address 0 --rate-limit-participant 0 --plausibility-slack-seconds 3155760000 --pending-per-participant 0 --pending-per-address 0 --replay-ticks-per-address 0 "$@"; }

start # creates the schema
stop_server
sqlite3 "$DB" <<SQL
PRAGMA journal_mode = WAL;
BEGIN;
WITH RECURSIVE i(n) AS (SELECT 0 UNION ALL SELECT n + 1 FROM i WHERE n < 999)
INSERT INTO participants (id, created_at, consented_at)
  SELECT printf('00000000-0000-4000-9000-%012d', n), '2026-12-13T00:00:00.000Z', '2026-12-13T00:00:00.000Z' FROM i;
WITH RECURSIVE i(n) AS (SELECT 0 UNION ALL SELECT n + 1 FROM i WHERE n < $PREPARED - 1)
INSERT INTO trial_assignments (trial_id, participant_id, game, variant, parameter, seed, created_at)
  SELECT printf('00000000-0000-4000-8000-%012d', n), printf('00000000-0000-4000-9000-%012d', n % 1000),
         'robot-positioning', 'original', '1', n, '2026-12-13T00:00:00.000Z'
  FROM i;
COMMIT;
SQL
start

pending() { sqlite3 "$DB" "SELECT COUNT(*) FROM trials WHERE status = 'pending'"; }
# Closed loop: each client sends its next submission as soon as it has the answer (the
# server's capacity, and the latency of a saturated server). Then paced: 200 clients that
# each submit every ~40 ms (5,000 a second in all if the server keeps up): the latency at
# that rate.
FIRST=0
run() {
  local clients="$1" pause="$2" label="$3"
  local before after
  before="$(sqlite3 "$DB" 'SELECT COUNT(*) FROM trials')"
  echo "== $label: $clients clients, ${DURATION} s"
  wrk -t2 -c"$clients" -d"${DURATION}s" --latency -s bench/server-load/submit.lua "$URL" \
    -- "$FIRST" "$((PREPARED / 3))" 2 "$pause" | sed -n '/Latency Distribution/,$p'
  after="$(sqlite3 "$DB" 'SELECT COUNT(*) FROM trials')"
  echo "stored: $((after - before)) new trials; pending verification at the end of the run: $(pending)"
  SECONDS=0
  while [[ "$(pending)" != 0 ]]; do sleep 0.2; done
  echo "queue verified ${SECONDS} s after the run"
  FIRST=$((FIRST + PREPARED / 3))
}
run 50 0 "closed loop"
run 200 0 "closed loop"
run 200 "${PAUSE_MS:-38}" "paced, each client every ${PAUSE_MS:-38} ms plus the answer's time"
grep -c ' ERROR ' "$DIR/err" | sed 's/^/server errors logged: /' || true
