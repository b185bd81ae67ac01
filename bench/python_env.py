"""Steps per second through the Python package (docs/performance.md, "The core from
Python"): `env.step` (the Gymnasium boundary: one call, the observation's numpy arrays and
the info's statistics per tick) against the native core on the same scene (`Trial.hold`,
the same compiled core looping in Rust, no Python per tick), at 100 and 500 robots; and
`replay_many` trials per second on 1 and 2 threads. Run with a Python that has the package:
`bench/python.sh` makes one."""

import json
import pathlib
import sys
import time

import swarmcontrol as sc

REPO = pathlib.Path(__file__).resolve().parents[1]
TICKS = int(sys.argv[1]) if len(sys.argv) > 1 else 1200
RIGHT = 2


def best_of(n, f):
    return min(f() for _ in range(n))


def interleaved(n, *fs):
    """The best of `n` runs of each, taken in turn, so a neighbour's load hits all alike."""
    best = [float("inf")] * len(fs)
    for _ in range(n):
        for i, f in enumerate(fs):
            best[i] = min(best[i], f())
    return best


def native(game, robots):
    def once():
        t = game.trial(robots, 1)
        t0 = time.perf_counter()
        t.hold(RIGHT, TICKS)
        return time.perf_counter() - t0

    return once


def through_env(game, robots):
    def once():
        env = game.env(robots, seed=1)
        env.reset()
        t0 = time.perf_counter()
        for _ in range(TICKS):
            env.step(RIGHT)
        return time.perf_counter() - t0

    return once


def replays(records, threads):
    t0 = time.perf_counter()
    answers = sc.replay_many(records, threads=threads)
    took = time.perf_counter() - t0
    assert all(a["verdict"] == "verified" for a in answers)
    return len(records) / took


game = sc.load("varying-number")
print("ticks per run: %d (varying-number, right held, best of 5, interleaved)" % TICKS)
print("robots  native steps/s  env.step steps/s  boundary cost")
for robots in (100, 500):
    n, e = interleaved(5, native(game, robots), through_env(game, robots))
    print("%6d  %14.0f  %16.0f  %12.1f %%" % (robots, TICKS / n, TICKS / e, 100 * (e - n) / n))

fixtures = ["won-varying-number-n30.json", "won-varying-noise-0.json", "won-robot-positioning-n1.json",
            "won-varying-visualization-mean.json", "won-varying-control-attractive.json"]
records = [json.loads((REPO / "tests" / "fixtures" / f).read_text()) for f in fixtures] * 4
for threads in (1, 2):
    print("replay_many, %d thread%s: %.1f trials/s (%d won trials of 5 games)"
          % (threads, "" if threads == 1 else "s", replays(records, threads), len(records)))
