#!/usr/bin/env bash
# Benchmark: the results page and its JSON over 1,000,000 trials of one experiment in SQLite.
#   bench/results-1m.sh [TRIALS]        (default 1000000; needs the sqlite3 CLI)
#   BIN=path/to/swarmcontrol bench/results-1m.sh   (another build, e.g. an older commit's)
# Builds the release server, lets it create a fresh database, fills it with TRIALS won
# "Varying number" trials (N uniform on 1..500, times uniform on 20..353 s, so about 16 %
# fall above the 300 s cutoff) of 250,000 participants, four each at one N (bench/lib/fill.sh), through
# plain SQL, restarts the server on it, times the first
# view (which builds the server's in-memory counts from the database), then 20 requests of
# each URL with curl after 3 warm-ups: the median and the slowest, counting each
# participant's first trial per level (the default) and all of them (trials=all). The date-filtered URL is
# answered by SQL on every request (the in-memory counts keep no dates).
set -euo pipefail
cd "$(dirname "$0")/.."
TRIALS="${1:-1000000}"
source bench/lib/filled.sh
filled_server "$TRIALS"
# One participant for every request (a first visit would add a participant insert).
curl -s -o /dev/null -c "$DIR/jar" "$URL/results"
curl -s -o /dev/null -b "$DIR/jar" -w 'first view (builds the in-memory counts): %{time_total} s\n' "$URL/results/varying-number"
time_url() {
  local path="$1"
  for _ in 1 2 3; do curl -s -o /dev/null -b "$DIR/jar" "$URL$path"; done
  for _ in $(seq 20); do curl -s -o /dev/null -b "$DIR/jar" -w '%{time_total}\n' "$URL$path"; done |
    sort -n | awk -v p="$path" '{t[NR] = $1} END {printf "%-45s median %6.1f ms, slowest %6.1f ms\n", p, 1000 * (t[10] + t[11]) / 2, 1000 * t[NR]}'
}
time_url /results/varying-number
time_url "/results/varying-number?trials=all"
time_url /api/results/varying-number
time_url "/api/results/varying-number?trials=all"
time_url "/api/results/varying-number?cutoff=350"
time_url "/results/varying-number?bins=1,10,100,500"
time_url "/results/varying-number?mine=true"
time_url "/results/varying-number?from=2025-01-01"
time_url "/results/varying-number?from=2025-01-01&to=2025-12-05"
echo "download of all $TRIALS trials as CSV:"
curl -s -b "$DIR/jar" -o "$DIR/all.csv" -w '  %{time_total} s, %{size_download} bytes\n' "$URL/results/varying-number/trials.csv"
