#!/usr/bin/python3
"""Which features a track file follows, when and for how long: the event tracks against the
simulator's ideal tracks on the same datasets (reports/frontend/track_set.md).

Input, per scene and seed (--case SCENE DATASET EVENTS IDEAL_EVAL):
  DATASET     gpeio simulate folder (tracks_ideal.txt, images.txt, camera.yaml)
  EVENTS      gpeio track --lifecycle folder, evaluated in place with gpeio eval-tracks
              --details (tracks.txt, track_lifecycle.csv, track_errors.csv)
  IDEAL_EVAL  gpeio eval-tracks --details of DATASET/tracks_ideal.txt (track_errors.csv)
Measured per scene (means over its seeds) and track source:
- tracks and their life: released tracks, their duration (first to last observation) p10 /
  p50 / p90, and track-seconds per second of data;
- concurrent tracks: distinct tracks observed in each 0.1 s bin, p10 / p50, the share of bins
  with fewer than 12 (the RANSAC minimum) and the mean of min(n, 80) (the back-end's
  max_landmarks cap; min_track_obs 4 is met by every released track);
- spatial coverage: the share of 0.1 s bins in which each image quadrant holds >= 3 tracks;
- depth: the spread of the tracks' median depths (p10, p90 over tracks, m; depth_m column);
- for the event tracks: the first observation's delay after the previous frame (detection
  happens on frames), and how tracks end (track_lifecycle.csv: all born tracks and the
  released ones, by reason);
- the event tracks' pixel error against track age (age_s of track_errors.csv): RMS per axis of
  the observations within GROSS_PX of the truth, and the share beyond it.

  /usr/bin/python3 reports/report/track_set.py --case shapes W/sim_shapes_101 W/trk_shapes_101 \\
      W/ideal_shapes_101 [--case ...] [--label NAME]
Prints markdown; the first line names the commit of the repository the script runs from.
"""
import argparse
import bisect
import collections
import csv
import os
import sys

from track_error_process import git_describe

BIN_S = 0.1
RANSAC_MIN = 12
MAX_LANDMARKS = 80
GROSS_PX = 3.0
AGE_BINS_S = [0, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 1e9]
ENDS = ["left_image", "low_quality", "diverged", "frame_mismatch", "smoothness", "epipolar",
        "stream_end"]


def fail(msg):
    sys.exit(f"track_set.py: {msg}")


def quantile(xs, q):
    if not xs:
        return float("nan")
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(q * len(xs)))]


def read_tracks(path):
    """{id: [(t_s, u, v)]} of a gpeio track file."""
    if not os.path.isfile(path):
        fail(f"{path}: missing track file")
    tr = collections.defaultdict(list)
    with open(path) as f:
        for n, line in enumerate(f, 1):
            if line.startswith("#") or not line.strip():
                continue
            p = line.split()
            try:
                tr[int(p[1])].append((int(p[0]) * 1e-9, float(p[2]), float(p[3])))
            except (IndexError, ValueError):
                fail(f"{path}:{n}: expected 't_ns feature_id u v', got {line.strip()!r}")
    for v in tr.values():
        v.sort()
    return tr


def read_depths(path):
    """{id: median depth (m)} from a track_errors.csv with the depth_m column."""
    if not os.path.isfile(path):
        fail(f"{path}: missing (gpeio eval-tracks --details)")
    d = collections.defaultdict(list)
    with open(path) as f:
        r = csv.DictReader(f)
        if "depth_m" not in (r.fieldnames or []):
            fail(f"{path}: no depth_m column (written by a gpeio eval-tracks without it)")
        for row in r:
            d[int(row["feature_id"])].append(float(row["depth_m"]))
    return {k: quantile(v, 0.5) for k, v in d.items()}


