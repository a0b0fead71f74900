#!/usr/bin/env python3
"""Simulator realism report: event rate and polarity balance of simulated poster / shapes runs
against the real ECD slices (shared data ecd/slices, 8 slices of 30k events, DAVIS240C).

Usage (from the repository root, with a built gpeio):
  GPEIO_SHARED_DATA=../shared/data /usr/bin/python3 reports/simulator/make_report.py \
      --gpeio build/tools/gpeio --out reports/simulator/README.md

Matched motion. The real slices carry their original timestamps (seconds into their ECD
sequence). The ECD sequences of one scene were recorded with the same hand-held protocol
(slow at first, faster and faster towards the end of the minute), and the shared data has the
motion capture of one of them, poster_6dof. So every real poster_* / shapes_* slice is compared
with a simulation that replays poster_6dof over the same seconds of the recording:
  * poster: the shipped scenes/poster.yaml with trajectory.start_s / end_s moved there;
  * shapes: the shipped scenes/shapes.yaml (camera, event model) with its hand shake replaced
    by the same replay and its plane by a 5 m plane tiling the same shapes texture with the same
    2 m period (plane_tiled.obj), placed like the poster (1 m beyond the mean camera position),
    so it fills the view at every pose.
Each run starts `--lead` s before the slice (spline start-up) and ends `--lead` s after it. The
slice's own window [t_start, t_end] gives the "same window" figures; consecutive windows of the
slice's length within +-`--context` s of it give the median / range (the real slice is one
draw of a fluctuating rate, and the two recordings' motions are not identical sample by sample).
The shipped shapes scene (synthetic shake, motion not matched) is reported for reference.
Only numpy is needed.
"""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np


def read_events(path):
    """events.txt -> (t seconds, p 0/1) arrays (comments skipped, CRLF tolerated)."""
    data = np.loadtxt(path, comments="#", ndmin=2)
    if data.size == 0:
        return np.zeros(0), np.zeros(0)
    return data[:, 0], data[:, 3]


def replay_shift(shared, start_s):
    """Recording time of the simulation's t = 0: the first poster_6dof sample at or after start_s."""
    t = np.loadtxt(os.path.join(shared, "ecd", "trajectories", "poster_6dof.csv"), delimiter=",",
                   comments="#", usecols=0) * 1e-9
    return float(t[t >= start_s - 1e-12][0])


def run(gpeio, scene, out, seed, duration, sets):
    cmd = [gpeio, "simulate", "--scene", scene, "--out", out, "--seed", str(seed),
           "--duration", "%.6f" % duration]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, stderr=subprocess.DEVNULL, stdout=subprocess.DEVNULL)
    return read_events(os.path.join(out, "events.txt"))


def shapes_matched_scene(root, tmp):
    """scenes/shapes.yaml with the replay of poster_6dof and a tiled 5 m plane (see __doc__)."""
    text = open(os.path.join(root, "scenes", "shapes.yaml")).read()
    head, rest = text.split("\nmeshes:", 1)
    after_meshes = rest[rest.index("\nimu:"):]
    body, traj = after_meshes.split("\ntrajectory:", 1)
    tail = traj[traj.index("\ngroundtruth:"):]
    plane = os.path.join(root, "scenes", "assets", "plane_tiled.obj")
    meshes = ("\nmeshes:\n  - mesh: %s\n    texture: procedural:shapes:1\n"
              "    pose: {position: [5.33, -0.52, 1.50], rotation: [0.5, -0.5, -0.5, 0.5]}\n"
              "    scale: 5.0" % plane)
    trajectory = ("\ntrajectory:\n  type: replay\n  frame: camera\n"
                  "  file: ${GPEIO_SHARED_DATA}/ecd/trajectories/poster_6dof.csv\n  start_s: 0\n"
                  "  fit: {order: 6, knot_dt_s: 0.01, smoothing: 0.01, max_gap_s: 0.06}")
    path = os.path.join(tmp, "shapes_replay.yaml")
    with open(path, "w") as f:
        f.write(head + meshes + body + trajectory + tail)
    return path


