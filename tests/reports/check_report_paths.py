#!/usr/bin/python3
"""Every `reports/studies/X.yaml` and `reports/results/X[/...]` path named in a committed
markdown file exists. A reference to a deleted one names the commit it can be read at, in
git's form COMMIT:PATH (`git show 108c1e5:reports/results/fej`), and must exist there.
Upper-case placeholders (reports/results/NAME) are not paths; a glob (reports/results/whole_*)
must match something.
Lists each missing path with the file and line naming it; exit 1 if any.

  /usr/bin/python3 tests/reports/check_report_paths.py [SOURCE_DIR]
"""
import glob
import os
import re
import subprocess
import sys

from tree_files import committed, report, source_dir

PATH = re.compile(r"(?:\b([0-9a-f]{7,40}):)?"
                  r"(reports/(?:studies/[A-Za-z0-9_.-]+\.yaml|results/[A-Za-z0-9_.*/-]*[A-Za-z0-9_*]))")


def is_placeholder(p):
    return any(re.fullmatch(r"[A-Z_]+(\.[a-z]+)?", part) for part in p.split("/")[2:])


def exists_at(src, commit, path):
    return subprocess.run(["git", "-C", src, "cat-file", "-e", f"{commit}:{path}"],
                          capture_output=True).returncode == 0


def main():
    src = source_dir()
    missing, named = [], 0
    for md in committed(src, "*.md", ".md"):
        with open(os.path.join(src, md), errors="replace") as f:
            for n, line in enumerate(f, 1):
                for commit, p in PATH.findall(line):
                    p = p.rstrip(".")
                    if is_placeholder(p):
                        continue
                    named += 1
                    if commit:
                        if not exists_at(src, commit, p):
                            missing.append(f"{md}:{n}: '{commit}:{p}' does not exist at commit {commit}")
                        continue
                    full = os.path.join(src, p)
                    ok = glob.glob(full) if "*" in p else os.path.exists(full)
                    if not ok:
                        missing.append(f"{md}:{n}: '{p}' does not exist")
    return report("check_report_paths", missing,
                  f"{named} study / results paths named in markdown files, {len(missing)} missing")


if __name__ == "__main__":
    sys.exit(main())
