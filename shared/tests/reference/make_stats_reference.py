#!/usr/bin/env python3
"""Writes shared/tests/data/stats_reference.json: fixed data sets AND the values that
scipy/numpy compute for them, for shared/tests/stats_reference.rs (swarm_core::stats).

How each reference value is produced (every sample with counts is first expanded with
numpy.repeat, so the references are plain computations on the expanded sample):

* Summaries (per group): n = len; mean = numpy.mean; sd = numpy.std(ddof=1) (null when
  n < 2); median, q1, q3 = numpy.percentile(..., [50, 25, 75], method="linear") (numpy's
  default, R type 7); min, max = numpy.min / numpy.max; ci95 = mean -/+
  scipy.stats.t.ppf(0.975, n - 1) * sd / sqrt(n) (null when n < 2).
* One-way ANOVA: F and p = scipy.stats.f_oneway; the table's sums of squares in numpy
  (between = sum n_i (mean_i - grand)^2, within = sum (x - mean_i)^2, total =
  sum (x - grand)^2), df = k - 1, N - k, N - 1, ms = ss / df, eta^2 = between / total.
  Empty groups are dropped first (as swarm_core does). Null when not computable.
* Welch's ANOVA: scipy has no function for it, so the textbook formula (Welch 1951) in
  numpy: w_i = n_i / s_i^2, W = sum w_i, m = sum w_i mean_i / W,
  A = sum w_i (mean_i - m)^2 / (k - 1), T = sum (1 - w_i / W)^2 / (n_i - 1),
  F = A / (1 + 2 (k - 2) T / (k^2 - 1)), df1 = k - 1, df2 = (k^2 - 1) / (3 T),
  p = scipy.stats.f.sf(F, df1, df2); only groups with n >= 2 and s^2 > 0 are used (as
  swarm_core does). Cross-checked against pingouin.welch_anova when pingouin is installed.
* Kruskal-Wallis: H and p = scipy.stats.kruskal (tie-corrected), df = k - 1.
* Polynomial fits: coefficients = numpy.polyfit(x, y, degree) on the expanded points,
  reversed to constant term first; R^2 = 1 - SS_res / SS_tot in numpy (residuals from
  numpy.polyval); eval = numpy.polyval at a few x.
* Chi-square test of independence (contingency tables): rows and columns whose counts are
  all zero are dropped first (as swarm_core does; scipy refuses a table with a zero
  margin), then statistic, p, dof and expected counts = scipy.stats.chi2_contingency(
  table, correction=False), i.e. Pearson's X^2 without the Yates continuity correction
  (scipy would apply Yates to the 2x2 tables with its default correction=True, swarm_core
  never does); the expected counts are written in the shape of the table given, 0 in
  the dropped rows and columns (R_i C_j / N is exactly 0 there); Cramer's V =
  scipy.stats.contingency.association(table, method="cramer", correction=False);
  min_expected and the cells with an expected count below 1 and below 5 in numpy on
  scipy's expected counts, Cochran's rule = none below 1 and at most 20 % below 5 (no
  expected count lies within 1e-9 of 1 or 5, asserted, so float rounding cannot decide).
  Null when fewer than 2 rows or 2 columns remain.

Regenerate (from the repository root):
    python3 -m venv /tmp/statsvenv && /tmp/statsvenv/bin/pip install scipy numpy pingouin
    /tmp/statsvenv/bin/python shared/tests/reference/make_stats_reference.py
The data are drawn from numpy.random.default_rng with fixed seeds, so the file comes out
the same for the same numpy version (the versions used are recorded in the file).
"""

import json
import math
import os
import sys

import numpy as np
import scipy
import scipy.stats as st

try:
    import pingouin
    import pandas as pd
except ImportError:  # the cross-check is optional
    pingouin = None

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "stats_reference.json")


def fnum(x):
    """A float for JSON; non-finite values are not valid JSON and must not occur here."""
    x = float(x)
    assert math.isfinite(x), x
    return x


def expand(group):
    if "values" in group:
        return np.asarray(group["values"], dtype=float)
    vals = np.array([v for v, _ in group["counts"]], dtype=float)
    counts = np.array([c for _, c in group["counts"]], dtype=np.int64)
    return np.repeat(vals, counts)


