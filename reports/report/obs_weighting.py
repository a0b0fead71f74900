#!/usr/bin/python3
"""How consistent is a weighting of a track's correlated observations, per direction of the
information a track carries? The truth is the measured autocorrelation of the event tracker's
error (the table "Autocorrelation of the error within a track" of the report
reports/report/track_error_process.py writes); the weightings are the back-end's candidates.

For a track of D s (0.25, 0.5, 1, 2) observed every d = 1/60 s (the back-end keeps 3 per 50 ms
interval), with S the true correlation of its errors (unit variance; rho(dt) interpolated
linearly in log(dt) between the measured lags, held beyond them, rho(0) = 1; negative
eigenvalues of the interpolated matrix set to 0, the output names where) and W the
information a weighting claims (unit pixel sigma), the weighted least-squares fit of one
direction v of the observations (its mean: v = 1; its slope: v = t - mean; its curvature:
v = t'^2 - mean(t'^2), t' = (t - mean) / D; and the short-time directions the motion between
knots uses: one observation, v = e_k, and the difference of two consecutive ones,
v = e_k - e_{k-1}, k the middle one) has
    claimed variance 1 / (v' W v),  actual variance (v' W S W v) / (v' W v)^2,
and the ratio actual / claimed = v' W S W v / v' W v (1 = consistent, < 1 under-confident).
Weightings (c the correlation share, T the time, s the variance scale on sigma^2):
- rowsum c T: the row-sum model, one variance kappa_i per observation, kappa_i = 1 +
  c (sum_{j < i} exp(-(t_i - t_j) / T) + 1 / (exp(d / T) - 1)) (the earlier ones as they are,
  the later ones as a track observed every d);
- full c T: the model's own covariance (1 - c) I + c exp(-|dt| / T), inverted;
- ar1 T s: an AR(1) chain, covariance s phi^(|dt| / d), phi = exp(-d / T);
- offset B C T: a per-track offset of variance B estimated with the track (its information
  exact, inv(K + B 1 1')) on top of the row sum of the rest, K = diag(kappa_i), kappa_i =
  (1 - B) + C (the row sum's sums above): the back-end's obs_offset_share B, obs_corr_share C,
  obs_corr_time_s T.
Printed: per direction the geometric mean of the ratio over scenes x durations, the score
over the track-long directions (mean |ln ratio| over scenes x durations x mean, slope,
curvature) and the score over all five, one markdown table.

  /usr/bin/python3 reports/report/obs_weighting.py TRACK_ERROR_PROCESS.md \\
      [--rowsum C,T ...] [--full C,T ...] [--ar1 T,S ...] [--offset B,C,T ...]
Without a weighting option: rowsum 0.6,0.2; rowsum 0.2,0.2; full 0.6,0.2; full 0.6,0.5;
ar1 0.2,1; ar1 0.3,1; ar1 0.2,1.17 (sigma 0.26 against 0.24); ar1 0.05,1.
"""
import argparse
import math
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from track_error_process import git_describe  # noqa: E402

SPACING_S = 1 / 60
DURATIONS_S = [0.25, 0.5, 1.0, 2.0]


def read_autocorrelation(path):
    """(lags in s, {scene: rho per lag}) from the first table whose header starts
    `| scene | 2 ms |` in the report."""
    with open(path) as f:
        lines = f.read().splitlines()
    for n, line in enumerate(lines):
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) > 2 and cells[0] == "scene" and re.fullmatch(r"\d+ ms", cells[1]):
            lag_cells = [c for c in cells[1:] if re.fullmatch(r"\d+ ms", c)]
            lags = [float(c.split()[0]) / 1000 for c in lag_cells]
            table = {}
            for row in lines[n + 2:]:
                if not row.startswith("|"):
                    break
                r = [c.strip() for c in row.strip().strip("|").split("|")]
                try:
                    table[r[0]] = [float(x) for x in r[1:1 + len(lags)]]
                except (ValueError, IndexError):
                    sys.exit(f"{path}:{lines.index(row) + 1}: not a row of {len(lags)} correlations: {row}")
            if not table:
                sys.exit(f"{path}:{n + 1}: the autocorrelation table has no rows")
            return lags, table
    sys.exit(f"{path}: no autocorrelation table (a header `| scene | 2 ms | ...`)")


CLIPPED = []  # (scene index, duration) whose interpolated correlation was not positive semi-definite


def true_correlation(lags, rho, dt):
    """The correlation matrix of the lags dt; an interpolated table need not be a valid
    correlation, so its negative eigenvalues are set to 0 (noted in CLIPPED by the caller)."""
    r = np.interp(np.log(np.maximum(dt, 1e-9)), np.log(lags), rho)
    S = np.where(dt == 0, 1.0, r)
    w, V = np.linalg.eigh((S + S.T) / 2)
    if w.min() >= 0:
        return S, False
    return (V * np.maximum(w, 0)) @ V.T, True


def row_sums(c, T, t):
    """Per observation the row sum's correlation sum over the others: the earlier ones as they
    are, the later ones as a track observed every SPACING_S."""
    later = 1 / math.expm1(SPACING_S / T)
    earlier = np.array([np.exp(-(t[i] - t[:i]) / T).sum() for i in range(len(t))])
    return c * (earlier + later)


