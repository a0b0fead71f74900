#!/usr/bin/python3
"""Diagnosis: a track file with its errors replaced, to tell which part of a from-events error
comes from the tracker's error process and which from the track set itself (which points are
tracked, when, for how long). Reads a track file (gpeio tracks v1) and its eval-tracks
--details errors (track_errors.csv) and writes a track file with the same features at the same
times whose pixels are:
  exact  the truth (the projection of the surface point each track follows);
  iid    the truth plus independent N(0, sigma^2) noise per axis;
  bias   the truth plus one N(0, sigma^2) offset per track and axis;
or, keeping the tracked pixels, without some observations:
  drop-obs     the observations whose error is above --threshold px;
  drop-tracks  every track with an observation whose error is above --threshold px.
A track's first observation has no truth in track_errors.csv (it defines the point) and is kept
as tracked. Seeded (--seed), so the same inputs give the same file.

  /usr/bin/python3 reports/report/track_oracle.py --tracks T/tracks.txt --errors T/track_errors.csv \\
      --mode exact --out exact.txt
  gpeio run --dataset D --tracks exact.txt --out R
"""
import argparse
import collections
import csv
import math
import os
import random
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tracks", required=True, help="track file (gpeio tracks v1)")
    ap.add_argument("--errors", required=True, help="its track_errors.csv (gpeio eval-tracks --details)")
    ap.add_argument("--mode", choices=["exact", "iid", "bias", "drop-obs", "drop-tracks"], required=True)
    ap.add_argument("--threshold", type=float, default=3.0, help="px, for the drop modes (3)")
    ap.add_argument("--sigma", type=float, default=0.26, help="px per axis for iid and bias (0.26)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--image-size", type=int, nargs=2, metavar=("W", "H"),
                    help="drop replaced pixels outside this image (gpeio run refuses them); default: keep all")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    if not a.sigma >= 0:
        sys.exit(f"--sigma {a.sigma}: must be >= 0")
    if os.path.exists(a.out):
        sys.exit(f"{a.out} exists")
    truth, bad_obs, bad_tracks = {}, set(), set()
    with open(a.errors) as f:
        for n, r in enumerate(csv.DictReader(f), 2):
            try:
                key = (int(r["feature_id"]), int(r["t_ns"]))
                truth[key] = (float(r["u_gt"]), float(r["v_gt"]))
                err = math.hypot(float(r["u"]) - truth[key][0], float(r["v"]) - truth[key][1])
            except (KeyError, ValueError):
                sys.exit(f"{a.errors}:{n}: bad row")
            if err > a.threshold:
                bad_obs.add(key)
                bad_tracks.add(key[0])
    rng = random.Random(a.seed)
    offsets = collections.defaultdict(lambda: (rng.gauss(0, a.sigma), rng.gauss(0, a.sigma)))
    replaced = kept = outside = 0
    tmp = a.out + ".partial"
    with open(a.tracks) as fin, open(tmp, "w") as fout:
        for n, line in enumerate(fin, 1):
            if line.startswith("#") or not line.strip():
                fout.write(line)
                continue
            p = line.split()
            try:
                t, fid = int(p[0]), int(p[1])
            except (IndexError, ValueError):
                sys.exit(f"{a.tracks}:{n}: bad row")
            if a.mode.startswith("drop"):
                if (fid, t) in bad_obs if a.mode == "drop-obs" else fid in bad_tracks:
                    replaced += 1
                else:
                    fout.write(line)
                    kept += 1
                continue
            g = truth.get((fid, t))
            if g is None:
                fout.write(line)
                kept += 1
                continue
            if a.mode == "exact":
                d = (0.0, 0.0)
            elif a.mode == "iid":
                d = (rng.gauss(0, a.sigma), rng.gauss(0, a.sigma))
            else:
                d = offsets[fid]
            u, v = g[0] + d[0], g[1] + d[1]
            if a.image_size and not (-0.5 <= u < a.image_size[0] - 0.5 and -0.5 <= v < a.image_size[1] - 0.5):
                outside += 1  # the truth of a track at the image edge
                continue
            fout.write(f"{t} {fid} {u:.6f} {v:.6f}\n")
            replaced += 1
    os.replace(tmp, a.out)
    print(f"{a.out}: {replaced} observations {'dropped' if a.mode.startswith('drop') else 'replaced'} ({a.mode}), {kept} kept as tracked, {outside} outside the image dropped")


if __name__ == "__main__":
    main()