def age_errors(path, acc):
    """Adds (sum of squared inlier errors, inliers, gross) per age bin of a track_errors.csv."""
    with open(path) as f:
        for row in csv.DictReader(f):
            a = float(row["age_s"])
            e2 = (float(row["u"]) - float(row["u_gt"])) ** 2 + (float(row["v"]) - float(row["v_gt"])) ** 2
            i = min(len(AGE_BINS_S) - 2, max(0, bisect.bisect_right(AGE_BINS_S, a) - 1))
            if e2 > GROSS_PX ** 2:
                acc[i][2] += 1
            else:
                acc[i][0] += e2
                acc[i][1] += 1


def read_size(dataset):
    w = h = None
    path = os.path.join(dataset, "camera.yaml")
    if not os.path.isfile(path):
        fail(f"{path}: missing")
    for line in open(path):
        if "resolution" in line:
            nums = [int(x) for x in line.replace("[", " ").replace("]", " ").replace(",", " ").split()
                    if x.isdigit()]
            if len(nums) >= 2:
                w, h = nums[:2]
    if w is None:
        fail(f"{path}: no 'resolution: [w, h]' line")
    return w, h


def frame_times(dataset):
    path = os.path.join(dataset, "images.txt")
    return [float(l.split()[0]) for l in open(path) if l.strip() and not l.startswith("#")]


def set_stats(tr, depths, w, h, duration):
    durs = [v[-1][0] - v[0][0] for v in tr.values()]
    bins = collections.defaultdict(set)
    quad = collections.defaultdict(lambda: collections.defaultdict(set))
    for k, v in tr.items():
        for t, u, vv in v:
            b = int(t / BIN_S)
            bins[b].add(k)
            quad[b][(u >= w / 2) + 2 * (vv >= h / 2)].add(k)
    nb = max(1, int(round(duration / BIN_S)))
    conc = [len(bins.get(b, ())) for b in range(nb)]
    covered = sum(1 for b in range(nb) if all(len(quad[b][q]) >= 3 for q in range(4))) if quad else 0
    dep = [depths[k] for k in tr if k in depths]
    return {
        "tracks": len(tr),
        "dur10": quantile(durs, 0.1), "dur50": quantile(durs, 0.5), "dur90": quantile(durs, 0.9),
        "trsec": sum(durs) / duration,
        "c10": quantile(conc, 0.1), "c50": quantile(conc, 0.5),
        "few": sum(1 for c in conc if c < RANSAC_MIN) / nb,
        "capped": sum(min(c, MAX_LANDMARKS) for c in conc) / nb,
        "quad": covered / nb,
        "d10": quantile(dep, 0.1), "d90": quantile(dep, 0.9),
    }


def event_extras(events_dir, dataset, tr):
    frames = frame_times(dataset)
    delays = []
    for v in tr.values():
        i = bisect.bisect_right(frames, v[0][0]) - 1
        if i >= 0:
            delays.append((v[0][0] - frames[i]) * 1e3)
    path = os.path.join(events_dir, "track_lifecycle.csv")
    if not os.path.isfile(path):
        fail(f"{path}: missing (gpeio track --lifecycle)")
    ends_all, ends_rel = collections.Counter(), collections.Counter()
    life_unrel = []
    born = 0
    with open(path) as f:
        for row in csv.DictReader(f):
            born += 1
            ends_all[row["end"]] += 1
            if row["released"] == "1":
                ends_rel[row["end"]] += 1
            else:
                life_unrel.append((int(row["last_t_ns"]) - int(row["first_t_ns"])) * 1e-9)
    return {"delay50": quantile(delays, 0.5), "born": born, "ends_all": ends_all,
            "ends_rel": ends_rel, "unrel50": quantile(life_unrel, 0.5)}