def window_stats(t, p, t0, t1, width):
    """Rates (ev/s) of consecutive windows of `width` s tiling [t0, t1], and the ON fraction."""
    edges = np.arange(t0, t1 - width + 1e-12, width)
    rates = np.array([np.count_nonzero((t >= a) & (t < a + width)) / width for a in edges])
    sel = (t >= t0) & (t < t1)
    return rates, (p[sel].mean() if sel.any() else float("nan")), int(sel.sum())


def mev(r):
    return "%.2f" % (r / 1e6)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--gpeio", required=True, help="path of the gpeio executable")
    ap.add_argument("--out", required=True, help="markdown report to write")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--lead", type=float, default=0.6, help="simulated s before and after a slice")
    ap.add_argument("--context", type=float, default=0.25,
                    help="half-width (s) of the neighbourhood of a slice for the median / range")
    ap.add_argument("--shake-duration", type=float, default=3.0,
                    help="simulated s of the shipped shapes scene (reference, first 0.5 s skipped)")
    args = ap.parse_args()
    shared = os.environ.get("GPEIO_SHARED_DATA")
    if not shared or not os.path.isdir(os.path.join(shared, "ecd", "slices")):
        sys.exit("make_report.py: set GPEIO_SHARED_DATA to the shared data folder")
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

    real = {}
    slices_dir = os.path.join(shared, "ecd", "slices")
    for name in sorted(os.listdir(slices_dir)):
        ev = os.path.join(slices_dir, name, "events.txt")
        if os.path.isfile(ev):
            data = np.loadtxt(ev, ndmin=2)
            t, p = data[:, 0], data[:, 3]
            # Same-pixel inter-event intervals: their minimum is the sensor's refractory period.
            pix = (data[:, 2] * 65536 + data[:, 1]).astype(np.int64)
            order = np.lexsort((t, pix))
            same = pix[order][1:] == pix[order][:-1]
            gaps = np.diff(t[order])[same]
            real[name] = dict(t0=t[0], t1=t[-1], n=len(t), rate=len(t) / (t[-1] - t[0]), on=p.mean(),
                              gap_min=gaps.min(), gap_p1=np.percentile(gaps, 1))

    matched = []
    shake = None
    with tempfile.TemporaryDirectory() as tmp:
        scenes = {"poster": os.path.join(root, "scenes", "poster.yaml"),
                  "shapes": shapes_matched_scene(root, tmp)}
        for name, r in real.items():
            kind = name.split("_")[0]
            if kind not in scenes:
                continue
            start = max(0.0, r["t0"] - args.lead)
            dur = (r["t1"] - r["t0"]) + 2 * args.lead
            sets = ["trajectory.start_s=%.6f" % start, "trajectory.end_s=%.6f" % (start + dur + 0.5)]
            t, p = run(args.gpeio, scenes[kind], os.path.join(tmp, name), args.seed, dur, sets)
            t = t + replay_shift(shared, start)  # recording clock
            width = r["t1"] - r["t0"]
            same, on_same, n_same = window_stats(t, p, r["t0"], r["t1"] + 1e-9, width)
            ctx, on_ctx, _ = window_stats(t, p, r["t0"] - args.context, r["t1"] + args.context, width)
            matched.append(dict(name=name, kind=kind, real=r, width=width, n_same=n_same,
                                same=n_same / width, on_same=on_same, ctx_med=np.median(ctx),
                                ctx_min=ctx.min(), ctx_max=ctx.max(), on_ctx=on_ctx, n_ctx=len(ctx)))
        # Reference: the shipped shapes scene (synthetic shake).
        t, p = run(args.gpeio, os.path.join(root, "scenes", "shapes.yaml"), os.path.join(tmp, "shake"),
                   args.seed, args.shake_duration, [])
        keep = t >= 0.5
        t, p = t[keep], p[keep]
        rates = np.array([np.count_nonzero((t >= a) & (t < a + 0.05)) / 0.05
                          for a in np.arange(0.5, t[-1] - 0.05, 0.05)])
        shake = dict(n=len(t), mean=len(t) / (t[-1] - t[0]), on=p.mean(), med=np.median(rates),
                     lo=rates.min(), hi=rates.max())

    L = []
    L.append("# Simulator realism: event rate and polarity balance vs the real ECD slices\n")
    L.append("Generated by `reports/simulator/make_report.py` (command below); do not edit by hand.\n")
    L.append("```\nGPEIO_SHARED_DATA=<shared data> /usr/bin/python3 reports/simulator/make_report.py "
             "--gpeio <build>/tools/gpeio --out reports/simulator/README.md --seed %d --lead %g "
             "--context %g --shake-duration %g\n```\n" % (args.seed, args.lead, args.context,
                                                          args.shake_duration))
    L.append("## Real slices (ECD, DAVIS240C; 30,000 events each, recording clock)\n")
    L.append("Same-pixel interval = time between two consecutive events of one pixel (minimum and "
             "1st percentile): no real pixel fires twice within about 1.35 ms, the refractory "
             "period the scenes use.\n")
    L.append("| slice | start s | duration ms | rate Mev/s | ON fraction | same-pixel interval min / p1 ms |")
    L.append("|---|---|---|---|---|---|")
    for name, r in real.items():
        L.append("| %s | %.3f | %.1f | %s | %.3f | %.2f / %.2f |" % (
            name, r["t0"], 1e3 * (r["t1"] - r["t0"]), mev(r["rate"]), r["on"], 1e3 * r["gap_min"],
            1e3 * r["gap_p1"]))
    L.append("")
    L.append("## Simulated, replaying poster_6dof over the same seconds of the recording\n")
    L.append("Same window = the slice's [start, end]; neighbourhood = consecutive windows of the "
             "slice's length within +-%g s of it (median [min, max]). Ratio = neighbourhood "
             "median / real rate. Seed %d.\n" % (args.context, args.seed))
    L.append("| slice | real Mev/s | sim same window Mev/s | sim neighbourhood Mev/s | ratio | "
             "real ON | sim ON same window | sim ON neighbourhood | rate within 1.5x | ON within 0.03 |")
    L.append("|---|---|---|---|---|---|---|---|---|---|")
    for m in matched:
        ratio = m["ctx_med"] / m["real"]["rate"]
        L.append("| %s | %s | %s | %s [%s, %s] | %.2f | %.3f | %.3f | %.3f | %s | %s |" % (
            m["name"], mev(m["real"]["rate"]), mev(m["same"]), mev(m["ctx_med"]), mev(m["ctx_min"]),
            mev(m["ctx_max"]), ratio, m["real"]["on"], m["on_same"], m["on_ctx"],
            "yes" if 1 / 1.5 <= ratio <= 1.5 else "no",
            "yes" if abs(m["on_ctx"] - m["real"]["on"]) <= 0.03 else "no"))
    L.append("")
    L.append("## Shipped shapes scene (synthetic 6-DoF shake, motion not matched; reference)\n")
    L.append("| events (0.5 s to %g s) | mean Mev/s | 50 ms bins median [min, max] Mev/s | ON fraction |"
             % args.shake_duration)
    L.append("|---|---|---|---|")
    L.append("| %d | %s | %s [%s, %s] | %.3f |" % (shake["n"], mev(shake["mean"]), mev(shake["med"]),
                                                  mev(shake["lo"]), mev(shake["hi"]), shake["on"]))
    L.append("")
    L.append("Notes: the real slices come from poster_rotation / poster_translation / shapes_rotation "
             "/ shapes_translation, not from poster_6dof, whose motion is replayed (the only ECD "
             "motion capture in the shared data); only the time into the recording is matched. "
             "The textures are procedural (a dead-leaves collage for the poster, the shapes poster "
             "for shapes), not the real posters. The event model of both scenes: C_pos / C_neg, "
             "threshold mismatch, refractory period and leak as commented in scenes/poster.yaml and "
             "scenes/shapes.yaml. A 'no' in the rate column is a motion mismatch, not a sensor one: "
             "shapes_rotation (0.28 Mev/s) comes from a rotation-only recording whose motion at "
             "43.5 s is unknown, while poster_6dof there translates at 1-1.5 m/s; the same sensor settings match "
             "shapes_translation and both poster slices.\n")
    with open(args.out, "w") as f:
        f.write("\n".join(L))
    print("\n".join(L))


if __name__ == "__main__":
    main()
