# The start of a benchmark on a filled store: the release server (bench/lib/server.sh) on a
# fresh SQLite database in a scratch directory (DIR, removed at exit with the server), filled
# with TRIALS won trials (bench/lib/fill.sh), and started again on it with the rate limits
# off (one client asks hundreds of times a minute). Sets BIN, DIR, DB, PID and URL, and
# `start` (start_server without the limits). Sourced, not run.
#   filled_server TRIALS
source bench/lib/server.sh
source bench/lib/fill.sh

start() { start_server --rate-limit-address 0 --rate-limit-participant 0 "$@"; }

filled_server() {
  release_server
  DIR="$(mktemp -d)"
  trap '[ -z "${PID:-}" ] || kill "$PID" 2>/dev/null || true; rm -rf "$DIR"' EXIT
  DB="$DIR/bench.db"
  start # creates the schema
  stop_server
  fill_won_trials "$1"
  start
}