def summary(x):
    n = len(x)
    if n == 0:
        return None
    mean = np.mean(x)
    q1, median, q3 = np.percentile(x, [25, 50, 75], method="linear")
    out = {
        "n": n,
        "mean": fnum(mean),
        "sd": None,
        "median": fnum(median),
        "q1": fnum(q1),
        "q3": fnum(q3),
        "min": fnum(np.min(x)),
        "max": fnum(np.max(x)),
        "ci95": None,
    }
    if n >= 2:
        sd = np.std(x, ddof=1)
        half = st.t.ppf(0.975, n - 1) * sd / math.sqrt(n)
        out["sd"] = fnum(sd)
        out["ci95"] = [fnum(mean - half), fnum(mean + half)]
    return out


def anova(groups):
    groups = [g for g in groups if len(g) > 0]
    k = len(groups)
    n_total = sum(len(g) for g in groups)
    if k < 2 or n_total - k < 1:
        return None
    allx = np.concatenate(groups)
    grand = np.mean(allx)
    ss_b = sum(len(g) * (np.mean(g) - grand) ** 2 for g in groups)
    ss_w = sum(np.sum((g - np.mean(g)) ** 2) for g in groups)
    ss_t = np.sum((allx - grand) ** 2)
    if ss_w == 0:
        return None  # swarm_core's table for this case is tested in its unit tests
    res = st.f_oneway(*groups)
    df_b, df_w = k - 1, n_total - k
    return {
        "between": {"ss": fnum(ss_b), "df": df_b, "ms": fnum(ss_b / df_b)},
        "within": {"ss": fnum(ss_w), "df": df_w, "ms": fnum(ss_w / df_w)},
        "total_ss": fnum(ss_t),
        "total_df": n_total - 1,
        "f": fnum(res.statistic),
        "p": fnum(res.pvalue),
        "eta_squared": fnum(ss_b / ss_t),
    }


def welch(groups):
    usable = [g for g in groups if len(g) >= 2 and np.var(g, ddof=1) > 0]
    k = len(usable)
    if k < 2:
        return None
    n = np.array([len(g) for g in usable], dtype=float)
    m = np.array([np.mean(g) for g in usable])
    v = np.array([np.var(g, ddof=1) for g in usable])
    w = n / v
    big_w = np.sum(w)
    mw = np.sum(w * m) / big_w
    a = np.sum(w * (m - mw) ** 2) / (k - 1)
    t = np.sum((1 - w / big_w) ** 2 / (n - 1))
    f = a / (1 + 2 * (k - 2) * t / (k * k - 1))
    df1 = k - 1
    df2 = (k * k - 1) / (3 * t)
    p = st.f.sf(f, df1, df2)
    if pingouin is not None:
        frame = pd.DataFrame(
            {"y": np.concatenate(usable), "g": np.repeat(np.arange(k), [len(g) for g in usable])}
        )
        pg = pingouin.welch_anova(data=frame, dv="y", between="g")
        assert math.isclose(pg["F"].iloc[0], f, rel_tol=1e-9), (pg, f)
        assert math.isclose(pg["ddof2"].iloc[0], df2, rel_tol=1e-9), (pg, df2)
        assert math.isclose(pg["p_unc"].iloc[0] if "p_unc" in pg else pg["p-unc"].iloc[0], p, rel_tol=1e-9)
    return {"f": fnum(f), "df1": fnum(df1), "df2": fnum(df2), "p": fnum(p), "groups_used": k}


def kruskal(groups):
    groups = [g for g in groups if len(g) > 0]
    if len(groups) < 2:
        return None
    allx = np.concatenate(groups)
    if np.all(allx == allx[0]):
        return None
    res = st.kruskal(*groups)
    return {"h": fnum(res.statistic), "df": len(groups) - 1, "p": fnum(res.pvalue)}


def r2(values, decimals=2):
    return [round(float(v), decimals) for v in values]


