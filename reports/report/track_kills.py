#!/usr/bin/python3
"""How released event tracks end, against the truth (reports/frontend/track_set.md, section 10).

For every released track segment (a row of track_lifecycle.csv, gpeio track --lifecycle) that
ends `frame_mismatch` or `left_image`: the truth error of its last observations (the median of
the last LAST errors of eval-tracks --details' track_errors.csv within the segment). A
frame_mismatch end of a segment whose last observations are within FALSE_PX of the truth is a
false kill. The frame check that ended it (gpeio track --checks-out: the first dropped check of
the feature at or after its last observation) names the test: `ncc` (alignment failed or NCC
below min_ncc), `disagreement` (aligned position more than DISAGREE_PX from the start),
`deformation` (beyond MAX_DEFORM) or `quadrant` (a quadrant's shift above its limit); a check
that fails several is counted under the first of these. `confident` = NCC >= 0.99.

  /usr/bin/python3 reports/report/track_kills.py --case SCENE TRACK_FOLDER [--case ...]
                   [--false-px 0.5] [--last 3]
TRACK_FOLDER holds track_lifecycle.csv, track_errors.csv and checks.csv. Prints markdown
tables (one row per scene, its folders pooled, counts per run); the first line names the commit
of the repository it runs from.
"""
import argparse
import bisect
import collections
import csv
import math
import os
import statistics
import sys

from track_error_process import git_describe

DISAGREE_PX = 1.5   # FrameVerifyConfig::max_disagreement_px
MAX_DEFORM = 0.6    # FrameVerifyConfig::max_deformation
TESTS = ("ncc", "disagreement", "deformation", "quadrant")


def fail(msg):
    sys.exit(f"track_kills.py: {msg}")


def read_csv(path, need):
    if not os.path.isfile(path):
        fail(f"{path}: missing")
    with open(path, newline="") as f:
        r = csv.DictReader(f)
        if not r.fieldnames or not set(need) <= set(r.fieldnames):
            fail(f"{path}: header lacks {sorted(set(need) - set(r.fieldnames or []))}")
        rows = list(r)
    return rows


def num(path, line, row, key, kind=float):
    try:
        return kind(row[key])
    except (TypeError, ValueError):
        fail(f"{path}:{line}: {key} is not a number: {row.get(key)!r}")


def which_test(path, line, row):
    if row["outcome"] == "dropped_ncc":
        return "ncc"
    off = math.hypot(num(path, line, row, "u_aligned") - num(path, line, row, "u_pred"),
                     num(path, line, row, "v_aligned") - num(path, line, row, "v_pred"))
    if off > DISAGREE_PX:
        return "disagreement"
    if num(path, line, row, "deformation") > MAX_DEFORM:
        return "deformation"
    return "quadrant"


def analyse(folder, last_n, false_px):
    lp = os.path.join(folder, "track_lifecycle.csv")
    life = read_csv(lp, ["feature_id", "first_t_ns", "last_t_ns", "released", "end"])
    ep = os.path.join(folder, "track_errors.csv")
    errs = collections.defaultdict(list)
    for line, r in enumerate(read_csv(ep, ["feature_id", "t_ns", "u", "v", "u_gt", "v_gt"]), start=2):
        e = math.hypot(num(ep, line, r, "u") - num(ep, line, r, "u_gt"),
                       num(ep, line, r, "v") - num(ep, line, r, "v_gt"))
        if math.isfinite(e):
            errs[num(ep, line, r, "feature_id", int)].append((num(ep, line, r, "t_ns", int), e))
    for v in errs.values():
        v.sort()
    cp = os.path.join(folder, "checks.csv")
    drops = collections.defaultdict(list)
    for line, r in enumerate(read_csv(cp, ["feature_id", "t_ns", "u_pred", "v_pred", "u_aligned",
                                           "v_aligned", "ncc", "deformation", "outcome"]), start=2):
        if r["outcome"].startswith("dropped"):
            drops[num(cp, line, r, "feature_id", int)].append((num(cp, line, r, "t_ns", int), line, r))
    for v in drops.values():
        v.sort(key=lambda x: x[0])
    out = collections.defaultdict(list)  # end -> [(last error, test, ncc)]
    for line, r in enumerate(life, start=2):
        if r["released"] != "1" or r["end"] not in ("frame_mismatch", "left_image"):
            continue
        i = num(lp, line, r, "feature_id", int)
        t0, t1 = num(lp, line, r, "first_t_ns", int), num(lp, line, r, "last_t_ns", int)
        e = errs.get(i, [])
        ts = [t for t, _ in e]
        seg = [x for _, x in e[bisect.bisect_left(ts, t0):bisect.bisect_right(ts, t1)]]
        if not seg:
            continue
        last = statistics.median(seg[-last_n:])
        test, ncc = "-", math.nan
        if r["end"] == "frame_mismatch":
            d = drops.get(i, [])
            k = bisect.bisect_left([t for t, _, _ in d], t1)
            if k == len(d):
                fail(f"{cp}: no dropped check of feature {i} at or after {t1} ({lp}:{line})")
            test = which_test(cp, d[k][1], d[k][2])
            ncc = num(cp, d[k][1], d[k][2], "ncc")
        out[r["end"]].append((last, test, ncc))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", nargs=2, action="append", metavar=("SCENE", "FOLDER"), required=True)
    ap.add_argument("--false-px", type=float, default=0.5)
    ap.add_argument("--last", type=int, default=3)
    a = ap.parse_args()
    if not a.false_px > 0 or a.last < 1:
        fail("--false-px must be > 0 and --last >= 1")
    scenes = collections.OrderedDict()
    for scene, folder in a.case:
        s = scenes.setdefault(scene, {"runs": 0, "frame_mismatch": [], "left_image": []})
        s["runs"] += 1
        for k, v in analyse(folder, a.last, a.false_px).items():
            s[k] += v
    print(f"track_kills.py at {git_describe()}; false kill: last {a.last} observations' median "
          f"error <= {a.false_px} px\n")
    print("| scene | runs | frame_mismatch per run | last error p50 / p90 px | false kills | "
          + " | ".join(f"{t} (false)" for t in TESTS) + " | false with NCC >= 0.99 | "
          "left_image per run | last error p50 / p90 px |")
    print("|---|---:|---:|---|---:|" + "---:|" * len(TESTS) + "---:|---:|---|")
    for scene, s in scenes.items():
        n = s["runs"]
        fm, li = s["frame_mismatch"], s["left_image"]
        q = lambda v, p: sorted(v)[min(len(v) - 1, int(p * len(v)))] if v else math.nan
        fe = [x for x, _, _ in fm]
        false = [x for x in fm if x[0] <= a.false_px]
        cells = []
        for t in TESTS:
            all_t = sum(1 for x in fm if x[1] == t)
            cells.append(f"{all_t / n:.1f} ({sum(1 for x in false if x[1] == t) / n:.1f})")
        conf = sum(1 for x in false if x[2] >= 0.99)
        le = [x for x, _, _ in li]
        print(f"| {scene} | {n} | {len(fm) / n:.1f} | {q(fe, 0.5):.2f} / {q(fe, 0.9):.2f} | "
              f"{len(false) / n:.1f} ({100 * len(false) / max(1, len(fm)):.0f} %) | " + " | ".join(cells)
              + f" | {conf / n:.1f} | {len(li) / n:.1f} | {q(le, 0.5):.2f} / {q(le, 0.9):.2f} |")


if __name__ == "__main__":
    main()
