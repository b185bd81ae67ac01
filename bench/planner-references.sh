#!/usr/bin/env bash
# Regenerates the planner's reference files the results pages draw (references/*.csv):
# `swarmcontrol plan EXPERIMENT --reference` over every level (a large integer domain at
# the pages' default bins, one level in the middle of each) and seeds 1..SEEDS, one thread,
# on the release build.
#   bench/planner-references.sh [SEEDS]
# Budgets: 15 000 candidates per search (the reproducible budget), and a wall-clock cap of
# 60 s per search, so the large swarms (hundreds of robots, which the planner does not win
# within any budget we can afford) stop; the CSV records both, and a level not won says so.
# Takes about 30 minutes on one core shared with other work (2026-12-24). A file computed for an experiment is
# ignored by a server serving another definition version of it: rerun this after changing
# an experiment's file.
set -euo pipefail
cd "$(dirname "$0")/.."
SEEDS="${1:-3}"
source scripts/lib/toolchain.sh
cargo build -q -p swarm-server --release
BIN="${CARGO_TARGET_DIR:-$PWD/target}/release/swarmcontrol"
mkdir -p references
# Varying number under the scaling the 2013 players played (its results page pools the
# variants; the reference names its own).
"$BIN" plan varying-number --variant diameter-force --reference references/varying-number.csv \
  --seeds "$SEEDS" --candidates 15000 --budget 60 --threads 1
# The games it wins at some levels: robot positioning (1–4 robots within the budget) and
# varying control (the global law).
for experiment in robot-positioning varying-control; do
  "$BIN" plan "$experiment" --reference "references/$experiment.csv" \
    --seeds "$SEEDS" --candidates 15000 --budget 60 --threads 1
done
# Foraging: the global law wins within 6 000 candidates (docs/planner.md); the pointer laws
# do not within any budget tried, so the budget stays small and has no wall-clock cap (the
# file is then the same on any machine).
"$BIN" plan foraging --reference references/foraging.csv \
  --seeds "$SEEDS" --candidates 6000 --threads 1
