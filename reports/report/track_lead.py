#!/usr/bin/python3
"""What a correction of the emitted positions did, observation by observation (reports/frontend/
track_set.md section 8): two `gpeio eval-tracks --details` track_errors.csv of one dataset, the
base and the corrected tracker, are matched by (feature id, stamp) where both have the same true
position within SAME_POINT_PX (it follows the birth observation, which the correction moves);
the correction is s = corrected - base position. Per scene it prints
the distribution of |s| (median, p90, p99, max), of the angle between s and the true image
motion (central difference over the observations two before and two after), the RMS error
before / after, and the RMS change binned by that angle, by |s|, by the distance to the
image border and by the track's age. Gross errors (above GROSS_PX in either) are left out.

  /usr/bin/python3 reports/report/track_lead.py --case SCENE BASE_FOLDER CORRECTED_FOLDER WIDTH HEIGHT [--case ...]
"""
import argparse
import bisect
import collections
import math
import os
import sys

from track_error_process import git_describe
from track_trail import GROSS_PX, MIN_DT_S, read_tracks

ANGLE_EDGES = [0, 15, 30, 60, 90, 120, 180.01]  # deg between the correction and the motion
MAG_EDGES = [0, 0.1, 0.2, 0.3, 0.5, 1, math.inf]  # px
SAME_POINT_PX = 0.5  # the true positions of a matched pair differ by the birth's correction only
BORDER_EDGES = [0, 12, 24, math.inf]  # px from the nearest image border (half patch 12)
AGE_EDGES = [0, 0.1, 0.5, 1, 2, math.inf]  # s since the track's birth


def q(xs, p):
    return xs[min(len(xs) - 1, int(p * (len(xs) - 1) + 0.5))] if xs else float("nan")


def rms(xs):
    return math.sqrt(sum(x * x for x in xs) / len(xs)) if xs else float("nan")


def pairs(base, corr, width, height):
    """(|s|, angle deg, |e0|, |e1|, border px, age s) per matched observation."""
    b = read_tracks(os.path.join(base, "track_errors.csv"))
    c = read_tracks(os.path.join(corr, "track_errors.csv"))
    out = []
    for fid, obs in b.items():
        cmap = {o[0]: o for o in c.get(fid, [])}
        for i in range(2, len(obs) - 2):
            t, age, ex, ey, ug, vg = obs[i]
            o = cmap.get(t)
            # the true position follows the track's first observation (eval-tracks): same point
            if o is None or math.hypot(o[4] - ug, o[5] - vg) > SAME_POINT_PX:
                continue
            e0, e1 = math.hypot(ex, ey), math.hypot(o[2], o[3])
            if e0 > GROSS_PX or e1 > GROSS_PX:
                continue
            ta, _, _, _, ua, va = obs[i - 2]
            tb, _, _, _, ub, vb = obs[i + 2]
            dt = (tb - ta) * 1e-9
            vx, vy = ub - ua, vb - va
            if dt < MIN_DT_S or math.hypot(vx, vy) <= 0:
                continue
            sx, sy = o[2] + o[4] - ex - ug, o[3] + o[5] - ey - vg
            s = math.hypot(sx, sy)
            ang = math.degrees(math.acos(max(-1, min(1, (sx * vx + sy * vy) / (s * math.hypot(vx, vy)))))) if s > 1e-6 else 0.0
            border = min(ug, vg, width - 1 - ug, height - 1 - vg)
            out.append((s, ang, e0, e1, border, age))
    return out


def binned(rows, col, edges, unit):
    lines = [f"| {unit} | share | RMS before | RMS after | mean |s| |", "|---|---:|---:|---:|---:|"]
    groups = collections.defaultdict(list)
    for r in rows:
        groups[max(0, bisect.bisect_right(edges, r[col]) - 1)].append(r)
    for k in sorted(groups):
        g = groups[k]
        hi = "inf" if math.isinf(edges[k + 1]) else f"{edges[k + 1]:g}"
        lines.append(f"| {edges[k]:g}-{hi} | {len(g) / len(rows):.3f} | {rms([r[2] for r in g]):.3f} | "
                     f"{rms([r[3] for r in g]):.3f} | {sum(r[0] for r in g) / len(g):.3f} |")
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", nargs=5, action="append", required=True,
                    metavar=("SCENE", "BASE", "CORRECTED", "WIDTH", "HEIGHT"))
    a = ap.parse_args()
    rows = collections.defaultdict(list)
    for scene, base, corr, w, h in a.case:
        try:
            width, height = int(w), int(h)
        except ValueError:
            sys.exit(f"track_lead.py: image size {w} x {h} of {corr} is not two integers (px)")
        rows[scene] += pairs(base, corr, width, height)
    print(f"track_lead.py at {git_describe()}\n")
    print("| scene | matched | |s| median | p90 | p99 | max | angle median deg | p90 | share > 90 deg | RMS before | RMS after |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for scene, r in rows.items():
        if not r:
            sys.exit(f"track_lead.py: no matched observation in scene {scene}")
        s = sorted(x[0] for x in r)
        an = sorted(x[1] for x in r)
        print(f"| {scene} | {len(r)} | {q(s, .5):.3f} | {q(s, .9):.3f} | {q(s, .99):.3f} | {s[-1]:.3f} | "
              f"{q(an, .5):.1f} | {q(an, .9):.1f} | {sum(x > 90 for x in an) / len(an):.3f} | "
              f"{rms([x[2] for x in r]):.3f} | {rms([x[3] for x in r]):.3f} |")
    for scene, r in rows.items():
        for col, edges, unit in ((1, ANGLE_EDGES, "angle deg"), (0, MAG_EDGES, "|s| px"), (4, BORDER_EDGES, "border px"),
                                  (5, AGE_EDGES, "age s")):
            print(f"\n{scene}, by {unit}\n")
            print("\n".join(binned(r, col, edges, unit)))


if __name__ == "__main__":
    main()
