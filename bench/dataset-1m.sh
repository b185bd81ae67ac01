#!/usr/bin/env bash
# Benchmark: `/results/varying-number/dataset.zip` (the Psych-DS dataset) over 1,000,000
# trials in SQLite, to show it streams: the server's peak resident memory (VmHWM) before and
# after the download stays about the same, whatever the number of trials.
#   bench/dataset-1m.sh [TRIALS]        (default 1000000; needs the sqlite3 CLI)
#   BIN=path/to/swarmcontrol bench/dataset-1m.sh   (another build)
# Builds the release server, fills a fresh database as bench/results-1m.sh does
# (bench/lib/filled.sh), restarts the server on it, downloads the dataset once with curl and
# checks that the zip opens and holds every trial.
set -euo pipefail
cd "$(dirname "$0")/.."
TRIALS="${1:-1000000}"
source bench/lib/filled.sh
filled_server "$TRIALS"
peak() { awk '/VmHWM/ {printf "%.1f MiB", $2 / 1024}' "/proc/$PID/status"; }
curl -s -o /dev/null -c "$DIR/jar" "$URL/results"
echo "server's peak memory before the download: $(peak)"
curl -s -b "$DIR/jar" -o "$DIR/dataset.zip" -w 'dataset of all trials: %{time_total} s, %{size_download} bytes\n' \
  "$URL/results/varying-number/dataset.zip"
echo "server's peak memory after it: $(peak)"
python3 - "$DIR/dataset.zip" "$TRIALS" <<'PY'
import sys, zipfile
z = zipfile.ZipFile(sys.argv[1])
with z.open("data/study-varyingnumber_data.csv") as f:
    rows = sum(1 for _ in f) - 1
assert rows == int(sys.argv[2]), (rows, sys.argv[2])
print(f"the zip opens: {len(z.namelist())} files, {rows} rows in the data file")
PY
