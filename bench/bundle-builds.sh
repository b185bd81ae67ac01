#!/usr/bin/env bash
# Issue 22: the play bundle's size for each rustc opt-level tried, and what each does to the
# physics tick (docs/performance.md, "Builds tried"). For each LEVEL: the play bundle
# (client without `watch`, as build_wasm_bundle makes static/pkg) raw, gzip -9 and brotli
# -q 11; then the same build with the `bench` feature for Node, timed on the "Varying
# number" scene at n = 500 and 2,000 by bench/physics/run-one.mjs, ROUNDS fresh processes
# each, interleaved across the levels. Each level builds in a target directory of its own
# (target/bundle-builds/LEVEL; the first run compiles rapier once per level, minutes).
#   bench/bundle-builds.sh            # LEVELS="3 s z", ROUNDS=3
#   LEVELS="3 2 s z" ROUNDS=5 bench/bundle-builds.sh
source "$(dirname "$0")/../scripts/lib/toolchain.sh"
cd "$REPO_ROOT"

LEVELS="${LEVELS:-3 s z}"
ROUNDS="${ROUNDS:-3}"
OUT=target/bundle-builds
mkdir -p "$OUT/scenes"
ensure_wasm_target
ensure_wasm_bindgen
ensure_brotli

cargo build --release -q -p swarm-tests --example bench_physics
for n in 500 2000; do
  target/release/examples/bench_physics --export "$n" > "$OUT/scenes/n$n.json"
done

for level in $LEVELS; do
  dir="$OUT/o$level"
  say "opt-level $level: the play bundle and the Node build ($dir)"
  CARGO_PROFILE_RELEASE_OPT_LEVEL="$level" CARGO_TARGET_DIR="$dir" \
    cargo build -q -p swarm-client --release --target wasm32-unknown-unknown --no-default-features
  rm -rf "$dir/web"
  wasm-bindgen --target web --no-typescript --remove-name-section --remove-producers-section \
    --out-dir "$dir/web" "$dir/wasm32-unknown-unknown/release/swarm_client.wasm"
  wasm="$dir/web/swarm_client_bg.wasm"
  echo "$level $(stat -c %s "$wasm") $(gzip -9 -n -c "$wasm" | wc -c) $(brotli -q 11 -c "$wasm" | wc -c)" > "$dir/sizes"
  CARGO_PROFILE_RELEASE_OPT_LEVEL="$level" CARGO_TARGET_DIR="$dir" \
    cargo build -q -p swarm-client --release --target wasm32-unknown-unknown --no-default-features --features bench
  # bench/physics/engines/ours.mjs finds a build by its variant name there.
  rm -rf "target/bench-physics/pkg-o$level"
  wasm-bindgen --target nodejs --out-dir "target/bench-physics/pkg-o$level" \
    "$dir/wasm32-unknown-unknown/release/swarm_client.wasm"
done

say "Ticks: n = 500 (3,000 ticks) and 2,000 (first 1,000), $ROUNDS rounds, interleaved"
results="$OUT/ticks.jsonl"
: > "$results"
for round in $(seq "$ROUNDS"); do
  for n in 500 2000; do
    ticks=$([ "$n" = 2000 ] && echo 1000 || echo 3000)
    for level in $LEVELS; do
      node bench/physics/run-one.mjs "ours:o$level" "$OUT/scenes/n$n.json" "$ticks" | \
        python3 -c "import json,sys; r=json.load(sys.stdin); print(json.dumps({'level':'$level','n':$n,'round':$round,'median_ms':r['median_ms'],'hash':r['hash']}))" >> "$results"
    done
  done
done

python3 - "$OUT" "$LEVELS" <<'PY'
import json, statistics, sys, pathlib
out, levels = pathlib.Path(sys.argv[1]), sys.argv[2].split()
rows = [json.loads(l) for l in (out / "ticks.jsonl").read_text().splitlines()]
def tick(level, n):
    return statistics.median(r["median_ms"] for r in rows if r["level"] == level and r["n"] == n)
hashes = {(r["level"], r["n"]): r["hash"] for r in rows}
print("| opt-level | raw | gzip -9 | brotli -q 11 | tick at 500 (ms) | tick at 2,000 (ms) | same end state as 3 |")
print("|---|---:|---:|---:|---:|---:|---|")
for level in levels:
    _, raw, gz, br = (out / f"o{level}" / "sizes").read_text().split()
    same = all(hashes.get((level, n)) == hashes.get((levels[0], n)) for n in (500, 2000))
    t5, t2 = tick(level, 500), tick(level, 2000)
    rel = lambda t, n: "" if level == levels[0] else f" ({t / tick(levels[0], n):.2f}×)"
    print(f"| {level} | {int(raw)/1000:.1f} KB | {int(gz)/1000:.1f} KB | {int(br)/1000:.1f} KB | {t5:.3f}{rel(t5, 500)} | {t2:.3f}{rel(t2, 2000)} | {'yes' if same else 'NO'} |")
PY
