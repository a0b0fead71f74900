#!/usr/bin/python3
"""Lean history: every committed PNG under reports/ is at most 100 kB, and a results folder
(reports/results/<study>/) holds at most 3 (its headline figures; `gpeio report` draws the
rest on demand). Lists every offender with its size or count; exit 1 if any.

  /usr/bin/python3 tests/reports/check_pngs.py [SOURCE_DIR]
"""
import collections
import os
import sys

from tree_files import committed, report, source_dir

MAX_BYTES = 100 * 1024
MAX_PER_FOLDER = 3


def main():
    src = source_dir()
    pngs = committed(src, "reports/*.png", ".png")
    bad = []
    per_folder = collections.defaultdict(list)
    for f in sorted(pngs):
        size = os.path.getsize(os.path.join(src, f))
        if size > MAX_BYTES:
            bad.append(f"{f}: {size} bytes (at most {MAX_BYTES}: re-save it smaller, e.g. fewer colours or dpi)")
        parts = f.split("/")
        if len(parts) >= 4 and parts[1] == "results":
            per_folder["/".join(parts[:3])].append(parts[-1])
    for d, names in sorted(per_folder.items()):
        if len(names) > MAX_PER_FOLDER:
            bad.append(f"{d}/: {len(names)} PNGs (at most {MAX_PER_FOLDER} headline figures): {', '.join(names)}")
    return report("check_pngs", bad, f"{len(pngs)} committed PNGs, {len(bad)} problems")


if __name__ == "__main__":
    sys.exit(main())
