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

  /usr/bin/python3 reports/report/track_first_obs.py --case SCENE DATASET TRACK_FOLDER [--case ...]
"""
import argparse
import bisect
import collections
import csv
import math
import os
import sys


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


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--case", nargs=3, action="append", required=True,
                    metavar=("SCENE", "DATASET", "TRACKS"), help="scene label, dataset, track folder")
    ap.add_argument("--max-later-err", type=float, default=0.5,
                    help="count a track only if its later observations' mean error is at most this, px")
    a = ap.parse_args()
    first = collections.defaultdict(list)
    second = collections.defaultdict(list)
    for k, (scene, dataset, folder) in enumerate(a.case):
        frames = frame_times(dataset)
        kept = {}
        path = os.path.join(folder, "track_first_errors.csv")
        if not os.path.exists(path):
            sys.exit(f"{path}: missing (gpeio eval-tracks --details)")
        with open(path) as f:
            for r in csv.DictReader(f):
                if not float(r["later_mean_err_px"]) <= a.max_later_err:
                    continue
                batch = (k, bisect.bisect_right(frames, int(r["t_ns"])) - 1)
                vel = (float(r["vu_gt"]), float(r["vv_gt"]))
                kept[r["feature_id"]] = (batch, vel)
                first[scene].append((batch, float(r["u"]) - float(r["u_gt"]),
                                     float(r["v"]) - float(r["v_gt"])) + vel)
        with open(os.path.join(folder, "track_errors.csv")) as f:
            for r in csv.DictReader(f):
                if r["feature_id"] not in kept:
                    continue
                batch, vel = kept.pop(r["feature_id"])  # the first row of a track only
                second[scene].append((batch, float(r["u"]) - float(r["u_gt"]),
                                      float(r["v"]) - float(r["v_gt"])) + vel)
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


if __name__ == "__main__":
    main()
