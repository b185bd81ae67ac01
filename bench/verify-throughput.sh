#!/usr/bin/env bash
# Replay verification throughput on one core (issue 6's figure): every won fixture verified
# repeatedly natively, as ticks and trials per second.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --release -q -p swarm-tests --example bench_verify
