#!/usr/bin/env bash
# Benchmark (issue 8): trial submissions per second on PostgreSQL with one and with two
# server processes sharing it, with wrk against the release servers on 127.0.0.1; the same
# prepared trials and wrk script as bench/server-load.sh (SQLite), so the figures compare.
#   bench/server-load-postgres.sh     (DURATION=10 seconds per run; needs wrk; installs
#                                      Debian's postgresql if missing, a throwaway cluster)
# Runs: one server, 50 and 200 clients; two servers, 100 clients each at once (two wrk
# processes, one per server: 200 clients in all). Everything on the same two cores:
# PostgreSQL, the servers (each verifying beside the load), wrk.
set -euo pipefail
cd "$(dirname "$0")/.."
DURATION="${DURATION:-10}"
PREPARED="${PREPARED:-450000}"
TARGET="${CARGO_TARGET_DIR:-$PWD/target}"
source scripts/lib/toolchain.sh
source scripts/lib/postgres.sh
command -v wrk >/dev/null || apt_install wrk
cargo build -q -p swarm-server --release
BIN="$TARGET/release/swarmcontrol"
DIR="$(mktemp -d)"
PIDS=()
cleanup() {
  for pid in "${PIDS[@]}"; do kill "$pid" 2>/dev/null || true; done
  grep -h -m5 -i "error\|panic" "$DIR"/err* >&2 || true
  rm -rf "$DIR"
}
trap cleanup EXIT
ensure_postgres
start_postgres_cluster
ADMIN="$SWARM_TEST_POSTGRES_URL"
DB_URL="${ADMIN%/*}/bench"
psql "$ADMIN" -qc "CREATE DATABASE bench TEMPLATE template0 ENCODING 'UTF8' LC_COLLATE 'C' LC_CTYPE 'C'"

# Starts a server on the database; sets URL_<i>.
start() {
  local i="$1"
  shift
  "$BIN" serve --addr 127.0.0.1:0 --database-url "$DB_URL" --static-dir static \
    --rate-limit-address 0 --rate-limit-participant 0 --plausibility-slack-seconds 3155760000 --pending-per-participant 0 --pending-per-address 0 --replay-ticks-per-address 0 "$@" >"$DIR/out$i" 2>"$DIR/err$i" &
  PIDS+=($!)
  for _ in $(seq 100); do
    local url
    url="$(grep -o 'http://[0-9.:]*' "$DIR/out$i" 2>/dev/null || true)"
    if [[ -n "$url" ]]; then
      printf -v "URL_$i" '%s' "$url"
      return
    fi
    sleep 0.1
  done
  echo "server $i did not start" >&2
  cat "$DIR/err$i" >&2
  exit 1
}
stop_all() {
  for pid in "${PIDS[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${PIDS[@]}"; do wait "$pid" 2>/dev/null || true; done
  PIDS=()
}

start 1 # creates the schema
stop_all
psql "$DB_URL" -q <<SQL
BEGIN;
INSERT INTO participants (id, created_at, consented_at)
  SELECT '00000000-0000-4000-9000-' || lpad(n::text, 12, '0'), '2026-12-13T00:00:00.000Z', '2026-12-13T00:00:00.000Z'
  FROM generate_series(0, 999) AS n;
INSERT INTO trial_assignments (trial_id, participant_id, game, variant, parameter, seed, created_at)
  SELECT '00000000-0000-4000-8000-' || lpad(n::text, 12, '0'), '00000000-0000-4000-9000-' || lpad((n % 1000)::text, 12, '0'),
         'robot-positioning', 'original', '1', n, '2026-12-13T00:00:00.000Z'
  FROM generate_series(0, $PREPARED - 1) AS n;
COMMIT;
VACUUM ANALYZE;
SQL

count() { psql "$DB_URL" -tAc "SELECT COUNT(*) FROM trials $1"; }
settle() {
  SECONDS=0
  while [[ "$(count "WHERE status = 'pending'")" != 0 ]]; do sleep 0.2; done
  echo "queue verified ${SECONDS} s after the run"
}
wrk_run() { # URL CLIENTS FIRST COUNT
  wrk -t2 -c"$2" -d"${DURATION}s" --latency -s bench/server-load/submit.lua "$1" -- "$3" "$4" 2 0
}
FIRST=0
SLICE=$((PREPARED / 3))

start 1
for clients in 50 200; do
  before="$(count "")"
  echo "== one server, $clients clients, ${DURATION} s"
  wrk_run "$URL_1" "$clients" "$FIRST" "$SLICE" | sed -n '/Latency Distribution/,$p'
  echo "stored: $(($(count "") - before)) new trials; pending at the end: $(count "WHERE status = 'pending'")"
  settle
  FIRST=$((FIRST + SLICE))
done
start 2
before="$(count "")"
echo "== two servers, 100 clients each, ${DURATION} s"
wrk_run "$URL_1" 100 "$FIRST" "$((SLICE / 2))" >"$DIR/wrk1" &
w1=$!
wrk_run "$URL_2" 100 "$((FIRST + SLICE / 2))" "$((SLICE / 2))" >"$DIR/wrk2" &
w2=$!
wait "$w1" "$w2"
for i in 1 2; do
  echo "-- server $i:"
  sed -n '/Latency Distribution/,$p' "$DIR/wrk$i"
done
echo "stored: $(($(count "") - before)) new trials; pending at the end: $(count "WHERE status = 'pending'")"
settle
psql "$DB_URL" -tAc "SELECT 'verified by ' || claimed_by || ': ' || COUNT(*) FROM trials GROUP BY claimed_by ORDER BY 1"
grep -h -c ' ERROR ' "$DIR"/err* | sed 's/^/server errors logged: /' || true
stop_all
