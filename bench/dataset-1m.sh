#!/usr/bin/env bash
# Benchmark: `/results/varying-number/dataset.zip` (the Psych-DS dataset) over 1,000,000
# trials in SQLite, to show it streams: the server's peak resident memory (VmHWM) during the
# download stays about the same, whatever the number of trials.
#   bench/dataset-1m.sh [TRIALS]        (default 1000000; needs the sqlite3 CLI)
#   BIN=path/to/swarmcontrol bench/dataset-1m.sh   (another build)
# Builds the release server, fills a fresh database as bench/results-1m.sh does
# (bench/lib/filled.sh), restarts the server on it, downloads the dataset once with curl and
# then the plain CSV (`/results/varying-number/trials.csv`), each with the server's peak
# resident memory during it alone, and checks that both hold every trial.
set -euo pipefail
cd "$(dirname "$0")/.."
TRIALS="${1:-1000000}"
source bench/lib/filled.sh
filled_server "$TRIALS"
peak() { awk '/VmHWM/ {printf "%.1f MiB", $2 / 1024}' "/proc/$PID/status"; }
resident() { awk '/VmRSS/ {printf "%.1f MiB", $2 / 1024}' "/proc/$PID/status"; }
# The peak from now on: Linux resets VmHWM to the current resident size (proc(5), clear_refs).
reset_peak() { echo 5 > "/proc/$PID/clear_refs"; }
curl -s -o /dev/null -c "$DIR/jar" "$URL/results"
# The server builds every game's results table in the background at start
# (crate::analysis::cache::warm; seconds and most of the peak over a million trials); the
# game's results page waits for it, so the downloads below are measured on their own.
curl -s -b "$DIR/jar" -o /dev/null -w 'results page, first view: %{time_total} s\n' "$URL/results/varying-number"
echo "server's peak memory after start and the results' tables: $(peak) (resident now $(resident))"
for download in dataset.zip trials.csv; do
  reset_peak
  echo "server's resident memory before the $download download: $(resident)"
  curl -s -b "$DIR/jar" -o "$DIR/$download" \
    -w "$download of all trials: %{time_total} s, %{size_download} bytes, first byte at %{time_starttransfer} s\n" \
    "$URL/results/varying-number/$download"
  echo "server's peak memory during it: $(peak)"
done
rows=$(( $(wc -l < "$DIR/trials.csv") - 1 ))
[ "$rows" = "$TRIALS" ] || { echo "the CSV has $rows rows, not $TRIALS" >&2; exit 1; }
echo "the CSV holds $rows rows"
python3 - "$DIR/dataset.zip" "$TRIALS" <<'PY'
import sys, zipfile
z = zipfile.ZipFile(sys.argv[1])
with z.open("data/study-varyingnumber_data.csv") as f:
    rows = sum(1 for _ in f) - 1
assert rows == int(sys.argv[2]), (rows, sys.argv[2])
print(f"the zip opens: {len(z.namelist())} files, {rows} rows in the data file")
PY
