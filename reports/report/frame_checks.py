#!/usr/bin/env python3
"""The event tracker's frame checks against the truth (reports/frontend/track_set.md).

For every frame check of `gpeio track --checks-out CHECKS.csv` (each feature, each frame), the
start of the alignment c_pred (the event track extrapolated to the frame time) and its result
c_aligned are compared with a true projection at the frame time, along / cross the true image
motion, by image speed and by the distance of c_pred from the truth. Two truths:
  birth (--truth birth, the default): the surface point seen at the birth pixel at the birth
    frame time (what the check aligns: the birth patch around that pixel), ray-cast by `gpeio
    eval-tracks --anchor first --details` on a track file this script writes (per check: the
    birth observation, then the check's pixel 1 ms before, at and 1 ms after the frame time;
    with --anchor first the later pixels do not move the point), so the truth is exact there.
  track (--truth track): the point eval-tracks fits to the track's own observations (its
    track_errors.csv, CASE's ERRORS), interpolated linearly between the observations around
    the frame (both within --max-gap-s): what the back-end's track errors are measured against.
The share of the start's error that the result keeps is the least-squares slope of the
result's along-motion error on the start's, each track's mean removed (with the track truth a
per-track constant offset of the fitted point would otherwise count).
  frame_checks.py --gpeio GPEIO --work DIR --case SCENE DATASET CHECKS.csv ERRORS.csv
                  [--case ...] [--truth birth|track] [--label L]
Prints markdown tables (one row per scene, the cases of a scene pooled).
"""
import argparse
import bisect
import csv
import math
import os
import subprocess
import sys
from collections import defaultdict

SPEED_BINS = [(0, 50), (50, 150), (150, 300), (300, math.inf)]
START_BINS = [(0, 0.25), (0.25, 0.5), (0.5, 1.0), (1.0, math.inf)]


def fail(msg):
    print(f"frame_checks.py: {msg}", file=sys.stderr)
    sys.exit(2)


def read_truth(path):
    """feature id -> sorted [(t_ns, u_gt, v_gt)]."""
    tr = defaultdict(list)
    try:
        with open(path, newline="") as f:
            r = csv.DictReader(f)
            need = {"feature_id", "t_ns", "u_gt", "v_gt"}
            if not r.fieldnames or not need <= set(r.fieldnames):
                fail(f"{path}: header lacks {sorted(need - set(r.fieldnames or []))}")
            for line, row in enumerate(r, start=2):
                try:
                    t, ug, vg = int(row["t_ns"]), float(row["u_gt"]), float(row["v_gt"])
                except ValueError:
                    fail(f"{path}:{line}: not a number in t_ns/u_gt/v_gt: {row}")
                if math.isfinite(ug) and math.isfinite(vg):
                    tr[int(row["feature_id"])].append((t, ug, vg))
    except OSError as e:
        fail(f"cannot read {path}: {e.strerror}")
    for v in tr.values():
        v.sort()
    return tr


def truth_at(obs, times, t, max_gap_ns):
    """(u, v, vu, vv) of the truth at t, or None without observations around t."""
    k = bisect.bisect_left(times, t)
    if k == 0 or k >= len(obs):
        return None
    (t0, u0, v0), (t1, u1, v1) = obs[k - 1], obs[k]
    if t1 == t0 or t - t0 > max_gap_ns or t1 - t > max_gap_ns:
        return None
    w = (t - t0) / (t1 - t0)
    dt = (t1 - t0) * 1e-9
    return (u0 + w * (u1 - u0), v0 + w * (v1 - v0), (u1 - u0) / dt, (v1 - v0) / dt)


