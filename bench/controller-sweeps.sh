#!/usr/bin/env bash
# Reproduces the automatic controller's figures in docs/controller.md: the table (the
# paper's five presets and ours, 30 trials each; again with the original's bugs unfixed),
# the four parameter sweeps of VI+PF+OR (20 trials per level, as the authors' robot sweep),
# and ours: seeds 1-100 beside VI+PF+OR's, and its robots, noise and shape sweeps on the
# same seeds as VI+PF+OR's; the lookahead preset the same way, and on seeds 101-200, which
# it was not tuned on. Each is a CSV, an SVG and a summary in docs/controller/. Every
# trial is simulated ticks from a fixed seed, so a rerun on any machine writes the same
# numbers; only the wall times differ.
# The lab-* entries are the control-law lab (`swarmcontrol lab`, docs/controller.md "The
# control-law lab"): the mean PD gain sweep (the code's 10 s half-period and the 200 frames
# its browser ran), the variance law per W (20 s and the browser's 350 frames) and the three
# hybrids, 10 seeds each, into docs/controller/lab-*.{csv,md,svg} and lab-*-series.csv.
#   bench/controller-sweeps.sh            # everything (about 30 minutes on 2 cores)
#   bench/controller-sweeps.sh table      # any of: table as-coded robots noise damping shape
#                                         #   vi-pf-or-100 ours-100 ours-robots ours-noise ours-shape
#                                         #   lookahead-100 lookahead-101 lookahead-robots
#                                         #   lookahead-noise lookahead-shape
#                                         #   lab-mean lab-mean-recorded lab-variance
#                                         #   lab-variance-recorded lab-hybrid
#   SWARMCONTROL=target/debug/swarmcontrol bench/controller-sweeps.sh lab-mean   # a built binary
#   THREADS=1 bench/controller-sweeps.sh lookahead-100   # sweeps on one core (same numbers)
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="${SWARMCONTROL:-target/release/swarmcontrol}"
[ -n "${SWARMCONTROL:-}" ] || cargo build --release -p swarm-server
OUT=docs/controller
mkdir -p "$OUT"

sweep() {
  local name="$1"; shift
  echo "==> $name: swarmcontrol sweep $*" >&2
  "$BIN" sweep "$@" ${THREADS:+--threads "$THREADS"} --out "$OUT/$name.csv" --svg "$OUT/$name.svg" | tee "$OUT/$name.md"
}

lab() {
  echo "==> swarmcontrol lab $*" >&2
  "$BIN" lab "$@" --seeds 10 --seed 1 --out "$OUT" >/dev/null
}

run() {
  case "$1" in
    table)   sweep table   --preset all --trials 30 --seed 1 ;;
    as-coded) sweep table-as-coded --preset all --trials 30 --seed 1 --as-coded ;;
    robots)  sweep robots  --preset vi-pf-or --trials 20 --seed 1 --robots 20,35,50,75,100,125,150 ;;
    noise)   sweep noise   --preset vi-pf-or --trials 20 --seed 1 --noise 5,25,50,100,200 ;;
    damping) sweep damping --preset vi-pf-or --trials 20 --seed 1 --damping 0.5,1,1.5,2,3 ;;
    shape)   sweep shape   --preset vi-pf-or --trials 20 --seed 1 --shape hexagon,square,short-rect,long-rect,circle,triangle ;;
    vi-pf-or-100) sweep vi-pf-or-100 --preset vi-pf-or --trials 100 --seed 1 ;;
    ours-100)     sweep ours-100     --preset ours --trials 100 --seed 1 ;;
    ours-robots)  sweep ours-robots  --preset ours --trials 20 --seed 1 --robots 20,35,50,75,100,125,150 ;;
    ours-noise)   sweep ours-noise   --preset ours --trials 20 --seed 1 --noise 5,25,50,100,200 ;;
    ours-shape)   sweep ours-shape   --preset ours --trials 20 --seed 1 --shape hexagon,square,short-rect,long-rect,circle,triangle ;;
    lookahead-100)    sweep lookahead-100    --preset lookahead --trials 100 --seed 1 ;;
    lookahead-101)    sweep lookahead-101    --preset lookahead --trials 100 --seed 101 ;;
    lookahead-robots) sweep lookahead-robots --preset lookahead --trials 20 --seed 1 --robots 20,35,50,75,100,125,150 ;;
    lookahead-noise)  sweep lookahead-noise  --preset lookahead --trials 20 --seed 1 --noise 5,25,50,100,200 ;;
    lookahead-shape)  sweep lookahead-shape  --preset lookahead --trials 20 --seed 1 --shape hexagon,square,short-rect,long-rect,circle,triangle ;;
    lab-mean)              lab mean --half-period 600 --steps 4 --every 2 ;;
    lab-mean-recorded)     lab mean --half-period 200 --steps 4 --every 2 --name lab-mean-recorded ;;
    lab-variance)          lab variance --noise 0.5,1,2,5,10 --half-period 1200 --cycles 2 --every 4 ;;
    lab-variance-recorded) lab variance --noise 0.5,1,2,5,10 --half-period 350 --cycles 3 --every 2 --name lab-variance-recorded ;;
    lab-hybrid)
      for v in coded demo paper; do lab hybrid --variant "$v" --half-period 200 --ticks 3600 --every 3; done ;;
    *) echo "unknown sweep $1 (table, as-coded, robots, noise, damping, shape, vi-pf-or-100, ours-100, ours-robots, ours-noise, ours-shape, lookahead-100, lookahead-101, lookahead-robots, lookahead-noise, lookahead-shape, lab-mean, lab-mean-recorded, lab-variance, lab-variance-recorded, lab-hybrid)" >&2; exit 2 ;;
  esac
}

if [ $# -eq 0 ]; then
  for s in table as-coded robots noise damping shape vi-pf-or-100 ours-100 ours-robots ours-noise ours-shape lookahead-100 lookahead-101 lookahead-robots lookahead-noise lookahead-shape lab-mean lab-mean-recorded lab-variance lab-variance-recorded lab-hybrid; do run "$s"; done
else
  for s in "$@"; do run "$s"; done
fi
