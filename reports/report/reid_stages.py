#!/usr/bin/python3
"""Why lost tracks are not re-identified (reports/frontend/track_set.md, section 10): the
`re-identification:` line of `gpeio track` (its stdout, one file per run) per scene, means over
the runs: tracks banked, revived, and the banked tracks that
expired unrevived by the furthest search step they reached (ReidStage, event_tracker.h).

  /usr/bin/python3 reports/report/reid_stages.py --case SCENE TRACK_LOG [--case ...]
Prints a markdown table; the first line names the commit of the repository it runs from.
"""
import argparse
import collections
import re
import sys

from track_error_process import git_describe

LINE = re.compile(r"re-identification: (\d+) banked, (\d+) revived, (\d+) expired "
                  r"\(furthest step: ([^)]*)\), (\d+) waiting at the end")


def fail(msg):
    sys.exit(f"reid_stages.py: {msg}")


def parse(path):
    try:
        text = open(path).read()
    except OSError as e:
        fail(f"cannot read {path}: {e.strerror}")
    m = LINE.search(text)
    if not m:
        fail(f"{path}: no 're-identification: ...' line of gpeio track")
    steps = collections.OrderedDict()
    for part in m.group(4).split(", "):
        name, _, n = part.rpartition(" ")
        if not name or not n.isdigit():
            fail(f"{path}: cannot read the step '{part}'")
        steps[name] = int(n)
    return {"banked": int(m.group(1)), "revived": int(m.group(2)), "expired": int(m.group(3)),
            "waiting": int(m.group(5))}, steps


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", nargs=2, action="append", metavar=("SCENE", "LOG"), required=True)
    a = ap.parse_args()
    scenes = collections.OrderedDict()
    names = []
    for scene, path in a.case:
        head, steps = parse(path)
        s = scenes.setdefault(scene, {"runs": 0, "head": collections.Counter(), "steps": collections.Counter()})
        s["runs"] += 1
        s["head"].update(head)
        s["steps"].update(steps)
        names += [n for n in steps if n not in names]
    print(f"reid_stages.py at {git_describe()}; per run, means over the runs\n")
    cols = ["banked", "revived", "expired", "waiting"]
    print("| scene | runs | " + " | ".join(cols) + " | " + " | ".join(f"expired: {n}" for n in names) + " |")
    print("|---|---:|" + "---:|" * (len(cols) + len(names)))
    for scene, s in scenes.items():
        n = s["runs"]
        print(f"| {scene} | {n} | " + " | ".join(f"{s['head'][c] / n:.1f}" for c in cols) + " | "
              + " | ".join(f"{s['steps'][k] / n:.1f}" for k in names) + " |")


if __name__ == "__main__":
    main()
