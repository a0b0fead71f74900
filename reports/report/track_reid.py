#!/usr/bin/python3
"""Re-identified tracks and their false matches (reports/frontend/track_set.md): a track the
tracker continued under its id after a loss has two or more rows in track_lifecycle.csv (gpeio
track --lifecycle); the later rows' first_t_ns are its revivals. eval-tracks --details fixes the
surface point on the first observations and projects it at every later one, so a revival onto
another point shows as an error jump: a revival is false when the median error of the
observations after it (up to the next revival) exceeds GROSS_PX while the median before it
does not.

  /usr/bin/python3 reports/report/track_reid.py --case SCENE TRACK_FOLDER [--case ...]
TRACK_FOLDER holds track_lifecycle.csv and track_errors.csv. Prints a markdown table per scene
(sums over its folders); the first line names the commit of the repository it runs from.
"""
import argparse
import bisect
import collections
import csv
import os
import statistics
import sys

from track_error_process import git_describe

GROSS_PX = 3.0


def fail(msg):
    sys.exit(f"track_reid.py: {msg}")


def read_csv(path):
    if not os.path.isfile(path):
        fail(f"{path}: missing")
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def analyse(folder):
    """(revivals, revivals with observations after them, false ones, revived tracks released)"""
    starts = collections.defaultdict(list)
    for r in read_csv(os.path.join(folder, "track_lifecycle.csv")):
        starts[int(r["feature_id"])].append(int(r["first_t_ns"]))
    revived = {i: sorted(v) for i, v in starts.items() if len(v) > 1}
    errs = collections.defaultdict(list)
    for r in read_csv(os.path.join(folder, "track_errors.csv")):
        i = int(r["feature_id"])
        if i in revived:
            e = ((float(r["u"]) - float(r["u_gt"])) ** 2 + (float(r["v"]) - float(r["v_gt"])) ** 2) ** 0.5
            errs[i].append((int(r["t_ns"]), e))
    n = seen = false = 0
    for i, st in revived.items():
        e = sorted(errs.get(i, []))
        ts = [t for t, _ in e]
        for k in range(1, len(st)):
            n += 1
            a = bisect.bisect_left(ts, st[k - 1]); b = bisect.bisect_left(ts, st[k])
            c = bisect.bisect_left(ts, st[k + 1]) if k + 1 < len(st) else len(ts)
            before = [x for _, x in e[a:b]]; after = [x for _, x in e[b:c]]
            if not before or not after:
                continue
            seen += 1
            if statistics.median(after) > GROSS_PX >= statistics.median(before):
                false += 1
    return n, seen, false, len(revived)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--case", nargs=2, action="append", metavar=("SCENE", "FOLDER"), required=True)
    a = ap.parse_args()
    tot = collections.defaultdict(lambda: [0, 0, 0, 0, 0])
    for scene, folder in a.case:
        r = analyse(folder)
        t = tot[scene]
        for j in range(4):
            t[j] += r[j]
        t[4] += 1
    print(f"track_reid.py at {git_describe()}")
    print()
    print("| scene | runs | revivals per run | revived tracks per run | revivals with truth before and after | false (error median > 3 px after) |")
    print("|---|---:|---:|---:|---:|---:|")
    for scene, (n, seen, false, ids, runs) in sorted(tot.items()):
        rate = f"{false} ({100.0 * false / seen:.1f} %)" if seen else "0"
        print(f"| {scene} | {runs} | {n / runs:.1f} | {ids / runs:.1f} | {seen} | {rate} |")


if __name__ == "__main__":
    main()
