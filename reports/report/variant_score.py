#!/usr/bin/python3
"""One rule for choosing among back-end variants on fixed tracks: the single-run NEES nearest 3
over every scene x twin cell, at an accuracy not worse than the reference's by more than a
tolerance.

  /usr/bin/python3 reports/report/variant_score.py WORK/v_main.rows WORK/v_refit.rows ... \\
      [--reference main] [--tolerance 0.02]

Each argument is the rows file reports/report/track_variants.sh writes (WORK/v_NAME.rows: twin,
scene, mean error %, NEES position, NEES orientation, restarts; one line per run). Per scene and
twin the mean over seeds of each; then per variant:
- score: the mean of |ln(NEES / 3)| over the cells' position and orientation NEES (0 when every
  cell is at 3; ln 2 = 0.69 when each is 2x off, either way);
- the sum over cells of the mean error, and its change against the reference (the first file,
  or --reference NAME);
- the seed spread of the score: the score of each seed's own runs alone (min - max), since a
  single run's time-averaged NEES is noisy;
- the paired change per seed: each seed's score minus the reference's on the same seed
  (min - max; all below 0 = better on every seed);
- eligible: the error sum at most (1 + tolerance) x the reference's, and the same cells.
The variant chosen is the eligible one with the lowest score, printed last.
"""
import argparse
import collections
import math
import os
import sys


def read_rows(path):
    """{(scene, twin): [(seed index, mean %, nees pos, nees ori, restarts)]} in file order."""
    cells = collections.defaultdict(list)
    with open(path) as f:
        for n, line in enumerate(f, 1):
            v = line.split()
            if len(v) != 6:
                sys.exit(f"{path}:{n}: 6 fields expected (twin scene mean npos nori restarts), found {len(v)}")
            try:
                mean, npos, nori, nf = float(v[2]), float(v[3]), float(v[4]), int(v[5])
            except ValueError:
                sys.exit(f"{path}:{n}: bad number in '{line.strip()}'")
            if not all(math.isfinite(x) and x > 0 for x in (npos, nori)) or not math.isfinite(mean):
                sys.exit(f"{path}:{n}: NEES must be finite and positive, error finite: '{line.strip()}'")
            key = (v[1], v[0])
            cells[key].append((len(cells[key]), mean, npos, nori, nf))
    if not cells:
        sys.exit(f"{path}: no rows")
    return cells


def score(cells, seed=None):
    logs = []
    for runs in cells.values():
        sel = [r for r in runs if seed is None or r[0] == seed]
        if not sel:
            return float("nan")
        logs += [abs(math.log(sum(r[2] for r in sel) / len(sel) / 3)),
                 abs(math.log(sum(r[3] for r in sel) / len(sel) / 3))]
    return sum(logs) / len(logs)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("rows", nargs="+", help="WORK/v_NAME.rows files of track_variants.sh")
    ap.add_argument("--reference", help="variant NAME the accuracy is held against (default: the first)")
    ap.add_argument("--tolerance", type=float, default=0.02, help="allowed relative rise of the error sum (0.02)")
    a = ap.parse_args()
    if not (0 <= a.tolerance < 1):
        sys.exit(f"--tolerance {a.tolerance}: in [0, 1)")
    name = lambda p: os.path.basename(p)[2:-5] if os.path.basename(p).startswith("v_") else os.path.basename(p)
    variants = [(name(p), read_rows(p)) for p in a.rows]
    ref_name = a.reference or variants[0][0]
    ref = dict(variants).get(ref_name)
    if ref is None:
        sys.exit(f"--reference {ref_name}: not among {[n for n, _ in variants]}")
    err_sum = lambda c: sum(sum(r[1] for r in runs) / len(runs) for runs in c.values())
    ref_err = err_sum(ref)
    print("| variant | runs | score mean abs ln(NEES/3) | seed spread of the score | per seed vs reference | error sum % | vs reference | restarts | eligible |")
    print("|---|---:|---:|---|---|---:|---:|---:|---|")
    ref_seeds = max(len(runs) for runs in ref.values())
    ref_per_seed = [score(ref, k) for k in range(ref_seeds)]
    best = None
    for n, c in variants:
        seeds = max(len(runs) for runs in c.values())
        per_seed_all = [score(c, k) for k in range(seeds)]
        paired = [x - y for x, y in zip(per_seed_all, ref_per_seed) if not (math.isnan(x) or math.isnan(y))]
        per_seed = [x for x in per_seed_all if not math.isnan(x)]
        e = err_sum(c)
        ok = set(c) == set(ref) and e <= (1 + a.tolerance) * ref_err
        s = score(c)
        print(f"| {n} | {sum(len(r) for r in c.values())} | {s:.3f} | "
              f"{min(per_seed):.3f} - {max(per_seed):.3f} | {min(paired):+.3f} - {max(paired):+.3f} | {e:.3f} | {100 * (e / ref_err - 1):+.1f} % | "
              f"{sum(r[4] for runs in c.values() for r in runs)} | {'yes' if ok else 'no'} |")
        if ok and (best is None or s < best[1]):
            best = (n, s)
    print(f"\nChosen by the rule (tolerance {100 * a.tolerance:g} % on the error sum of {ref_name}): {best[0] if best else 'none'}")


if __name__ == "__main__":
    main()
