#!/usr/bin/python3
"""Helpers of reports/regenerate.sh (see reports/studies/README.md, "Regenerating a report").

  regenerate_tool.py commands STUDY.yaml          the study's `report:` list, NUL-separated
  regenerate_tool.py smoke STUDY.yaml OUT.yaml    a copy with one seed and 3 s per scene
  regenerate_tool.py diff COMMITTED NEW           compares every file under NEW that also
                                                  exists under COMMITTED; prints a summary

The diff compares markdown tables cell by cell (rows keyed by their leading text cells,
columns by the header), JSON and JSON lines by leaf (numbers exactly), CSV by cell and
anything else by bytes.
It exits 0 whether or not the files differ; 2 on bad input.
"""
import csv
import json
import os
import sys

import yaml

MAX_SHOWN = 8  # changed cells printed per file


def fail(msg):
    print(f"regenerate: error: {msg}", file=sys.stderr)
    sys.exit(2)


def load_study(path):
    try:
        with open(path) as f:
            y = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        fail(f"{path}: {e}")
    if not isinstance(y, dict):
        fail(f"{path}: a study file must be a YAML map")
    return y


def commands(path):
    rep = load_study(path).get("report")
    if not isinstance(rep, list) or not rep or not all(isinstance(c, str) and c.strip() for c in rep):
        fail(f"{path}: key 'report': expected a non-empty list of commands (the ones that make "
             f"its committed tables); this study has none")
    sys.stdout.write("\0".join(rep) + "\0")


def smoke(path, out):
    y = load_study(path)
    base = os.path.dirname(os.path.abspath(path))
    seeds = y.get("seeds")
    first = seeds.get("first", 1) if isinstance(seeds, dict) else (seeds[0] if seeds else 1)
    y["seeds"] = [first]
    y["duration_s"] = 3
    y["timeout_s"] = 300
    # the copy lives elsewhere: paths relative to the study file are made absolute
    if "scene_dir" in y:
        y["scene_dir"] = os.path.join(base, str(y["scene_dir"]))
    y["scenes"] = [os.path.join(base, s) if str(s).endswith(".yaml") and not os.path.isabs(s) else s
                   for s in y.get("scenes", [])]
    if y.get("input", "ideal") == "ideal":  # sparse tracks keep a run to seconds (smoke.yaml)
        y.setdefault("set", {})
        y["set"].setdefault("tracks.num_landmarks", 100)
        y["set"].setdefault("tracks.max_rate_hz", 40)
    for k, v in list(y.get("sweeps", {}).items()):  # one value per sweep
        y["sweeps"][k] = v[:1]
    with open(out, "w") as f:
        yaml.safe_dump(y, f, sort_keys=False)


def is_number(s):
    try:
        float(s.replace("%", "").strip())
        return True
    except ValueError:
        return False


def md_tables(path):
    """[(header, {row key: [cells]})] of every table of a markdown file."""
    tables, cur = [], None
    with open(path, errors="replace") as f:
        for line in f:
            line = line.strip()
            if not line.startswith("|"):
                cur = None
                continue
            cells = [c.strip() for c in line.strip("|").split("|")]
            if cur is None:
                cur = (cells, {})
                tables.append(cur)
            elif all(set(c) <= set("-: ") for c in cells):
                continue
            else:
                n = 0
                while n < len(cells) and not any(ch.isdigit() for ch in cells[n]):
                    n += 1
                key = " / ".join(cells[:max(n, 1)])
                while key in cur[1]:
                    key += "'"
                cur[1][key] = cells
    return tables


def diff_md(a, b):
    ta, tb = md_tables(a), md_tables(b)
    changes, cells = [], 0
    if len(ta) != len(tb):
        changes.append(f"{len(ta)} tables committed, {len(tb)} made")
    for (ha, ra), (hb, rb) in zip(ta, tb):
        for key in ra.keys() - rb.keys():
            changes.append(f"row '{key}' missing")
        for key in rb.keys() - ra.keys():
            changes.append(f"row '{key}' new")
        for key in ra.keys() & rb.keys():
            for i, (x, y) in enumerate(zip(ra[key], rb[key])):
                cells += 1
                if x != y:
                    col = hb[i] if i < len(hb) else str(i)
                    changes.append(f"'{key}', '{col}': {x} -> {y}")
    return changes, cells, "cells"


