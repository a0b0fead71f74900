#!/usr/bin/python3
"""Where the event front-end leaves the back-end without observations, and why
(reports/frontend/vision_loss.md, "The smoothness gate in fast motion").

For each case LABEL FOLDER (a `gpeio track --lifecycle` output: tracks.txt and
track_lifecycle.csv, optionally track_errors.csv from `gpeio eval-tracks --details`), over the
time window [T0, T1] of the data:
- the released tracks per BIN s (distinct feature ids of tracks.txt in the bin): min, median,
  the bins with fewer than MIN_TRACKS (the back-end's min_landmarks) and the empty bins;
- the tracks born in the window (track_lifecycle.csv rows, one per track segment), the share
  released, their median life (last - first observation, ms), and how they ended, per reason;
- with track_errors.csv: the median and 90th percentile of the released observations' error
  against the truth (px) in the window.

  /usr/bin/python3 reports/report/track_outages.py --case LABEL FOLDER [--case ...]
                   [--window 0 60] [--bin 0.1] [--min-tracks 6]

Prints markdown tables; the first line names the commit of the repository it runs from.
"""
import argparse
import collections
import csv
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from track_error_process import git_describe  # noqa: E402

REASONS = ("left_image", "low_quality", "diverged", "frame_mismatch", "smoothness", "epipolar")


def fail(msg):
    sys.exit(f"track_outages.py: {msg}")


def read_csv(path, need):
    """The rows of a CSV file as dicts; fails naming the file when it is missing or lacks a column."""
    try:
        f = open(path, newline="")
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    with f:
        reader = csv.DictReader(f)
        lacking = sorted(set(need) - set(reader.fieldnames or []))
        if lacking:
            fail(f"{path}: header lacks {lacking}")
        return list(reader)


def num(path, line, row, key, kind=float):
    try:
        return kind(row[key])
    except (TypeError, ValueError):
        fail(f"{path}:{line}: {key} is not a number: {row.get(key)!r}")


def released_per_bin(path, t0, t1, bin_s):
    """Distinct feature ids of tracks.txt per bin of [t0, t1)."""
    if not os.path.isfile(path):
        fail(f"{path}: missing")
    n = max(1, int(math.floor((t1 - t0) / bin_s + 1e-9)))
    ids = [set() for _ in range(n)]
    with open(path) as f:
        for line, text in enumerate(f, 1):
            if text.startswith("#") or not text.strip():
                continue
            v = text.split()
            if len(v) != 4:
                fail(f"{path}:{line}: 4 fields expected (t_ns feature_id u v), found {len(v)}")
            try:
                t, fid = int(v[0]) * 1e-9, int(v[1])
            except ValueError:
                fail(f"{path}:{line}: t_ns and feature_id must be integers")
            k = int(math.floor((t - t0) / bin_s))
            if 0 <= k < n:
                ids[k].add(fid)
    return [len(s) for s in ids]


def errors(path, t0, t1):
    """The finite pixel errors of track_errors.csv rows with t in [t0, t1)."""
    out = []
    for line, r in enumerate(read_csv(path, ["t_ns", "u", "v", "u_gt", "v_gt"]), start=2):
        t = num(path, line, r, "t_ns", int) * 1e-9
        if t0 <= t < t1:
            e = math.hypot(num(path, line, r, "u") - num(path, line, r, "u_gt"),
                           num(path, line, r, "v") - num(path, line, r, "v_gt"))
            if math.isfinite(e):
                out.append(e)
    return out


def pct(v, q):
    v = sorted(v)
    return v[min(len(v) - 1, int(q * len(v)))] if v else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--case", nargs=2, action="append", metavar=("LABEL", "FOLDER"), required=True)
    ap.add_argument("--window", nargs=2, type=float, default=[0.0, 60.0], metavar=("T0", "T1"))
    ap.add_argument("--bin", type=float, default=0.1)
    ap.add_argument("--min-tracks", type=int, default=6)
    a = ap.parse_args()
    t0, t1 = a.window
    if not (t1 > t0 and a.bin > 0):
        fail(f"--window {t0} {t1} and --bin {a.bin}: need T1 > T0 and BIN > 0")
    print(f"track_outages.py at {git_describe()}: window {t0:g}-{t1:g} s, {a.bin:g} s bins, "
          f"fewer than {a.min_tracks} tracks counted\n")
    rows_bins, rows_life = [], []
    for label, folder in a.case:
        per = released_per_bin(os.path.join(folder, "tracks.txt"), t0, t1, a.bin)
        lp = os.path.join(folder, "track_lifecycle.csv")
        life = read_csv(lp, ["first_t_ns", "last_t_ns", "released", "end"])
        born, rel, spans, ends = 0, 0, [], collections.Counter()
        for line, r in enumerate(life, start=2):
            ft = num(lp, line, r, "first_t_ns", int) * 1e-9
            if not t0 <= ft < t1:
                continue
            born += 1
            rel += r["released"] == "1"
            spans.append(num(lp, line, r, "last_t_ns", int) * 1e-9 - ft)
            ends[r["end"]] += 1
        err = ""
        ep = os.path.join(folder, "track_errors.csv")
        if os.path.isfile(ep):
            e = errors(ep, t0, t1)
            err = f"{statistics.median(e):.3f} / {pct(e, 0.9):.3f}" if e else "-"
        rows_bins.append(f"| {label} | {len(per)} | {min(per)} | {statistics.median(per):g} | "
                         f"{sum(x < a.min_tracks for x in per)} | {sum(x == 0 for x in per)} | "
                         f"{err or '-'} |")
        life_ms = 1e3 * statistics.median(spans) if spans else float("nan")
        rows_life.append(f"| {label} | {born} | {rel} | {life_ms:.0f} | " +
                         " | ".join(str(ends[k]) for k in REASONS) + " |")
    print("| tracks | bins | min | median | bins < min | empty bins | error p50 / p90 px |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    print("\n".join(rows_bins))
    print()
    print("| tracks | born | released | life p50 ms | " + " | ".join(REASONS) + " |")
    print("|---|---:|---:|---:|" + "---:|" * len(REASONS))
    print("\n".join(rows_life))


if __name__ == "__main__":
    main()
