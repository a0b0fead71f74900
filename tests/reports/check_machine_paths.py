#!/usr/bin/python3
"""No committed text file holds an absolute path of the machine it was made on (a home, a
scratch or temporary folder): outputs name paths relative to their folder or to the
repository. Lists each hit with its file and line; exit 1 if any.

  /usr/bin/python3 tests/reports/check_machine_paths.py [SOURCE_DIR]
"""
import os
import re

from tree_files import committed, report, source_dir

# a path starting at the root with one of these folders, not inside a longer path or a URL
MACHINE = re.compile(r"(?:^|[^A-Za-z0-9_.~/:-])(/(?:home|root|tmp|work|mnt|scratch|Users)/[^\s'\"`)]*)")


def main():
    src = source_dir()
    hits, files = [], 0
    for f in committed(src, ".", ""):
        try:
            with open(os.path.join(src, f), encoding="utf-8") as fh:
                lines = fh.readlines()
        except (UnicodeDecodeError, OSError):
            continue  # binary files
        files += 1
        for n, line in enumerate(lines, 1):
            for p in MACHINE.findall(line):
                hits.append(f"{f}:{n}: '{p}' is an absolute path of a machine")
    return report("check_machine_paths", hits, f"{files} committed text files, {len(hits)} machine paths")


if __name__ == "__main__":
    raise SystemExit(main())
