#!/usr/bin/env bash
# Benchmark: a withdrawal over 1,000,000 trials in SQLite, and what it costs the results.
#   bench/withdrawal-1m.sh [TRIALS]     (default 1000000; needs the sqlite3 CLI)
# Fills the database as bench/results-1m.sh does (bench/lib/fill.sh: four trials per
# participant), times the results page's first view (the in-memory tables built), then
# `swarmcontrol withdraw` of one participant while the server runs, then the next view:
# the withdrawal's deletes bump results_epoch, so that view rebuilds the tables from
# scratch (crate::withdrawal says why a rebuild rather than removing the tallies in place),
# and the view after it is warm again.
set -euo pipefail
cd "$(dirname "$0")/.."
TRIALS="${1:-1000000}"
source bench/lib/filled.sh
filled_server "$TRIALS"
curl -s -o /dev/null -c "$DIR/jar" "$URL/results"
view() { curl -s -o /dev/null -b "$DIR/jar" -w "$1: %{time_total} s\n" "$URL/results/varying-number"; }
view "first view (builds the in-memory tables)"
view "warm view"
SECONDS=0
start_ns=$(date +%s%N)
"$BIN" withdraw --database-url "sqlite://$DB" --participant 00000000-0000-4000-8000-000000000001
echo "withdraw (one participant, 4 trials): $(( ($(date +%s%N) - start_ns) / 1000000 )) ms"
view "view after the withdrawal (rebuilds)"
view "warm view"