def information(kind, params, t):
    D = np.abs(t[:, None] - t[None, :])
    if kind == "rowsum":
        c, T = params
        return np.diag(1 / (1 + row_sums(c, T, t)))
    if kind == "offset":
        b, c, T = params
        return np.linalg.inv(np.diag(1 - b + row_sums(c, T, t)) + b)
    if kind == "full":
        c, T = params
        return np.linalg.inv((1 - c) * np.eye(len(t)) + c * np.exp(-D / T))
    T, s = params
    return np.linalg.inv(s * np.exp(-SPACING_S / T) ** (D / SPACING_S))


def ratios(kind, params, lags, table):
    """{direction: [actual / claimed]} over scenes x durations."""
    out = {"mean": [], "slope": [], "curvature": [], "one": [], "difference": []}
    for scene, rho in table.items():
        for dur in DURATIONS_S:
            t = np.arange(int(round(dur / SPACING_S))) * SPACING_S
            S, clipped = true_correlation(lags, rho, np.abs(t[:, None] - t[None, :]))
            if clipped and (scene, dur) not in CLIPPED:
                CLIPPED.append((scene, dur))
            W = information(kind, params, t)
            tc = (t - t.mean()) / dur
            k = len(t) // 2
            one, difference = np.zeros(len(t)), np.zeros(len(t))
            one[k] = difference[k] = 1
            difference[k - 1] = -1
            for name, v in (("mean", np.ones(len(t))), ("slope", tc),
                            ("curvature", tc ** 2 - np.mean(tc ** 2)), ("one", one),
                            ("difference", difference)):
                out[name].append((v @ W @ S @ W @ v) / (v @ W @ v))
    return out


def parse_numbers(count):
    def parse(text):
        try:
            values = tuple(float(x) for x in text.split(","))
        except ValueError:
            values = ()
        if len(values) != count:
            raise argparse.ArgumentTypeError(f"expected {count} numbers separated by commas, got {text!r}")
        return values
    return parse


parse_pair = parse_numbers(2)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("report", help="a report of reports/report/track_error_process.py")
    ap.add_argument("--rowsum", type=parse_pair, action="append", default=[], metavar="C,T")
    ap.add_argument("--full", type=parse_pair, action="append", default=[], metavar="C,T")
    ap.add_argument("--ar1", type=parse_pair, action="append", default=[], metavar="T,S")
    ap.add_argument("--offset", type=parse_numbers(3), action="append", default=[], metavar="B,C,T")
    a = ap.parse_args()
    runs = [("rowsum", p) for p in a.rowsum] + [("full", p) for p in a.full] + \
           [("ar1", p) for p in a.ar1] + [("offset", p) for p in a.offset]
    if not runs:
        runs = [("rowsum", (0.6, 0.2)), ("rowsum", (0.2, 0.2)), ("full", (0.6, 0.2)),
                ("full", (0.6, 0.5)), ("ar1", (0.2, 1.0)), ("ar1", (0.3, 1.0)),
                ("ar1", (0.2, (0.26 / 0.24) ** 2)), ("ar1", (0.05, 1.0))]
    for kind, p in runs:
        text = ",".join(f"{v:g}" for v in p)
        if kind == "ar1" and not (p[0] > 0 and p[1] > 0):
            sys.exit(f"--ar1 {text}: T and S must be positive")
        if kind in ("rowsum", "full") and not (0 <= p[0] < 1 and p[1] > 0):
            sys.exit(f"--{kind} {text}: C must be in [0, 1) and T positive")
        if kind == "offset" and not (p[0] >= 0 and p[1] >= 0 and p[0] + p[1] < 1 and p[2] > 0):
            sys.exit(f"--offset {text}: B and C must be non-negative with B + C below 1, T positive")
    lags, table = read_autocorrelation(a.report)
    print(f"Made by `reports/report/obs_weighting.py` at commit `{git_describe()}` from "
          f"`{os.path.basename(a.report)}` (scenes {', '.join(table)}); tracks of "
          f"{', '.join(f'{d:g}' for d in DURATIONS_S)} s observed every {1000 * SPACING_S:.1f} ms.\n")
    print("| weighting | mean dir | slope | curvature | one observation | consecutive difference "
          "| score, track-long directions | score, all five |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    names = {"rowsum": "row sum, c {:g}, T {:g} s", "full": "full covariance, c {:g}, T {:g} s",
             "ar1": "AR(1), T {:g} s, variance scale {:.3g}",
             "offset": "track offset {:g} + row sum, c {:g}, T {:g} s"}
    for kind, p in runs:
        r = ratios(kind, p, lags, table)
        long_dirs = np.concatenate([np.array(r[k]) for k in ("mean", "slope", "curvature")])
        every = np.concatenate([np.array(v) for v in r.values()])
        gm = " | ".join(f"{math.exp(np.mean(np.log(v))):.2f}" for v in r.values())
        print(f"| {names[kind].format(*p)} | {gm} | {np.mean(np.abs(np.log(long_dirs))):.2f} | "
              f"{np.mean(np.abs(np.log(every))):.2f} |")
    if CLIPPED:
        print("\nThe interpolated correlation was not positive semi-definite (negative eigenvalues "
              "set to 0) for: " + ", ".join(f"{sc} {d:g} s" for sc, d in CLIPPED) + ".")


if __name__ == "__main__":
    main()
