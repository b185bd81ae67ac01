#!/usr/bin/env bash
# Every performance benchmark of docs/performance.md, one after the other (never two at
# once: on two cores they would measure each other). About 87 minutes on this machine.
#   bench/all.sh
# Each step is also a command of its own (the sections of docs/performance.md say which).
set -euo pipefail
source "$(dirname "$0")/../scripts/lib/toolchain.sh"
cd "$REPO_ROOT"

say "1. The physics step in Node, side by side"
bench/physics.sh
say "2 and 6. Frames in a real browser, page weight and first frame, frames on a slow device"
bench/browser.sh
say "3. Headless AI trials (vi-pf-or, one core)"
cargo build -q --release -p swarm-server
time target/release/swarmcontrol sweep --preset vi-pf-or --trials 10 --seed 1 --threads 1
say "4. Replay verification"
bench/verify-throughput.sh
say "5. The server: submissions (SQLite, then PostgreSQL with one and two servers), results over 1M trials"
bench/server-load.sh
bench/server-load-postgres.sh
bench/results-1m.sh
say "The end screen over 1M trials of others (issue 17)"
bench/end-screen-1m.sh