def group_sets():
    sets = []

    rng = np.random.default_rng(1)
    sets.append(
        {
            "name": "unequal_sizes",
            "description": "three groups of 5, 8 and 12 values (2 decimals), moderate effect",
            "groups": [
                {"values": r2(rng.normal(10, 2, 5))},
                {"values": r2(rng.normal(12, 2.5, 8))},
                {"values": r2(rng.normal(11, 1.5, 12))},
            ],
        }
    )

    rng = np.random.default_rng(2)
    sets.append(
        {
            "name": "group_of_one",
            "description": "a group of a single value among groups of 6 and 9 (Welch drops it)",
            "groups": [
                {"values": r2(rng.normal(20, 3, 6))},
                {"values": [27.5]},
                {"values": r2(rng.normal(23, 4, 9))},
            ],
        }
    )

    rng = np.random.default_rng(3)
    sets.append(
        {
            "name": "integer_ties",
            "description": "integer values 1..6 in four groups of 15-40: nearly every value tied",
            "groups": [
                {"values": [float(v) for v in rng.integers(1, 5, 15)]},
                {"values": [float(v) for v in rng.integers(1, 6, 22)]},
                {"values": [float(v) for v in rng.integers(2, 7, 31)]},
                {"values": [float(v) for v in rng.integers(1, 7, 40)]},
            ],
        }
    )

    # Seed chosen so that every test is far from significance (asserted below).
    rng = np.random.default_rng(11)
    sets.append(
        {
            "name": "null",
            "description": "three groups of 30 from the same distribution: large p",
            "groups": [{"values": r2(rng.normal(50, 5, 30))} for _ in range(3)],
        }
    )

    rng = np.random.default_rng(5)
    sets.append(
        {
            "name": "strong",
            "description": "three groups of 60 with means 4 SD apart: p far below 1e-30",
            "groups": [
                {"values": r2(rng.normal(10, 1, 60))},
                {"values": r2(rng.normal(12, 1.2, 60))},
                {"values": r2(rng.normal(14, 0.8, 60))},
            ],
        }
    )

    rng = np.random.default_rng(6)
    sizes = [20, 57, 130, 200]
    medians = [95.0, 80.0, 72.0, 70.0]
    sets.append(
        {
            "name": "completion_times",
            "description": "four conditions of 20, 57, 130 and 200 completion times in seconds "
            "(log-normal, 2 decimals), as on a results page",
            "groups": [
                {"values": r2(m * np.exp(rng.normal(0, 0.35, s)))} for s, m in zip(sizes, medians)
            ],
        }
    )

    # Completion times in whole ticks (1/60 s) with large counts: about a million trials,
    # given as (value, count) so the Rust side never sees them expanded.
    rng = np.random.default_rng(7)
    groups = []
    for mean_ticks, total in [(3600, 250_000), (3601.5, 400_000), (3599, 350_000)]:
        ticks = np.round(rng.normal(mean_ticks, 300, total)).astype(np.int64)
        vals, counts = np.unique(ticks, return_counts=True)
        groups.append({"counts": [[float(v) / 60.0, int(c)] for v, c in zip(vals, counts)]})
    sets.append(
        {
            "name": "ticks_million",
            "description": "a million completion times in whole ticks (1/60 s) as value counts, three groups",
            "groups": groups,
        }
    )

    sets.append(
        {
            "name": "with_empty_group",
            "description": "an empty group (ignored) beside two small groups with ties",
            "groups": [
                {"values": [3.0, 4.0, 4.0, 5.0]},
                {"values": []},
                {"values": [5.0, 6.0, 6.0, 6.0, 8.0]},
            ],
        }
    )

    for s in sets:
        xs = [expand(g) for g in s["groups"]]
        s["summaries"] = [summary(x) for x in xs]
        s["anova"] = anova(xs)
        s["welch"] = welch(xs)
        s["kruskal"] = kruskal(xs)

    null = next(s for s in sets if s["name"] == "null")
    assert null["anova"]["p"] > 0.3 and null["welch"]["p"] > 0.3 and null["kruskal"]["p"] > 0.3, null
    strong = next(s for s in sets if s["name"] == "strong")
    assert strong["anova"]["p"] < 1e-30 and strong["kruskal"]["p"] < 1e-20, strong
    return sets


