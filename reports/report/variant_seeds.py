#!/usr/bin/python3
"""Seed by seed, how far variants on fixed tracks move the back-end's mean position error from a
reference (reports/frontend/track_set.md, section 9: is a scene's back-end this sensitive?).

  /usr/bin/python3 reports/report/variant_seeds.py REF.rows VARIANT.rows [VARIANT.rows ...]

Each file is the rows file reports/report/track_variants.sh writes (WORK/v_NAME.rows: twin,
scene, mean error %, NEES position, NEES orientation, restarts; one line per run, the datasets
in the same sorted order for every folder made from the same datasets, so the k-th run of a
scene x twin is the same seed in every file). Per variant, scene and twin it prints the mean
over seeds, its change against the reference, the paired change of each seed (min / max, %),
the standard error of the mean change (the per-seed changes' sample standard deviation /
sqrt(seeds)) and how many seeds are better; for the reference, each seed's error and the seeds' spread
(max / min).
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from variant_score import read_rows as read_cells  # noqa: E402


def fail(msg):
    sys.exit(f"variant_seeds.py: {msg}")


def read_rows(path):
    """{(scene, twin): [mean error %, one per run in file order]}."""
    if not os.path.isfile(path):
        fail(f"{path}: missing")
    return {k: [r[1] for r in v] for k, v in read_cells(path).items()}


def name(path):
    b = os.path.basename(path)
    return b[2:-5] if b.startswith("v_") and b.endswith(".rows") else b


def main():
    if len(sys.argv) < 3:
        fail("usage: variant_seeds.py REF.rows VARIANT.rows [VARIANT.rows ...]")
    ref = read_rows(sys.argv[1])
    print(f"Reference {name(sys.argv[1])}, each seed's mean position error % (file order):\n")
    print("| scene | twin | seeds | max / min |")
    print("|---|---|---|---:|")
    for key in sorted(ref):
        v = ref[key]
        print(f"| {key[0]} | {key[1]} | {' / '.join(f'{x:.3f}' for x in v)} | "
              f"{max(v) / min(v):.2f} |" if min(v) > 0 else f"| {key[0]} | {key[1]} | - | - |")
    print("\n| variant | scene | twin | reference | variant | change | per seed min / max | s.e. | seeds better |")
    print("|---|---|---|---:|---:|---:|---|---:|---:|")
    for path in sys.argv[2:]:
        var = read_rows(path)
        for key in sorted(var):
            if key not in ref:
                continue
            r, v = ref[key], var[key]
            if len(r) != len(v):
                fail(f"{path}: {key[0]} {key[1]} has {len(v)} runs, the reference {len(r)}")
            mr, mv = sum(r) / len(r), sum(v) / len(v)
            ch = [100 * (b / a - 1) for a, b in zip(r, v)]
            m = sum(ch) / len(ch)
            se = math.sqrt(sum((x - m) ** 2 for x in ch) / (len(ch) - 1) / len(ch)) if len(ch) > 1 else math.nan
            print(f"| {name(path)} | {key[0]} | {key[1]} | {mr:.3f} | {mv:.3f} | {100 * (mv / mr - 1):+.1f} % | "
                  f"{min(ch):+.1f} / {max(ch):+.1f} % | {se:.1f} % | {sum(1 for x in ch if x < 0)} of {len(ch)} |")


if __name__ == "__main__":
    main()
