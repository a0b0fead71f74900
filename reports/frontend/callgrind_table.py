#!/usr/bin/env python3
"""Per-function instruction counts of two callgrind runs (before, after) as a markdown table.

Reads `callgrind_annotate` of each file (exclusive instructions per function), names a
function without its argument list, binary and lambdas (a lambda counts to the function that
defines it), and prints the program totals and the functions with at least MIN_SHARE of the
first run's instructions, with the ratio after / before; first, the inclusive counts of the
front-end's entry points (Pipeline::addEvents, Pipeline::addFrame: tracker, detector, feature
manager, frame verification; not the reader nor the tracks writer).

usage: callgrind_table.py BEFORE.out AFTER.out [MIN_SHARE (0.01)]
"""
import re
import subprocess
import sys

LINE = re.compile(r"^\s*([\d,]+)\s+\(\s*[\d.]+%\)\s+(.*)$")


def short_name(sym):
    sym = re.sub(r"\s\[[^\]]*\]$", "", sym)  # the binary
    sym = sym.split(":", 1)[1] if sym.startswith(("???:", ".")) or "/" in sym.split(":", 1)[0] else sym
    sym = sym.split("::{lambda", 1)[0]
    depth, out = 0, []
    for ch in sym:  # drop every argument list and template argument list
        if ch in "(<":
            depth += 1
        elif ch in ")>":
            depth -= 1
        elif depth == 0:
            out.append(ch)
    name = "".join(out).strip()
    for prefix in ("gpeio::frontend::detail::", "gpeio::frontend::", "gpeio::"):
        if name.startswith(prefix):
            return name[len(prefix):]
    return name


FRONTEND = ("Pipeline::addEvents", "Pipeline::addFrame")


def counts(path, inclusive=False):
    args = ["callgrind_annotate", "--threshold=100"] + (["--inclusive=yes"] if inclusive else [])
    run = subprocess.run(args + [path], capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"callgrind_table.py: {path}: callgrind_annotate failed: {run.stderr.strip()}")
    text = run.stdout
    total, per = 0, {}
    for line in text.splitlines():
        m = LINE.match(line)
        if not m:
            continue
        n = int(m.group(1).replace(",", ""))
        if m.group(2).startswith("PROGRAM TOTALS"):
            total = n
            continue
        name = short_name(m.group(2))
        per[name] = per.get(name, 0) + n
    if total == 0:
        sys.exit(f"callgrind_table.py: {path}: no PROGRAM TOTALS line in callgrind_annotate's output")
    return total, per


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    min_share = float(sys.argv[3]) if len(sys.argv) == 4 else 0.01
    (t0, a), (t1, b) = counts(sys.argv[1]), counts(sys.argv[2])
    (_, ia), (_, ib) = counts(sys.argv[1], True), counts(sys.argv[2], True)
    print("| function | before, M instr | after, M instr | after / before |")
    print("|---|---|---|---|")
    print(f"| program total | {t0 / 1e6:.0f} | {t1 / 1e6:.0f} | {t1 / t0:.3f} |")
    f0, f1 = sum(ia.get(n, 0) for n in FRONTEND), sum(ib.get(n, 0) for n in FRONTEND)
    if f0 > 0:
        print(f"| front-end (inclusive: `{FRONTEND[0]}` + `{FRONTEND[1]}`) | {f0 / 1e6:.0f} | "
              f"{f1 / 1e6:.0f} | {f1 / f0:.3f} |")
    for name in sorted(a, key=lambda k: -a[k]):
        if a[name] < min_share * t0:
            break
        after = b.get(name, 0)
        print(f"| `{name}` | {a[name] / 1e6:.0f} | {after / 1e6:.0f} | {after / a[name]:.3f} |")


if __name__ == "__main__":
    main()
