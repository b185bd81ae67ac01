#!/usr/bin/env bash
# Benchmark: `swarmcontrol replay --measures` over a download of TRIALS trials (default
# 1000, the size of the 2013 site's export), every core.
#   bench/replay-measures.sh [TRIALS]
# The download is made from the 200 honest trials of tests/fixtures/honest-wasm-trials.json
# (every game, as the wasm build played them), taken in turn, as JSON Lines rows a
# server's `/results/trials.jsonl?input_logs=true` would give (no final_hash: verified
# before it was kept, so each row's outcome, time and score are checked). Prints the time.
set -euo pipefail
cd "$(dirname "$0")/.."
TRIALS="${1:-1000}"
source scripts/lib/toolchain.sh
cargo build -q -p swarm-server --release
BIN="${CARGO_TARGET_DIR:-$PWD/target}/release/swarmcontrol"
DIR="$(mktemp -d)"
trap 'rm -rf "$DIR"' EXIT
python3 - "$TRIALS" >"$DIR/trials.jsonl" <<'PY'
import json, sys
records = [json.loads(l) for l in open("tests/fixtures/honest-wasm-trials.json")]
for i in range(int(sys.argv[1])):
    r = records[i % len(records)]
    print(json.dumps({
        "trial_id": f"bench-{i}", "origin": "live", "source": "live", "status": "verified",
        "game": r["game"], "variant": r.get("variant"), "definition_version": None,
        "parameter": r["parameter"], "outcome": r["outcome"], "end_reason": r.get("end_reason"),
        "completion_ticks": r["completion_ticks"], "score": None,
        "controller": "vi-pf-or" if r["game"] == "journal-maze" else None,
        "seed": r["seed"], "final_hash": None, "input_log": r["input"],
    }))
PY
# Wall seconds of a command.
timed() {
  local start end
  start=$(date +%s.%N)
  "$@" 2>/dev/null | tail -1 >&2
  end=$(date +%s.%N)
  printf "%.1f" "$(echo "$end - $start" | bc)"
}
PLAIN=$(timed "$BIN" replay "$DIR/trials.jsonl")
MEASURED=$(timed "$BIN" replay "$DIR/trials.jsonl" --measures "$DIR/measures.csv")
echo "$TRIALS trials on $(nproc) core(s): replayed in $PLAIN s, replayed with measures in $MEASURED s; $(($(wc -l <"$DIR/measures.csv") - 1)) measure rows"
