#!/usr/bin/python3
"""Each event track's first observation against the truth, per scene (reports/backend/short_tracks.md,
section 5). Reads, per case, the dataset's images.txt (frame times) and a track folder's
`gpeio eval-tracks --details` outputs: track_first_errors.csv (a track's first observation
against the point refined on its later observations alone, and the true image velocity there)
and track_errors.csv (the later observations; a track's first row there is its second
observation). Only tracks whose later observations fit a fixed point (mean error at most
--max-later-err px) are counted: for a track that slides, no point defines the first one's error.
Prints one markdown row per scene and observation (first, second):
  mean (du, dv)   the mean error vector (bias), px
  along / across  its components along and across the true image motion (observation minus
                  truth: > 0 is ahead of the motion); tracks moving slower than 1 px/s are left out
  spread          RMS of the error about the mean, px
  slow            tracks under 10 px/s: count and mean along-motion error
  batch share     the share of the error variance that the detection batches' means hold (a
                  batch: the tracks whose first observation follows the same frame; >= 3 tracks)
With --by-speed N it then prints, per scene and birth speed (the true image speed at the first
observation), the mean along-motion error of each of a track's first N observations (and of its
observations N+1 to 4N, "later") and their mean age, ms. Every observation is scored against the
point refined on the later observations (the first one's truth): track_errors.csv's truth is the
best point of eval-tracks' 0.5 px grid, moved by the refined point's offset from that grid point
at the first observation (the grid point's projection there is extrapolated from the second
observation's truth with the true velocity and snapped to the grid around the first
observation); the along direction is the true motion at the first observation. --first-before S
counts only the tracks whose first observation is before S seconds (those born at a launch).

  /usr/bin/python3 reports/report/track_first_obs.py --case SCENE DATASET TRACK_FOLDER [--case ...] [--by-speed N] [--first-before S]
"""
import argparse
import bisect
import collections
import csv
import math
import os
import sys

SPEED_EDGES = [1, 3, 10, 30, 100, math.inf]  # px/s, birth speed bins of --by-speed
GRID_PX = 0.5  # eval-tracks' grid of candidate first pixels

def frame_times(dataset):
    path = os.path.join(dataset, "images.txt")
    ts = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            ts.append(int(round(float(line.split()[0]) * 1e9)))
    if not ts:
        sys.exit(f"{path}: no frames")
    return ts


def summary(rows):
    """rows: (batch key, du, dv, vu, vv)."""
    n = len(rows)
    mu = sum(r[1] for r in rows) / n
    mv = sum(r[2] for r in rows) / n
    along, across, slow = [], [], []
    for _, du, dv, vu, vv in rows:
        s = math.hypot(vu, vv)
        if s > 1.0:  # direction defined
            along.append((du * vu + dv * vv) / s)
            across.append((-du * vv + dv * vu) / s)
            if s < 10.0:
                slow.append(along[-1])
    spread = math.sqrt(sum((r[1] - mu) ** 2 + (r[2] - mv) ** 2 for r in rows) / n)
    batches = collections.defaultdict(list)
    for r in rows:
        batches[r[0]].append(r)
    tot = between = 0.0
    nb = 0
    for b in batches.values():
        if len(b) < 3:
            continue
        nb += 1
        bu = sum(r[1] for r in b) / len(b)
        bv = sum(r[2] for r in b) / len(b)
        for r in b:
            tot += (r[1] - mu) ** 2 + (r[2] - mv) ** 2
            between += (bu - mu) ** 2 + (bv - mv) ** 2
    mean = lambda v: sum(v) / len(v) if v else float("nan")
    return n, mu, mv, mean(along), mean(across), spread, len(slow), mean(slow), \
        between / tot if tot > 0 else float("nan"), nb


def early_errors(r0, rows):
    """(birth speed px/s, [(k, age s, along px)]) of one track: r0 its track_first_errors row,
    rows its first track_errors rows (observations 2, 3, ...), all against the refined point."""
    t0 = int(r0["t_ns"])
    u0, v0 = float(r0["u"]), float(r0["v"])
    vu, vv = float(r0["vu_gt"]), float(r0["vv_gt"])
    speed = math.hypot(vu, vv)
    du, dv = vu / speed, vv / speed
    out = [(1, 0.0, (u0 - float(r0["u_gt"])) * du + (v0 - float(r0["v_gt"])) * dv)]
    # the grid point's projection at t0, from the second observation's truth
    dt = (int(rows[0]["t_ns"]) - t0) * 1e-9
    gu = float(rows[0]["u_gt"]) - vu * dt
    gv = float(rows[0]["v_gt"]) - vv * dt
    gu = u0 + GRID_PX * round((gu - u0) / GRID_PX)
    gv = v0 + GRID_PX * round((gv - v0) / GRID_PX)
    ou, ov = float(r0["u_gt"]) - gu, float(r0["v_gt"]) - gv
    for k, r in enumerate(rows, start=2):
        eu = float(r["u"]) - float(r["u_gt"]) - ou
        ev = float(r["v"]) - float(r["v_gt"]) - ov
        out.append((k, float(r["age_s"]), eu * du + ev * dv))
    return speed, out


