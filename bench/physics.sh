#!/usr/bin/env bash
# Issue 7, benchmark 1: the physics step in Node, side by side (docs/performance.md, "Physics
# step in Node, side by side"). The "Varying number" scene at n = 100, 500, 2,000 and 10,000,
# stepped by box2dweb, planck, rapier's three official JS packages, our core as wasm (with
# and without simd128) and our core natively, in interleaved runs; prints the tables and
# writes target/bench-physics/results.json.
#   bench/physics.sh                 # everything, about an hour on 2 cores
#   ROUNDS=1 NS=100,500 bench/physics.sh   # a quick look
# NS, ROUNDS, TICKS_AT ("N=T,…": fewer ticks at that n, for every engine alike) and
# ROUNDS_AT ("N=R,…") override the defaults below.
source "$(dirname "$0")/../scripts/lib/toolchain.sh"
cd "$REPO_ROOT"

NS="${NS:-100,500,2000,10000}"
ROUNDS="${ROUNDS:-3}"
# box2dweb and planck take about 0.2 s a tick at n = 2,000 and 1.5 to 5 s at n = 10,000
# (rapier ~0.3 s): 3,000 ticks would be hours there, so every engine runs the first 1,000
# ticks at 2,000 and the first 200 ticks, once, at 10,000.
TICKS_AT="${TICKS_AT:-2000=1000,10000=200}"
ROUNDS_AT="${ROUNDS_AT:-10000=1}"
OUT=target/bench-physics
mkdir -p "$OUT/scenes"

ensure_wasm_target
ensure_wasm_bindgen

say "npm ci in bench/physics (box2dweb, planck, rapier's JS packages, pinned by the lock file)"
(cd bench/physics && npm ci --no-audit --no-fund --loglevel=error)

say "Native: the scene export and the native run (tests/examples/bench_physics.rs)"
cargo build --release -q -p swarm-tests --example bench_physics
for n in ${NS//,/ }; do
  target/release/examples/bench_physics --export "$n" > "$OUT/scenes/n$n.json"
done

# Our core to wasm for Node, each build in a target directory of its own (they differ only
# in RUSTFLAGS, which would otherwise rebuild each other's dependencies, and the main
# target/ stays untouched). RUSTFLAGS replaces .cargo/config.toml's rustflags, so the
# scalar build really is without simd128.
wasm_build() {
  local variant="$1" flags="$2"
  say "wasm ($variant): cargo build -p swarm-client --release --target wasm32-unknown-unknown --features bench, RUSTFLAGS=\"$flags\""
  CARGO_TARGET_DIR="$OUT/cargo-$variant" RUSTFLAGS="$flags" \
    cargo build -q -p swarm-client --release --target wasm32-unknown-unknown --features bench
  rm -rf "$OUT/pkg-$variant"
  wasm-bindgen --target nodejs --out-dir "$OUT/pkg-$variant" \
    "$OUT/cargo-$variant/wasm32-unknown-unknown/release/swarm_client.wasm"
}
wasm_build simd "-C target-feature=+simd128"
wasm_build scalar ""

say "Interleaved runs (bench/physics/run.mjs): n = $NS, $ROUNDS rounds; ticks $TICKS_AT; rounds $ROUNDS_AT"
node bench/physics/run.mjs --scenes "$OUT/scenes" --out "$OUT/results.json" \
  --n "$NS" --rounds "$ROUNDS" --ticks "$TICKS_AT" --rounds-at "$ROUNDS_AT"
say "Results: $OUT/results.json"