def mean_dicts(ds):
    out = {}
    for k in ds[0]:
        if isinstance(ds[0][k], collections.Counter):
            c = collections.Counter()
            for d in ds:
                c.update(d[k])
            out[k] = {e: c[e] / len(ds) for e in c}
        else:
            out[k] = sum(d[k] for d in ds) / len(ds)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--case", nargs=4, action="append", required=True,
                    metavar=("SCENE", "DATASET", "EVENTS", "IDEAL_EVAL"))
    ap.add_argument("--label", default="events", help="name of the event-track column")
    ap.add_argument("--duration", type=float, default=10.0, help="data length, s (10)")
    a = ap.parse_args()
    per = collections.defaultdict(lambda: collections.defaultdict(list))
    extras = collections.defaultdict(list)
    ages = collections.defaultdict(lambda: collections.defaultdict(lambda: [0.0, 0, 0]))
    seeds = collections.Counter()
    for scene, ds, ev, ideal in a.case:
        w, h = read_size(ds)
        seeds[scene] += 1
        tri = read_tracks(os.path.join(ds, "tracks_ideal.txt"))
        per[scene]["ideal"].append(set_stats(tri, read_depths(os.path.join(ideal, "track_errors.csv")),
                                             w, h, a.duration))
        tre = read_tracks(os.path.join(ev, "tracks.txt"))
        per[scene][a.label].append(set_stats(tre, read_depths(os.path.join(ev, "track_errors.csv")),
                                             w, h, a.duration))
        extras[scene].append(event_extras(ev, ds, tre))
        age_errors(os.path.join(ev, "track_errors.csv"), ages[scene])
    print(f"track_set.py at {git_describe()}; bins {BIN_S} s; cases: "
          + ", ".join(f"{s} x{n}" for s, n in sorted(seeds.items())))
    print()
    print("| scene | tracks | released | life p10 / p50 / p90 s | track-s per s | concurrent p10 / p50 "
          "| bins < 12 | mean min(n, 80) | bins all quadrants >= 3 | depth p10 / p90 m |")
    print("|---|---|---:|---|---:|---|---:|---:|---:|---|")
    for scene in sorted(per):
        for src in ["ideal", a.label]:
            m = mean_dicts(per[scene][src])
            print(f"| {scene} | {src} | {m['tracks']:.0f} | {m['dur10']:.2f} / {m['dur50']:.2f} / "
                  f"{m['dur90']:.2f} | {m['trsec']:.1f} | {m['c10']:.1f} / {m['c50']:.1f} | "
                  f"{100 * m['few']:.0f} % | {m['capped']:.1f} | {100 * m['quad']:.0f} % | "
                  f"{m['d10']:.2f} / {m['d90']:.2f} |")
    print()
    print(f"How the {a.label} tracks start and end (per run; ends of all born tracks, in brackets "
          "the released ones):")
    print()
    print("| scene | born | released | first obs after frame p50 ms | unreleased life p50 s | "
          + " | ".join(ENDS) + " |")
    print("|---|---:|---:|---:|---:|" + "---:|" * len(ENDS))
    for scene in sorted(extras):
        m = mean_dicts(extras[scene])
        rel = mean_dicts(per[scene][a.label])["tracks"]
        ends = " | ".join(f"{m['ends_all'].get(e, 0):.0f} ({m['ends_rel'].get(e, 0):.0f})" for e in ENDS)
        print(f"| {scene} | {m['born']:.0f} | {rel:.0f} | {m['delay50']:.1f} | {m['unrel50']:.2f} | {ends} |")

    print()
    print(f"{a.label} tracks: pixel error against track age, RMS per axis (px) of the observations "
          f"within {GROSS_PX} px of the truth / share beyond it (all seeds pooled):")
    print()
    names = [f"{lo:g}-{hi:g} s" if hi < 1e8 else f">= {lo:g} s" for lo, hi in zip(AGE_BINS_S, AGE_BINS_S[1:])]
    print("| scene | " + " | ".join(names) + " |")
    print("|---|" + "---:|" * len(names))
    for scene in sorted(ages):
        cells = []
        for i in range(len(names)):
            sq, n, g = ages[scene][i]
            cells.append(f"{(sq / n / 2) ** 0.5:.2f} / {100 * g / max(1, n + g):.2f} %" if n else "-")
        print(f"| {scene} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