def fits(points, degrees, eval_at):
    x = np.repeat([p[0] for p in points], [p[2] for p in points]).astype(float)
    y = np.repeat([p[1] for p in points], [p[2] for p in points]).astype(float)
    out = []
    for d in degrees:
        coef = np.polyfit(x, y, d)
        resid = y - np.polyval(coef, x)
        ss_res = np.sum(resid**2)
        ss_tot = np.sum((y - np.mean(y)) ** 2)
        out.append(
            {
                "degree": d,
                "coefficients": [fnum(c) for c in coef[::-1]],
                "r_squared": fnum(1 - ss_res / ss_tot),
                "n": len(x),
                "eval": [[fnum(e), fnum(np.polyval(coef, e))] for e in eval_at],
            }
        )
    return out


def trend_sets():
    sets = []

    # Completion time against the number of robots, 1..500, one point per trial.
    rng = np.random.default_rng(21)
    robots = [1, 2, 5, 10, 20, 50, 100, 200, 300, 400, 500]
    pts = []
    for r in robots:
        for _ in range(int(rng.integers(3, 8))):
            t = 30 + 0.12 * r + 0.0003 * r * r + rng.normal(0, 8)
            pts.append([float(r), round(float(t), 2), 1])
    sets.append({"name": "robots_1_500", "description": "time vs robot count 1..500, one trial per point", "points": pts})

    # Ticks-valued times with counts: many trials share an (x, y).
    rng = np.random.default_rng(22)
    pts = {}
    for r in [1, 10, 50, 100, 250, 500]:
        for _ in range(400):
            ticks = int(round(60 * (40 + 0.05 * r - 0.00004 * r * r) + rng.normal(0, 120)))
            key = (float(r), ticks / 60.0)
            pts[key] = pts.get(key, 0) + 1
    pts = [[x, y, c] for (x, y), c in sorted(pts.items())]
    sets.append({"name": "tick_counts", "description": "tick-valued times with counts, 2400 trials", "points": pts})

    # Noise level (0..1) as x: small x values, a curved response.
    rng = np.random.default_rng(23)
    pts = []
    for noise in np.linspace(0, 1, 11):
        for _ in range(5):
            t = 60 - 20 * noise + 45 * noise * noise + rng.normal(0, 3)
            pts.append([round(float(noise), 2), round(float(t), 2), int(rng.integers(1, 4))])
    sets.append({"name": "noise_0_1", "description": "time vs noise 0..1, counts 1..3", "points": pts})

    for s in sets:
        xs = sorted({p[0] for p in s["points"]})
        eval_at = [xs[0], xs[len(xs) // 2], xs[-1], (xs[0] + xs[-1]) / 2]
        s["fits"] = fits(s["points"], [1, 2], eval_at)
    return sets


def chi_square(table):
    obs = np.asarray(table, dtype=np.int64)
    keep_rows = obs.sum(axis=1) > 0
    keep_cols = obs.sum(axis=0) > 0
    out = {
        "rows": int(np.sum(keep_rows)),
        "columns": int(np.sum(keep_cols)),
        "dropped_rows": [int(i) for i in np.flatnonzero(~keep_rows)],
        "dropped_columns": [int(j) for j in np.flatnonzero(~keep_cols)],
        "result": None,
    }
    if out["rows"] < 2 or out["columns"] < 2:
        return out
    tested = obs[keep_rows][:, keep_cols]
    res = st.chi2_contingency(tested, correction=False)
    exp = res.expected_freq
    assert np.all(np.abs(exp - 1) > 1e-9) and np.all(np.abs(exp - 5) > 1e-9), exp
    expected = np.zeros(obs.shape)
    expected[np.ix_(keep_rows, keep_cols)] = exp
    below_one = int(np.sum(exp < 1))
    below_five = int(np.sum(exp < 5))
    out["result"] = {
        "statistic": fnum(res.statistic),
        "df": int(res.dof),
        "p": fnum(res.pvalue),
        "expected": [[fnum(e) for e in row] for row in expected],
        "min_expected": fnum(np.min(exp)),
        "cells_below_one": below_one,
        "cells_below_five": below_five,
        "cochran_satisfied": below_one == 0 and 5 * below_five <= exp.size,
        "cramers_v": fnum(st.contingency.association(tested, method="cramer", correction=False)),
        "n": int(obs.sum()),
    }
    return out


def contingency_tables():
    tables = [
        {
            "name": "two_by_two",
            "description": "finished / not finished in two level groups",
            "table": [[48, 12], [31, 29]],
        },
        {
            "name": "three_by_two",
            "description": "finished / not finished in three robot-count bins",
            "table": [[45, 5], [38, 12], [30, 25]],
        },
        {
            "name": "five_by_three",
            "description": "won / time limit / left in five robot-count bins",
            "table": [[52, 8, 10], [47, 14, 9], [40, 19, 13], [33, 25, 12], [21, 30, 16]],
        },
        {
            "name": "zero_row_and_column",
            "description": "won / time limit / idle / left / never reported in four level groups, "
            "one group nobody played (zero row) and no trial unreported (zero column); "
            "3 of the 12 tested cells expected below 5 (Cochran's rule broken)",
            "table": [[30, 6, 2, 4, 0], [0, 0, 0, 0, 0], [25, 9, 3, 6, 0], [18, 12, 5, 7, 0]],
        },
        {
            "name": "small_expected",
            "description": "a sparse 4x3 table, one group of a single trial: expected counts "
            "below 1 and most below 5 (Cochran's rule broken)",
            "table": [[3, 1, 0], [2, 4, 1], [0, 2, 5], [0, 1, 0]],
        },
        {
            "name": "few_below_five",
            "description": "a 4x3 table with one column of rare endings: 2 of 12 cells expected "
            "below 5, none below 1 (Cochran's rule holds)",
            "table": [[40, 25, 3], [35, 30, 2], [80, 50, 9], [85, 55, 10]],
        },
        {
            "name": "null",
            "description": "three groups with nearly the same proportions: large p",
            "table": [[50, 30, 20], [52, 28, 21], [49, 31, 19]],
        },
    ]

    # A million trials in four level groups over five endings, a modest effect: p far
    # below 1e-30 but far above the smallest double.
    rng = np.random.default_rng(31)
    probs = np.array([0.70, 0.15, 0.06, 0.06, 0.03])
    shift = np.array([-0.012, 0.006, 0.003, 0.002, 0.001])
    table = []
    for g, total in enumerate([150_000, 250_000, 300_000, 300_000]):
        table.append([int(c) for c in rng.multinomial(total, probs + g * shift)])
    tables.append(
        {
            "name": "million_trials",
            "description": "a million trials in four level groups over five endings, modest effect",
            "table": table,
        }
    )

    tables.append(
        {
            "name": "not_testable",
            "description": "a single non-empty row once the zero row is dropped: no test",
            "table": [[0, 0, 0], [12, 0, 7]],
        }
    )

    for t in tables:
        t["chi_square"] = chi_square(t["table"])

    by_name = {t["name"]: t["chi_square"]["result"] for t in tables}
    assert by_name["null"]["p"] > 0.3, by_name["null"]
    assert 1e-300 < by_name["million_trials"]["p"] < 1e-30, by_name["million_trials"]
    assert not by_name["small_expected"]["cochran_satisfied"] and by_name["small_expected"]["cells_below_one"] > 0
    assert by_name["few_below_five"]["cochran_satisfied"] and by_name["few_below_five"]["cells_below_five"] > 0
    assert by_name["not_testable"] is None
    return tables


def main():
    doc = {
        "generator": "shared/tests/reference/make_stats_reference.py (see its header for how each value is computed)",
        "versions": {
            "python": sys.version.split()[0],
            "numpy": np.__version__,
            "scipy": scipy.__version__,
            "pingouin": pingouin.__version__ if pingouin is not None else None,
        },
        "group_sets": group_sets(),
        "trend_sets": trend_sets(),
        "contingency_tables": contingency_tables(),
    }
    with open(OUT, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    print("wrote", os.path.normpath(OUT))


if __name__ == "__main__":
    main()