def birth_truth(gpeio, dataset, checks, work):
    """eval-tracks --anchor first on the checks' birth pixels; returns read_truth of it, keyed
    by check row (1-based data line of CHECKS)."""
    os.makedirs(work, exist_ok=True)
    obs = []
    try:
        with open(checks, newline="") as f:
            for line, row in enumerate(csv.DictReader(f), start=1):
                if row.get("outcome") != "kept":
                    continue
                t = int(row["t_ns"])
                obs.append((int(row["birth_t_ns"]), line, float(row["u_birth"]),
                            float(row["v_birth"])))
                for dt in (-1_000_000, 0, 1_000_000):
                    obs.append((t + dt, line, float(row["u_aligned"]), float(row["v_aligned"])))
    except (OSError, KeyError, ValueError) as e:
        fail(f"{checks}: cannot read the birth pixels ({e})")
    obs.sort()
    trk = os.path.join(work, "checks_tracks.txt")
    with open(trk + ".partial", "w") as f:
        f.write("# gpeio tracks v1\n")
        for t, k, u, v in obs:
            f.write(f"{t} {k} {u:.4f} {v:.4f}\n")
    os.replace(trk + ".partial", trk)
    out = os.path.join(work, "eval")
    r = subprocess.run([gpeio, "eval-tracks", "--dataset", dataset, "--tracks", trk, "--out", out,
                        "--anchor", "first", "--details", "--force"], capture_output=True,
                       text=True)
    if r.returncode != 0:
        fail(f"{gpeio} eval-tracks on {trk} failed ({r.returncode}): {r.stderr.strip()}")
    return read_truth(os.path.join(out, "track_errors.csv"))


def read_checks(path, truth, max_gap_ns, max_err_px, min_speed, by_row):
    """Kept checks with a truth: dicts of along/cross errors of the start and the result.
    by_row: truth is keyed by the check's data line (birth truth), not by feature id."""
    out = []
    times = {fid: [o[0] for o in obs] for fid, obs in truth.items()}
    try:
        with open(path, newline="") as f:
            r = csv.DictReader(f)
            need = {"feature_id", "t_ns", "u_pred", "v_pred", "u_aligned", "v_aligned", "outcome"}
            if not r.fieldnames or not need <= set(r.fieldnames):
                fail(f"{path}: header lacks {sorted(need - set(r.fieldnames or []))}")
            for line, row in enumerate(r, start=2):
                if row["outcome"] != "kept":
                    continue
                fid = int(row["feature_id"])
                key = line - 1 if by_row else fid
                if key not in truth:
                    continue
                try:
                    t = int(row["t_ns"])
                    up, vp = float(row["u_pred"]), float(row["v_pred"])
                    ua, va = float(row["u_aligned"]), float(row["v_aligned"])
                except ValueError:
                    fail(f"{path}:{line}: not a number: {row}")
                g = truth_at(truth[key], times[key], t, max_gap_ns)
                if g is None:
                    continue
                ug, vg, gu, gv = g
                sp = math.hypot(gu, gv)
                ep, ea = (up - ug, vp - vg), (ua - ug, va - vg)
                if math.hypot(*ep) > max_err_px or math.hypot(*ea) > max_err_px:
                    continue  # the track follows another point: not the check's accuracy
                rec = {"id": fid, "speed": sp, "pred": ep, "al": ea,
                       "start": math.hypot(*ep)}
                if sp >= min_speed:
                    ax, ay = gu / sp, gv / sp
                    rec["pa"] = ep[0] * ax + ep[1] * ay
                    rec["pc"] = -ep[0] * ay + ep[1] * ax
                    rec["aa"] = ea[0] * ax + ea[1] * ay
                    rec["ac"] = -ea[0] * ay + ea[1] * ax
                out.append(rec)
    except OSError as e:
        fail(f"cannot read {path}: {e.strerror}")
    return out


def mean(xs):
    return sum(xs) / len(xs) if xs else float("nan")


def rms(pairs):
    return math.sqrt(sum(a * a + b * b for a, b in pairs) / (2 * len(pairs))) if pairs else float("nan")


