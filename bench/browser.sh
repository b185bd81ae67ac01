#!/usr/bin/env bash
# Issue 7, benchmarks 2 and 6 in a real browser (docs/performance.md, "Frames in a real
# browser" and "Page weight and first frame"): builds the wasm bundle (with its .br and .gz)
# and the server, installs what is missing (Chromium, brotli and binaryen from Debian,
# playwright-core in tests/e2e), then runs
#   bench/browser-frames.mjs  every view at 500 and 5,000 robots, devicePixelRatio 1 and 2
#   bench/page-weight.mjs     the bundle's sizes (and wasm-opt's), first frames of /play and /watch,
#                             on localhost and over the slow link (issue 22)
#   bench/phone-frames.mjs    each game's heaviest level and /watch at 1x-12x CPU throttling
# and prints their Markdown tables. Takes about 20 minutes on 2 cores. Options after `--`
# go to browser-frames.mjs (e.g. `bench/browser.sh -- --frames 300 --dpr 1`).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../scripts/lib/toolchain.sh"
cd "$REPO_ROOT"

ensure_wasm_target
ensure_wasm_bindgen
ensure_chromium
ensure_e2e_node_modules
build_wasm_bundle
build_bench_bundle
say "Building the server"
cargo build -p swarm-server

frames_args=()
if [ "${1:-}" = "--" ]; then
  shift
  frames_args=("$@")
fi
weight_args=(--runs 5)
if ensure_binaryen; then
  weight_args+=(--wasm-opt)
fi

say "Frames in a real browser (bench/browser-frames.mjs)"
node bench/browser-frames.mjs "${frames_args[@]}"
say "Page weight and first frame (bench/page-weight.mjs)"
node bench/page-weight.mjs "${weight_args[@]}"
node bench/page-weight.mjs --runs 3 --link slow
node bench/page-weight.mjs --runs 3 --link slow --device phone
say "Frames on a slow device (bench/phone-frames.mjs)"
node bench/phone-frames.mjs