def print_by_speed(early, n):
    cols = [f"obs {k}" for k in range(1, n + 1)] + [f"obs {n + 1}-{4 * n}"]
    print(f"\nAlong-motion error (px; > 0 ahead) and mean age (ms) of a track's first observations, "
          f"by birth speed:\n")
    print("| scene | birth speed px/s | tracks | " + " | ".join(cols) + " |")
    print("|---|---|---:|" + "---|" * len(cols))
    for scene, tracks in early.items():
        for lo, hi in zip(SPEED_EDGES, SPEED_EDGES[1:]):
            sel = [obs for speed, obs in tracks if lo <= speed < hi]
            if not sel:
                continue
            cells = []
            for c in range(n + 1):
                vals = [(age, al) for obs in sel for k, age, al in obs
                        if (k == c + 1 if c < n else k > n)]
                cells.append(f"{sum(v[1] for v in vals) / len(vals):+.3f} ({1e3 * sum(v[0] for v in vals) / len(vals):.0f})"
                             if vals else "-")
            rng = f"{lo:g}-{hi:g}" if hi < math.inf else f">= {lo:g}"
            print(f"| {scene} | {rng} | {len(sel)} | " + " | ".join(cells) + " |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--case", nargs=3, action="append", required=True,
                    metavar=("SCENE", "DATASET", "TRACKS"), help="scene label, dataset, track folder")
    ap.add_argument("--max-later-err", type=float, default=0.5,
                    help="count a track only if its later observations' mean error is at most this, px")
    ap.add_argument("--by-speed", type=int, default=0, metavar="N",
                    help="also the along-motion error of each track's first N observations by birth speed")
    ap.add_argument("--first-before", type=float, default=math.inf, metavar="S",
                    help="count only the tracks whose first observation is before S seconds")
    a = ap.parse_args()
    if a.by_speed < 0:
        sys.exit(f"--by-speed must be >= 0, got {a.by_speed}")
    first = collections.defaultdict(list)
    second = collections.defaultdict(list)
    early = collections.defaultdict(list)  # scene: (birth speed, [(k, age s, along px)])
    for k, (scene, dataset, folder) in enumerate(a.case):
        frames = frame_times(dataset)
        kept = {}
        fr = {}  # --by-speed: feature id -> its track_first_errors row
        path = os.path.join(folder, "track_first_errors.csv")
        if not os.path.exists(path):
            sys.exit(f"{path}: missing (gpeio eval-tracks --details)")
        with open(path) as f:
            for r in csv.DictReader(f):
                if not float(r["later_mean_err_px"]) <= a.max_later_err or \
                        not int(r["t_ns"]) < a.first_before * 1e9:
                    continue
                batch = (k, bisect.bisect_right(frames, int(r["t_ns"])) - 1)
                vel = (float(r["vu_gt"]), float(r["vv_gt"]))
                kept[r["feature_id"]] = (batch, vel)
                first[scene].append((batch, float(r["u"]) - float(r["u_gt"]),
                                     float(r["v"]) - float(r["v_gt"])) + vel)
                if a.by_speed:
                    fr[r["feature_id"]] = r
        later = collections.defaultdict(list)
        with open(os.path.join(folder, "track_errors.csv")) as f:
            for r in csv.DictReader(f):
                if r["feature_id"] in fr and len(later[r["feature_id"]]) < 4 * a.by_speed - 1:
                    later[r["feature_id"]].append(r)
                if r["feature_id"] not in kept:
                    continue
                batch, vel = kept.pop(r["feature_id"])  # the first row of a track only
                second[scene].append((batch, float(r["u"]) - float(r["u_gt"]),
                                      float(r["v"]) - float(r["v_gt"])) + vel)
        for fid, rows in later.items():
            early[scene].append(early_errors(fr[fid], rows))
    print("| scene | obs | tracks | mean (du, dv) px | along / across px | spread px | "
          "slow: n, along px | batch share |")
    print("|---|---|---:|---|---|---:|---|---:|")
    for scene in first:
        for label, rows in (("first", first[scene]), ("second", second[scene])):
            if not rows:
                continue
            n, mu, mv, al, ac, spread, ns, sl, share, nb = summary(rows)
            print(f"| {scene} | {label} | {n} | ({mu:+.3f}, {mv:+.3f}) | {al:+.3f} / {ac:+.3f} | "
                  f"{spread:.3f} | {ns}, {sl:+.2f} | {share:.2f} ({nb}) |")
    if a.by_speed:
        print_by_speed(early, a.by_speed)


if __name__ == "__main__":
    main()
