"""The committed files the tree checks read (check_pngs.py, check_report_paths.py)."""
import os
import subprocess
import sys


def source_dir():
    """SOURCE_DIR from the command line, else the checkout holding this file."""
    return sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def committed(src, pattern, ext):
    """Tracked files matching the git pathspec pattern, or outside a checkout every file
    ending in ext on disk (build folders left out); paths relative to src."""
    try:
        out = subprocess.run(["git", "-C", src, "ls-files", "-z", "--", pattern],
                             capture_output=True, text=True, check=True).stdout
        return [f for f in out.split("\0") if f and os.path.isfile(os.path.join(src, f))]
    except (OSError, subprocess.CalledProcessError):
        return [os.path.relpath(os.path.join(r, f), src) for r, _, fs in os.walk(src)
                for f in fs if f.endswith(ext) and "/build" not in r]


def report(tool, problems, summary):
    """Prints each problem and the summary; the exit code (1 if any problem)."""
    for p in problems:
        print(f"{tool}: {p}", file=sys.stderr)
    print(f"{tool}: {summary}")
    return 1 if problems else 0
