#!/usr/bin/python3
"""Bounded-cost table of one `gpeio run` output folder: its timing.csv cut into blocks of
simulated time, with the back-end's cost per second of data (sum of every step's total time
in the block divided by the block length: < 1 is faster than real time), the longest single
step, and the mean window size and factor counts of the solved steps.

  /usr/bin/python3 reports/report/timing_table.py RUN_DIR [--block-s 10]
"""
import argparse
import csv
import os
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir", help="gpeio run --out folder (holds timing.csv)")
    ap.add_argument("--block-s", type=float, default=10.0, help="block length in data seconds")
    a = ap.parse_args()
    path = os.path.join(a.run_dir, "timing.csv")
    if not os.path.isfile(path):
        sys.exit(f"{path}: not found")
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path}: no steps")
    need = ["t_s", "total_s", "solve_s", "knots", "landmarks", "projection_factors",
            "motion_factors"]
    for k in need:
        if k not in rows[0]:
            sys.exit(f"{path}: column '{k}' missing")
    blocks = {}
    for r in rows:
        b = int(float(r["t_s"]) // a.block_s)
        blocks.setdefault(b, []).append(r)
    print(f"{path}: {len(rows)} steps")
    print("| data time [s] | back-end s per data s | longest step [ms] | solves | knots | "
          "landmarks | projection factors | motion factors |")
    print("|---|---|---|---|---|---|---|---|")
    for b in sorted(blocks):
        rs = blocks[b]
        t0, t1 = b * a.block_s, (b + 1) * a.block_s
        span = min(t1, max(float(r["t_s"]) for r in rs)) - max(t0, min(float(r["t_s"]) for r in rs))
        span = max(span, 1e-9)
        total = sum(float(r["total_s"]) for r in rs)
        solved = [r for r in rs if float(r["solve_s"]) > 0]
        mean = (lambda k: sum(float(r[k]) for r in solved) / len(solved)) if solved else (lambda k: 0)
        print(f"| {t0:.0f}-{t1:.0f} | {total / span:.2f} | "
              f"{1000 * max(float(r['total_s']) for r in rs):.0f} | {len(solved)} | "
              f"{mean('knots'):.0f} | {mean('landmarks'):.0f} | {mean('projection_factors'):.0f} | "
              f"{mean('motion_factors'):.0f} |")


if __name__ == "__main__":
    main()
