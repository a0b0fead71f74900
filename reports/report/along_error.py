#!/usr/bin/python3
"""Signed position and velocity errors along the true motion (reports/frontend/track_set.md,
section 11: is a run ahead of or behind the truth along its path, i.e. too fast or too slow?).

For each run folder (gpeio run: trajectory.txt and states.txt, body frame) against a simulator
groundtruth_full.txt (--gt, or the one of the dataset its run.json names), after the first pose's
position and yaw alignment (the estimator's gauge, gauge_decomp.first_pose_posyaw: the world-z
rotation nearest to R_gt R_est^T at the first pose inside the truth's span, as gpeio eval --align
posyaw-first): per pose the position error e = p_est - p_gt and the velocity error
v_est - v_gt projected on the true velocity's direction (poses slower than --min-speed are
skipped), printed per run as the time mean over the poses in [--from, --to] s: position along
(m; > 0: ahead), velocity along (m/s; > 0: too fast), and the mean position error norm (m);
then the mean of the runs.
The ground truth's pose is interpolated as gpeio eval does (cubic Hermite with its velocities
and rates, nees_blocks.interpolate), its velocity linearly.

  /usr/bin/python3 reports/report/along_error.py [--gt D/groundtruth_full.txt] RUN [RUN ...]
"""
import argparse
import json
import math
import os
import sys

import numpy as np

from gauge_decomp import first_pose_posyaw
from nees_blocks import interpolate


def fail(msg):
    sys.exit(f"along_error.py: {msg}")


def load(path, ncols):
    """The numeric rows (first ncols columns) of a text table with '#' comments."""
    if not os.path.isfile(path):
        fail(f"{path}: missing")
    with open(path) as f:
        lines = [(n, line.split()[:ncols]) for n, line in enumerate(f, 1)
                 if line.strip() and not line.startswith("#")]
    rows = []
    for n, p in lines:
        try:
            r = [float(x) for x in p]
        except ValueError:
            fail(f"{path}:{n}: not a number")
        if len(r) < ncols or not all(math.isfinite(x) for x in r):
            fail(f"{path}:{n}: needs {ncols} finite columns")
        rows.append(r)
    if len(rows) < 2:
        fail(f"{path}: fewer than 2 rows")
    a = np.array(rows)
    if np.any(np.diff(a[:, 0]) <= 0):
        fail(f"{path}: times not increasing")
    return a


def along(gt, traj, states, t_from, t_to, min_speed):
    """(mean position error along, mean velocity error along, mean position error norm, poses)."""
    tg = gt[:, 0] * 1e-9
    t = traj[:, 0]
    if len(states) != len(traj) or np.any(np.abs(states[:, 0] - t) > 1e-9):
        fail("states.txt and trajectory.txt have other times")
    inside = (t >= tg[0]) & (t <= tg[-1])
    est, v = traj[inside], states[inside, 1:4]
    t, p = est[:, 0], est[:, 1:4]
    if len(t) < 2:
        fail("fewer than 2 poses inside the ground truth's time span")
    pg = np.array([interpolate(gt, x, True)[1] for x in t])
    vg = np.c_[[np.interp(t, tg, gt[:, c]) for c in (8, 9, 10)]].T
    Rz, t0 = first_pose_posyaw(gt, est)
    pe = p @ Rz.T + t0
    ve = v @ Rz.T
    speed = np.linalg.norm(vg, axis=1)
    keep = (speed >= min_speed) & (t >= t_from) & (t <= t_to)
    if not keep.any():
        return float("nan"), float("nan"), float("nan"), 0
    d = vg[keep] / speed[keep, None]
    ep, ev = pe[keep] - pg[keep], ve[keep] - vg[keep]
    return (float(np.mean(np.sum(ep * d, axis=1))), float(np.mean(np.sum(ev * d, axis=1))),
            float(np.mean(np.linalg.norm(ep, axis=1))), int(keep.sum()))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--gt", help="simulator groundtruth_full.txt (t_ns p q v ...); default: each run's "
                    "dataset's (run.json)")
    ap.add_argument("--from", dest="t_from", type=float, default=-1e300, help="s, first pose time kept")
    ap.add_argument("--to", dest="t_to", type=float, default=1e300, help="s, last pose time kept")
    ap.add_argument("--min-speed", type=float, default=0.1, help="m/s, slower poses skipped (0.1)")
    ap.add_argument("runs", nargs="+", help="gpeio run output folders")
    a = ap.parse_args()
    gts = {}
    print("| run | poses | position along m | velocity along m/s | position error m |")
    print("|---|---:|---:|---:|---:|")
    rows = []
    for r in a.runs:
        g = a.gt or dataset_gt(r)
        if g not in gts:
            gts[g] = load(g, 14)
        traj = load(os.path.join(r, "trajectory.txt"), 8)
        states = load(os.path.join(r, "states.txt"), 4)
        pa, va, pn, n = along(gts[g], traj, states, a.t_from, a.t_to, a.min_speed)
        rows.append((pa, va, pn))
        print(f"| {os.path.basename(os.path.normpath(r))} | {n} | {pa:+.4f} | {va:+.4f} | {pn:.4f} |")
    if len(rows) > 1:
        m = np.nanmean(np.array(rows), axis=0)
        print(f"| mean of {len(rows)} | | {m[0]:+.4f} | {m[1]:+.4f} | {m[2]:.4f} |")


def dataset_gt(run):
    """The groundtruth_full.txt of the dataset the run's run.json names."""
    path = os.path.join(run, "run.json")
    try:
        with open(path) as f:
            d = json.load(f)["dataset"]
    except (OSError, ValueError, KeyError, TypeError):
        fail(f"{path}: no 'dataset' (pass --gt)")
    return os.path.join(d, "groundtruth_full.txt")


if __name__ == "__main__":
    main()