def kept_share(recs):
    """Slope of the result's along error on the start's, per-track means removed."""
    by = defaultdict(list)
    for r in recs:
        if "aa" in r:
            by[r["id"]].append((r["pa"], r["aa"]))
    sxy = sxx = 0.0
    for v in by.values():
        if len(v) < 2:
            continue
        mx, my = mean([a for a, _ in v]), mean([b for _, b in v])
        for a, b in v:
            sxy += (a - mx) * (b - my)
            sxx += (a - mx) ** 2
    return sxy / sxx if sxx > 0 else float("nan")


def f3(x):
    return "-" if x != x else f"{x:+.3f}"


def binned(scenes, title, key, bins):
    """Result along mean / rms (checks) per bin of rec[key], one row per scene."""
    print(f"\n{title}: result along mean / result rms (checks)\n")
    print("| scene | " + " | ".join(f"{lo}-{hi}" for lo, hi in bins) + " |")
    print("|---|" + "---|" * len(bins))
    for s, recs in scenes.items():
        cells = []
        for lo, hi in bins:
            b = [r for r in recs if lo <= r[key] < hi]
            mv = [r for r in b if "aa" in r]
            cells.append(f"{f3(mean([r['aa'] for r in mv]))} / {rms([r['al'] for r in b]):.3f} "
                         f"({len(b)})" if b else "-")
        print(f"| {s} | " + " | ".join(cells) + " |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--case", nargs=4, action="append",
                    metavar=("SCENE", "DATASET", "CHECKS", "ERRORS"), required=True)
    ap.add_argument("--truth", choices=["birth", "track"], default="birth")
    ap.add_argument("--gpeio", help="gpeio binary (eval-tracks; --truth birth)")
    ap.add_argument("--work", help="scratch folder for the birth truth (--truth birth)")
    ap.add_argument("--label", default="")
    ap.add_argument("--max-gap-s", type=float, default=0.02,
                    help="observations around the frame at most this far from it (s)")
    ap.add_argument("--max-error-px", type=float, default=3.0,
                    help="checks farther than this from the truth are left out (px)")
    ap.add_argument("--min-speed", type=float, default=5.0,
                    help="image speed (px/s) below which along / cross is not defined")
    a = ap.parse_args()
    if not (a.max_gap_s > 0 and a.max_error_px > 0 and a.min_speed >= 0):
        fail("--max-gap-s and --max-error-px must be > 0, --min-speed >= 0")
    if a.truth == "birth" and not (a.gpeio and a.work):
        fail("--truth birth needs --gpeio and --work")
    scenes = defaultdict(list)
    for k, (scene, data, chk, err) in enumerate(a.case):
        if a.truth == "birth":
            truth = birth_truth(a.gpeio, data, chk, os.path.join(a.work, f"case_{k}"))
        else:
            truth = read_truth(err)
        scenes[scene] += read_checks(chk, truth, int(a.max_gap_s * 1e9), a.max_error_px,
                                     a.min_speed, a.truth == "birth")
    lab = f" ({a.label})" if a.label else ""
    print(f"### Frame checks against the {a.truth} truth{lab}\n")
    print("Kept checks; px; along = along the true image motion (+ ahead), cross = the motion "
          "turned by +90 degrees in (u, v); "
          "rms per axis; kept share = slope of the result's along error on the start's "
          "(per-track means removed).\n")
    print("| scene | checks | start along | start cross | start rms | result along | "
          "result cross | result rms | kept share |")
    print("|---|---|---|---|---|---|---|---|---|")
    for s, recs in scenes.items():
        mv = [r for r in recs if "aa" in r]
        print(f"| {s} | {len(recs)} | {f3(mean([r['pa'] for r in mv]))} | "
              f"{f3(mean([r['pc'] for r in mv]))} | {rms([r['pred'] for r in recs]):.3f} | "
              f"{f3(mean([r['aa'] for r in mv]))} | {f3(mean([r['ac'] for r in mv]))} | "
              f"{rms([r['al'] for r in recs]):.3f} | {f3(kept_share(recs))} |")
    binned(scenes, "By image speed (px/s)", "speed", SPEED_BINS)
    binned(scenes, "By distance of the start from the truth (px)", "start", START_BINS)

if __name__ == "__main__":
    main()
