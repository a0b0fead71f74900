#!/usr/bin/python3
"""Along- and cross-motion error of event tracks (reports/frontend/track_set.md): every
observation's error e = (u, v) - (u_gt, v_gt) of `gpeio eval-tracks --details`'s
track_errors.csv is split along the image motion of its true position (central difference over
the observations two before and two after it) and across it (positive along the motion
direction turned by +90 degrees in (u, v)). A negative
along-motion mean is a track that trails the truth. Each track's first and
last two observations (no central difference) and gross errors (above GROSS_PX, a track on
another point) are left out.

  /usr/bin/python3 reports/report/track_trail.py --case SCENE TRACK_FOLDER [DATASET] [--case ...]
TRACK_FOLDER holds track_errors.csv. With DATASET (its images.txt: frame times in s) the
observations are also binned by the time since the last frame before them (the frame check
corrects the positions there). Prints markdown tables per scene (sums over its folders): the
means overall, by image speed and by track age; the first line names the commit of the
repository it runs from.
"""
import argparse
import collections
import bisect
import csv
import math
import os
import sys

from track_error_process import git_describe

GROSS_PX = 3.0
SPEED_EDGES = [0, 20, 50, 100, 200, 400, 800, math.inf]  # px/s
AGE_EDGES = [0, 0.05, 0.1, 0.2, 0.5, 1, 2, math.inf]  # s
PHASE_EDGES = [0, 0.005, 0.01, 0.02, 0.03, 0.04, math.inf]  # s since the last frame
MIN_DT_S = 1e-4  # shortest span of the central difference


def fail(msg):
    sys.exit(f"track_trail.py: {msg}")


def read_tracks(path):
    """{feature id: [(t_ns, age_s, ex, ey, u_gt, v_gt)]}, sorted in time."""
    if not os.path.isfile(path):
        fail(f"{path}: missing")
    tracks = collections.defaultdict(list)
    with open(path, newline="") as f:
        r = csv.DictReader(f)
        need = ["feature_id", "t_ns", "age_s", "u", "v", "u_gt", "v_gt"]
        missing = [k for k in need if k not in (r.fieldnames or [])]
        if missing:
            fail(f"{path}: no column {', '.join(missing)} (needs {', '.join(need)})")
        for line, row in enumerate(r, start=2):
            try:
                vals = [float(row[k]) for k in need[2:]]
                t = int(row["t_ns"])
                fid = int(row["feature_id"])
            except (TypeError, ValueError):
                fail(f"{path}:{line}: not a number in {row}")
            if not all(math.isfinite(x) for x in vals):
                fail(f"{path}:{line}: non-finite value in {row}")
            age, u, v, ug, vg = vals
            tracks[fid].append((t, age, u - ug, v - vg, ug, vg))
    for obs in tracks.values():
        obs.sort()
    return tracks


def read_frames(dataset):
    path = os.path.join(dataset, "images.txt")
    if not os.path.isfile(path):
        fail(f"{path}: missing")
    times = []
    with open(path) as f:
        for line, text in enumerate(f, start=1):
            text = text.strip()
            if not text or text.startswith("#"):
                continue
            try:
                times.append(float(text.split()[0]))
            except ValueError:
                fail(f"{path}:{line}: frame time {text.split()[0]!r} is not a number (s)")
    if any(b < a for a, b in zip(times, times[1:])):
        fail(f"{path}: frame times are not sorted")
    return times


def bin_of(edges, x):
    return max(0, bisect.bisect_right(edges, x) - 1)


class Acc:
    def __init__(self):
        self.n = 0
        self.along = 0.0
        self.cross = 0.0

    def add(self, a, c):
        self.n += 1
        self.along += a
        self.cross += c


def analyse(folder, dataset, acc):
    """Adds the folder's observations to acc[table][bin]."""
    frames = read_frames(dataset) if dataset else None
    for obs in read_tracks(os.path.join(folder, "track_errors.csv")).values():
        for i in range(2, len(obs) - 2):
            t, age, ex, ey, _, _ = obs[i]
            ta, _, _, _, ua, va = obs[i - 2]
            tb, _, _, _, ub, vb = obs[i + 2]
            dt = (tb - ta) * 1e-9
            if dt < MIN_DT_S or math.hypot(ex, ey) > GROSS_PX:
                continue
            vx, vy = (ub - ua) / dt, (vb - va) / dt
            sp = math.hypot(vx, vy)
            if sp <= 0:
                continue
            a = (ex * vx + ey * vy) / sp
            c = (ey * vx - ex * vy) / sp
            acc["all"][0].add(a, c)
            acc["speed"][bin_of(SPEED_EDGES, sp)].add(a, c)
            acc["age"][bin_of(AGE_EDGES, age)].add(a, c)
            if frames:
                k = bisect.bisect_right(frames, t * 1e-9) - 1
                if k >= 0:
                    acc["phase"][bin_of(PHASE_EDGES, t * 1e-9 - frames[k])].add(a, c)


def label(edges, k, unit):
    hi = "" if math.isinf(edges[k + 1]) else f"{edges[k + 1]:g}"
    return f"[{edges[k]:g}, {hi}) {unit}" if hi else f">= {edges[k]:g} {unit}"


def table(title, scenes, accs, edges, key, unit):
    bins = sorted({k for s in scenes for k in accs[s][key]})
    if not bins:
        return
    print(f"\n{title}: along-motion mean error, px (observations)\n")
    print("| scene | " + " | ".join(label(edges, k, unit) for k in bins) + " |")
    print("|---|" + "---|" * len(bins))
    for s in scenes:
        cells = []
        for k in bins:
            a = accs[s][key].get(k)
            cells.append(f"{a.along / a.n:+.3f} ({a.n})" if a and a.n else "-")
        print(f"| {s} | " + " | ".join(cells) + " |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--case", nargs="+", action="append", required=True,
                    metavar="SCENE TRACK_FOLDER [DATASET]")
    args = ap.parse_args()
    accs = collections.OrderedDict()
    for case in args.case:
        if len(case) not in (2, 3):
            fail(f"--case {' '.join(case)}: expected SCENE TRACK_FOLDER [DATASET]")
        scene, folder = case[0], case[1]
        acc = accs.setdefault(scene, collections.defaultdict(lambda: collections.defaultdict(Acc)))
        analyse(folder, case[2] if len(case) == 3 else None, acc)
    scenes = list(accs)
    print(f"track_trail.py at {git_describe()}: error split along / across the true image motion "
          f"(observations with an error below {GROSS_PX:g} px)\n")
    print("| scene | observations | along, px | cross, px |")
    print("|---|---|---|---|")
    for s in scenes:
        a = accs[s]["all"].get(0)
        if a and a.n:
            print(f"| {s} | {a.n} | {a.along / a.n:+.3f} | {a.cross / a.n:+.3f} |")
        else:
            print(f"| {s} | 0 | - | - |")
    table("By image speed", scenes, accs, SPEED_EDGES, "speed", "px/s")
    table("By track age", scenes, accs, AGE_EDGES, "age", "s")
    table("By time since the last frame", scenes, accs, PHASE_EDGES, "phase", "s")


if __name__ == "__main__":
    main()
