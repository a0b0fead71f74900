#!/usr/bin/python3
"""Which gross track errors reach the back-end's window, and what its gate does with them
(reports/backend/gross_errors.md).

  /usr/bin/python3 reports/report/gross_reach.py [--top N] RUN:ERRORS [RUN:ERRORS ...]

RUN is a `gpeio run --observation-log` output folder (its observations.csv: each observation
that entered the window, each one gated, each track dropped for its gated observations), ERRORS
the `gpeio eval-tracks --details` track_errors.csv of the same track file (each observation's
tracked and true pixel). Per run it prints the observations used in the window by their error
against the truth (|e| < 1, 1-2, 2-3, > 3 px), split into the ones the gate kept and the ones it
removed, the tracks dropped, and the N tracks with the most gross (> 3 px) observations kept:
their gated and kept counts, how many landmarks the back-end made of them, and the kind of their
error over the whole track (the track's own history in ERRORS): where it starts, the true image
motion, the tracked point's motion over it, the final error and the cosine between the final
error and the true motion (-1: the point lags behind the image motion).
"""
import argparse
import bisect
import collections
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from track_error_process import read_errors  # noqa: E402  {id: sorted [(t_ns, age_s, u, v, eu, ev)]}

CLASSES = ("<1", "1-2", "2-3", ">3")


def fail(msg):
    sys.exit(f"gross_reach.py: {msg}")


def error_class(e):
    return ">3" if e > 3 else "2-3" if e > 2 else "1-2" if e > 1 else "<1"


def read_events(path):
    events = []
    with open(path) as f:
        r = csv.DictReader(f)
        if not r.fieldnames or not {"event", "feature_id", "t_ns", "landmark"} <= set(r.fieldnames):
            fail(f"{path}: not a gpeio run --observation-log file")
        for line, row in enumerate(r, start=2):
            if row["event"] not in ("used", "gated", "track_dropped"):
                fail(f"{path}:{line}: unknown event '{row['event']}'")
            try:
                events.append((row["event"], int(row["feature_id"]), int(row["t_ns"]), int(row["landmark"])))
            except (TypeError, ValueError):
                fail(f"{path}:{line}: not a number in {row}")
    return events


def error_at(tracks, times, fid, t):
    """The observation's error (px) against the truth, matched by id and time (2 ns)."""
    v = tracks.get(fid)
    if not v:
        return None
    i = bisect.bisect_left(times[fid], t - 2)
    if i < len(v) and abs(v[i][0] - t) <= 2:
        return math.hypot(v[i][4], v[i][5])
    return None


def kind(track):
    """Start, true motion, tracked motion, final error and cos(final error, true motion)."""
    (_, _, ua, va, eua, eva), (_, _, ub, vb, eu, ev) = track[0], track[-1]
    ua_gt, va_gt = ua - eua, va - eva  # the true pixel
    mu, mv = (ub - eu) - ua_gt, (vb - ev) - va_gt
    m, e = math.hypot(mu, mv), math.hypot(eu, ev)
    cos = (mu * eu + mv * ev) / (m * e) if m > 0 and e > 0 else float("nan")
    return ua_gt, va_gt, m, math.hypot(ub - ua, vb - va), e, cos


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--top", type=int, default=5)
    ap.add_argument("pairs", nargs="+", metavar="RUN:ERRORS")
    a = ap.parse_args()
    print("| run | used | kept <1 / 1-2 / 2-3 / >3 px | gated <1 / 1-2 / 2-3 / >3 px | tracks dropped |")
    print("|---|---:|---:|---:|---:|")
    tops = []
    for pair in a.pairs:
        run, sep, errors = pair.partition(":")
        if not sep:
            fail(f"'{pair}': give RUN:ERRORS")
        log = os.path.join(run, "observations.csv")
        if not os.path.isfile(log):
            fail(f"{log}: missing (gpeio run --observation-log)")
        if not os.path.isfile(errors):
            fail(f"{errors}: missing (gpeio eval-tracks --details)")
        tracks = read_errors(errors)
        times = {k: [x[0] for x in v] for k, v in tracks.items()}
        used, gated, drops, keys = set(), set(), collections.Counter(), collections.defaultdict(set)
        for ev, fid, t, key in read_events(log):
            if ev == "used":
                used.add((fid, t))
                keys[fid].add(key)
            elif ev == "gated":
                gated.add((fid, t))
            else:
                drops[fid] += 1
        kept, removed = collections.Counter(), collections.Counter()
        per_track = collections.defaultdict(lambda: [0, 0])  # gross kept, gross gated
        unmatched = 0
        for fid, t in used:
            e = error_at(tracks, times, fid, t)
            if e is None:
                unmatched += 1
                continue
            c = error_class(e)
            (removed if (fid, t) in gated else kept)[c] += 1
            if c == ">3":
                per_track[fid][1 if (fid, t) in gated else 0] += 1
        if unmatched:
            fail(f"{log}: {unmatched} observations not in {errors} (another track file?)")
        name = os.path.basename(os.path.normpath(run))
        print(f"| {name} | {len(used)} | {' / '.join(str(kept[c]) for c in CLASSES)} | "
              f"{' / '.join(str(removed[c]) for c in CLASSES)} | {len(drops)} ({sum(drops.values())} drops) |")
        for fid, (gk, gg) in sorted(per_track.items(), key=lambda kv: (-kv[1][0], kv[0]))[:a.top]:
            tops.append((name, fid, gk, gg, len(keys[fid]), drops[fid], kind(tracks[fid])))
    print()
    print("| run | track | gross kept | gross gated | landmarks | drops | start (u, v) px | true motion px | "
          "tracked motion px | final error px | cos(error, motion) |")
    print("|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|")
    for name, fid, gk, gg, nl, nd, (u0, v0, m, mt, e, cos) in tops:
        print(f"| {name} | {fid} | {gk} | {gg} | {nl} | {nd} | ({u0:.0f}, {v0:.0f}) | {m:.1f} | {mt:.1f} | "
              f"{e:.1f} | {cos:+.2f} |")


if __name__ == "__main__":
    main()