def leaves(j, prefix=""):
    if isinstance(j, dict):
        for k, v in j.items():
            yield from leaves(v, f"{prefix}.{k}" if prefix else str(k))
    elif isinstance(j, list):
        for i, v in enumerate(j):
            yield from leaves(v, f"{prefix}[{i}]")
    else:
        yield prefix, j


def load_json(path):
    """A JSON file, or a JSON-lines file (.jsonl) as the list of its rows."""
    with open(path) as f:
        if path.endswith(".jsonl"):
            return [json.loads(line) for line in f if line.strip()]
        return json.load(f)


def diff_json(a, b):
    try:
        la, lb = dict(leaves(load_json(a))), dict(leaves(load_json(b)))
    except (OSError, ValueError) as e:
        return [f"unreadable JSON: {e}"], 0, "values"
    changes = [f"'{k}' missing" for k in la.keys() - lb.keys()]
    changes += [f"'{k}' new" for k in lb.keys() - la.keys()]
    both = la.keys() & lb.keys()
    changes += [f"'{k}': {la[k]} -> {lb[k]}" for k in sorted(both) if la[k] != lb[k]]
    return changes, len(both), "values"


def diff_csv(a, b):
    ra, rb = list(csv.reader(open(a))), list(csv.reader(open(b)))
    changes, cells = [], 0
    if len(ra) != len(rb):
        changes.append(f"{len(ra)} rows committed, {len(rb)} made")
    head = ra[0] if ra else []
    for r, (x, y) in enumerate(zip(ra, rb)):
        for c, (u, v) in enumerate(zip(x, y)):
            cells += 1
            if u != v:
                changes.append(f"row {r}, '{head[c] if c < len(head) else c}': {u} -> {v}")
    return changes, cells, "cells"


def diff(committed, new):
    compared = same = 0
    made_only = 0
    for root, _, files in os.walk(new):
        for name in sorted(files):
            b = os.path.join(root, name)
            rel = os.path.relpath(b, new)
            a = os.path.join(committed, rel)
            if not os.path.isfile(a):
                made_only += 1
                continue
            compared += 1
            ext = os.path.splitext(name)[1]
            if ext == ".md":
                changes, n, unit = diff_md(a, b)
            elif ext in (".json", ".jsonl"):
                changes, n, unit = diff_json(a, b)
            elif ext == ".csv":
                changes, n, unit = diff_csv(a, b)
            else:
                changes = [] if open(a, "rb").read() == open(b, "rb").read() else ["bytes differ"]
                n, unit = 1, "file"
            if not changes:
                same += 1
                print(f"  same     {rel} ({n} {unit})")
                continue
            print(f"  CHANGED  {rel}: {len(changes)} of {n} {unit} differ")
            for c in changes[:MAX_SHOWN]:
                print(f"             {c}")
            if len(changes) > MAX_SHOWN:
                print(f"             ... {len(changes) - MAX_SHOWN} more")
    print(f"regenerate: {compared} committed files compared, {same} the same, "
          f"{compared - same} changed; {made_only} files made that are not committed")
    if compared == 0:
        print("regenerate: no file the commands made is committed under the results folder")


def main():
    if len(sys.argv) == 2 and sys.argv[1] in ("-h", "--help"):
        print(__doc__)
    elif len(sys.argv) >= 3 and sys.argv[1] == "commands":
        commands(sys.argv[2])
    elif len(sys.argv) == 4 and sys.argv[1] == "smoke":
        smoke(sys.argv[2], sys.argv[3])
    elif len(sys.argv) == 4 and sys.argv[1] == "diff":
        diff(sys.argv[2], sys.argv[3])
    else:
        fail("usage: regenerate_tool.py commands STUDY.yaml | smoke STUDY.yaml OUT.yaml | "
             "diff COMMITTED NEW")


if __name__ == "__main__":
    main()
