#!/usr/bin/python3
"""Whether the depths of a track's neighbours tell boxes' occlusion-edge tracks from the others
(reports/frontend/track_set.md, section 18): an upper bound, from the true depths, for a signal
the back-end could compute from its triangulated landmarks.

For each folder ERR (ERR/track_errors.csv from `gpeio eval-tracks --details --patch-depths 12`:
every later observation's measured pixel u, v, the tracked point's true camera depth depth_m and
its patch's largest depth step patch_depth_step), each observation i gets a neighbour depth step

  nbr_i = max over the observations j of other tracks with |t_j - t_i| <= --window (0.01 s) and
          |px_j - px_i| <= R (the measured pixels) of |z_j - z_i| / min(z_i, z_j)

(0 without such a neighbour), for each R of --radius (12, the tracker's patch half-size, 20 and 40).
The depths are the truth times exp(s n), n ~ N(0, 1) drawn once per track (a triangulated depth's
error persists over the track's life), for each s of --noise (0, 0.1, 0.3; seeded by --seed).
Three signals per observation: nbr itself, its running maximum over the track's observations so
far (causal) and its maximum over the whole track (hindsight). Each is scored by its AUC (as
obs_signal_auc.py: the probability that a positive's value exceeds a negative's, ties 1/2) for
two labels: edge (the track's largest patch_depth_step over its observations, stepmax, >= --step,
0.3: section 16's class) and own step (the observation's own patch_depth_step >= --step). Rows are
pooled over the folders given (one scene's seeds). The first line gives the label shares and the
share of the own-step rows whose step is infinite (a ray of the patch misses the scene: no
landmark can lie on that side). The table also gives the share of
observations with at least one neighbour, nbr's edge AUC among those rows alone (what the
signal is worth where it exists), and the shares of the edge rows and of the other rows whose
running maximum reaches --step (what a weight switched on above that step would mark).

  /usr/bin/python3 reports/report/neighbour_depth_auc.py [--radius 12,20,40] [--noise 0,0.1,0.3] \\
      [--window 0.01] [--step 0.3] [--seed 1] ERR1 [ERR2 ...]
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from obs_signal_auc import auc  # noqa: E402

NEED = ("feature_id", "t_ns", "u", "v", "depth_m", "patch_depth_step")


def fail(msg):
    sys.exit(f"neighbour_depth_auc.py: {msg}")


def floats(text):
    try:
        return [float(x) for x in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text}: expected comma-separated numbers")


def load(err_dir):
    """{column: array} of ERR/track_errors.csv, the rows sorted by time."""
    path = os.path.join(err_dir, "track_errors.csv")
    if not os.path.isfile(path):
        fail(f"{path}: missing")
    with open(path) as f:
        head = f.readline().strip().split(",")
    miss = [c for c in NEED if c not in head]
    if miss:
        fail(f"{path}: no column {', '.join(miss)}")
    try:
        a = np.loadtxt(path, delimiter=",", skiprows=1, usecols=[head.index(c) for c in NEED], ndmin=2)
    except ValueError as e:
        fail(f"{path}: {e}")
    if len(a) == 0:
        fail(f"{path}: no rows")
    if not (a[:, 4] > 0).all():
        fail(f"{path}: line {int(np.argmin(a[:, 4] > 0)) + 2}: depth_m not positive")
    a = a[np.argsort(a[:, 1], kind="stable")]
    return {c: a[:, k] for k, c in enumerate(NEED)}


def neighbour_steps(d, depth, radius, window_s):
    """Per row, the largest relative depth step to another track's row within window_s and radius
    px (0 if none), and whether it has such a neighbour. Rows sorted by time."""
    t, fid = d["t_ns"], d["feature_id"]
    u, v = d["u"], d["v"]
    w = window_s * 1e9
    b = np.floor((t - t[0]) / w).astype(np.int64)  # a neighbour lies in the row's bin or the next ones
    starts = np.searchsorted(b, np.arange(b[-1] + 3))
    step = np.zeros(len(t))
    has = np.zeros(len(t), bool)
    for k in range(b[-1] + 1):
        lo, hi = starts[k], starts[k + 1]
        if lo == hi:
            continue
        c0, c1 = starts[max(k - 1, 0)], starts[k + 2]
        m = (np.abs(t[c0:c1][None, :] - t[lo:hi, None]) <= w) & (fid[c0:c1][None, :] != fid[lo:hi, None])
        m &= np.hypot(u[c0:c1][None, :] - u[lo:hi, None], v[c0:c1][None, :] - v[lo:hi, None]) <= radius
        zi, zj = depth[lo:hi, None], depth[c0:c1][None, :]
        s = np.where(m, np.abs(zi - zj) / np.minimum(zi, zj), 0.0)
        step[lo:hi] = s.max(axis=1)
        has[lo:hi] = m.any(axis=1)
    return step, has


def track_max(fid, x, causal):
    """Per row, the maximum of x over its track's rows up to it (causal) or over all of them. Rows
    sorted by time."""
    order = np.lexsort((np.arange(len(fid)), fid))  # by track, then time
    f, xs = fid[order], x[order]
    out = np.empty(len(x))
    cuts = np.flatnonzero(np.diff(f)) + 1
    for seg in np.split(np.arange(len(f)), cuts):
        out[order[seg]] = np.maximum.accumulate(xs[seg]) if causal else xs[seg].max()
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("errs", nargs="+", help="eval-tracks --details --patch-depths folders")
    ap.add_argument("--radius", type=floats, default=[12.0, 20.0, 40.0], help="R px, comma-separated")
    ap.add_argument("--noise", type=floats, default=[0.0, 0.1, 0.3], help="s, comma-separated")
    ap.add_argument("--window", type=float, default=0.01)
    ap.add_argument("--step", type=float, default=0.3)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    if a.window <= 0 or min(a.radius) <= 0 or min(a.noise) < 0:
        fail("--window and --radius must be positive, --noise not negative")
    rng = np.random.default_rng(a.seed)
    data = [load(e) for e in a.errs]
    edge, own, miss = [], [], []
    for d in data:
        sm = track_max(d["feature_id"], d["patch_depth_step"], causal=False)
        edge.append(sm >= a.step)
        own.append(d["patch_depth_step"] >= a.step)
        miss.append(np.isinf(d["patch_depth_step"]))
    edge, own, miss = np.concatenate(edge), np.concatenate(own), np.concatenate(miss)
    print(f"rows {len(edge)}; edge (stepmax >= {a.step}) {edge.mean():.3f}; own step >= {a.step} {own.mean():.3f} "
          f"(infinite, a ray of the patch misses the scene: {miss[own].mean() if own.any() else 0:.3f} of them); "
          f"window {a.window} s; noise seed {a.seed}")
    print("| R px | depth noise | with a neighbour | nbr: edge | own step | running max: edge | own step "
          "| track max: edge | own step | nbr, rows with a neighbour: edge "
          f"| running max >= {a.step}: edge rows | other rows |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")

    def cell(x, y):
        r = auc(x, y)
        return "-" if math.isnan(r) else f"{r:.3f}"
    for s in a.noise:
        # One factor per track and dataset, drawn in file order of the tracks' ids.
        depths = []
        for d in data:
            ids, inv = np.unique(d["feature_id"], return_inverse=True)
            depths.append(d["depth_m"] * np.exp(s * rng.standard_normal(len(ids)))[inv])
        for r in a.radius:
            nbr, run, whole, has = [], [], [], []
            for d, z in zip(data, depths):
                x, h = neighbour_steps(d, z, r, a.window)
                nbr.append(x)
                has.append(h)
                run.append(track_max(d["feature_id"], x, causal=True))
                whole.append(track_max(d["feature_id"], x, causal=False))
            nbr, run, whole, has = (np.concatenate(q) for q in (nbr, run, whole, has))
            print(f"| {r:g} | {s:g} | {has.mean():.3f} | {cell(nbr, edge)} | {cell(nbr, own)} | {cell(run, edge)} "
                  f"| {cell(run, own)} | {cell(whole, edge)} | {cell(whole, own)} | {cell(nbr[has], edge[has])} "
                  f"| {(run[edge] >= a.step).mean():.3f} | {(run[~edge] >= a.step).mean():.3f} |")


if __name__ == "__main__":
    main()
