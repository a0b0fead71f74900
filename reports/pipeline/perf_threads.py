#!/usr/bin/env python3
"""Where a `gpeio run` spends its CPU, per thread: reads a `perf record` file (flat samples,
no call graph) through `perf script` and prints, per thread, its share of all samples and its
top functions, as markdown. A thread is named by what most of its samples run: the event reader
(gpeio::io), the front-end (gpeio::frontend, gpeio::pipeline) or the back-end (everything else:
the caller's thread, Ceres, LAPACK).

usage: perf_threads.py PERF_DATA [TOP]
"""
import collections
import subprocess
import sys


def thread_name(counter):
    ns = collections.Counter()
    for sym, n in counter.items():
        if sym.startswith("gpeio::io::"):
            ns["event reader"] += n
        elif sym.startswith(("gpeio::frontend::", "gpeio::pipeline::")):
            ns["front-end"] += n
        elif sym.startswith(("gpeio::backend::", "ceres::")):
            ns["back-end (caller's thread)"] += n
    return ns.most_common(1)[0][0] if ns else "other"


def main():
    data = sys.argv[1]
    top = int(sys.argv[2]) if len(sys.argv) > 2 else 15
    out = subprocess.run(["perf", "script", "-i", data, "-F", "tid,ip,sym"],
                         capture_output=True, text=True, check=True).stdout
    per = collections.defaultdict(collections.Counter)
    for line in out.splitlines():
        parts = line.split(None, 2)
        if len(parts) < 2:
            continue
        per[parts[0]][parts[2] if len(parts) > 2 else "[unknown]"] += 1
    total = sum(sum(c.values()) for c in per.values())
    print(f"{total} samples\n")
    print("| thread | share of samples |\n|---|---|")
    order = sorted(per, key=lambda t: -sum(per[t].values()))
    for t in order:
        print(f"| {thread_name(per[t])} | {100 * sum(per[t].values()) / total:.1f} % |")
    for t in order:
        n = sum(per[t].values())
        if n < 0.01 * total:
            continue
        print(f"\n{thread_name(per[t])} ({100 * n / total:.1f} % of all samples):\n")
        print("| function | share of all samples |\n|---|---|")
        for sym, c in per[t].most_common(top):
            print(f"| `{sym[:90]}` | {100 * c / total:.2f} % |")


if __name__ == "__main__":
    main()
