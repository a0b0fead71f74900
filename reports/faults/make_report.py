#!/usr/bin/env python3
"""Runs the fault gate (tests/gate/run_fault_gate.py) and writes reports/faults/fault_gate.md:
per fault and twin the outcome, restarts, accuracy after recovery, with the commit and the
configuration.

  python3 reports/faults/make_report.py --gpeio build/tools/gpeio --work DIR
      [--out reports/faults/fault_gate.md] [--results DIR/fault_gate.json (reuse, no run)]

GPEIO_SHARED_DATA must point at the shared data (the poster scene replays its trajectory).
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
THRESHOLDS = os.path.join(ROOT, "tests", "gate", "fault_thresholds.json")


def describe():
    return subprocess.run(["git", "-C", ROOT, "describe", "--always", "--dirty"],
                          capture_output=True, text=True).stdout.strip()


def fmt(v, spec=".4f"):
    return "-" if v is None else format(v, spec)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--gpeio", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--out", default=os.path.join(HERE, "fault_gate.md"))
    ap.add_argument("--results", default="", help="an existing results JSON: only write the report")
    a = ap.parse_args()
    commit = describe()
    results = a.results or os.path.join(a.work, "fault_gate.json")
    gate_rc = None
    if not a.results:
        cmd = [sys.executable, os.path.join(ROOT, "tests", "gate", "run_fault_gate.py"),
               "--gpeio", a.gpeio, "--scenes", os.path.join(ROOT, "scenes"),
               "--thresholds", THRESHOLDS, "--work", a.work, "--results", results]
        gate_rc = subprocess.run(cmd).returncode
        if gate_rc == 2:
            sys.exit("make_report: the fault gate could not run (exit 2)")
    r = json.load(open(results))
    th = json.load(open(THRESHOLDS))
    c = r["config"]
    L = []
    L.append("# Fault gate: each recording fault on its own, both twins\n")
    L.append(f"Commit `{commit}`. Made by `python3 reports/faults/make_report.py --gpeio "
             "build/tools/gpeio --work DIR` (Release build, `GPEIO_SHARED_DATA` set), which runs "
             "`tests/gate/run_fault_gate.py` with `tests/gate/fault_thresholds.json` (CTest "
             "`gate.faults`, label `faults`).\n")
    L.append(f"Configuration: scene `{c['scene']}`, {c['duration_s']} s, seed {c['seed']}, "
             f"`--no-render` with {', '.join('`' + s + '`' for s in c['sim_set'])}; "
             "`gpeio run` of each twin on `tracks_ideal.txt` with every default, wall-time bound "
             f"{c['run_timeout_s']} s per run; accuracy from `gpeio eval --per-pose --align posyaw` "
             "against `groundtruth_full.txt`, yaw + position fitted on the first 5 s (before every "
             "fault), estimate stamps mapped back to true time with the dataset's `faults.txt`.\n")
    L.append("Ideal tracks, not events: a 20 s events run of both twins per fault costs "
             "rendering and the front-end on ~10^7 events per dataset, far beyond the gate's "
             "budget of ~5 CPU minutes, and the question the gate asks is what the back-end and "
             "the readers do with broken input. On ideal tracks a blackout is a gap of every "
             "observation; `event_burst` and `frozen_frames` change only `events.txt` and the "
             "frames, so here they check that nothing else changes (the fault-free result); "
             "their effect on the event front-end is not measured by this gate.\n")
    L.append("Fault-free runs: " + "; ".join(
        f"{m} RMS position error {fmt(v['rms_m'])} m, {v['restarts']} restarts"
        for m, v in r["clean"].items()) + ".\n")
    L.append("Columns: outcome (`ran`, `refused` = exit 1 with the reader's `file:line` error, "
             "`hang` = killed at the time bound); restarts = lines of `failures.txt`; post RMS = "
             "RMS position error of the poses after the fault's window; fault-free = the same "
             "poses of the fault-free run; difference = RMS distance between the two "
             "trajectories over those poses (a restart that loses the world frame shows here).\n")
    L.append("| fault | injected | twin | outcome | restarts | failures.txt (first) | post RMS m | fault-free m | difference m | wall s |")
    L.append("|---|---|---|---|---|---|---|---|---|---|")
    for name, f in r["faults"].items():
        inj = ", ".join(f"{k} {v}" for k, v in f["fault"].items() if k != "type")
        for m, x in f["methods"].items():
            first = ""
            if x.get("failures"):
                t, why = x["failures"][0]
                first = f"{t:.3f} s: {why}"
            elif x.get("outcome") == "refused":
                first = str(x.get("message", "")).replace(a.work, "DIR").replace("|", "/")
            L.append(f"| {name} | {inj} | {m} | {x['outcome']} | {x.get('restarts', '-')} | {first} | "
                     f"{fmt(x.get('post_rms_m'))} | {fmt(x.get('post_rms_clean_m'))} | "
                     f"{fmt(x.get('post_diff_rms_m'))} | {x['wall_s']:.0f} |")
    L.append("")
    L.append("Expected behaviour per fault (the gate's `expect` and its reason, from the thresholds file):\n")
    for name, spec in th["faults"].items():
        L.append(f"- `{name}`: {spec['expect']}. {spec.get('reason', '')}")
    L.append("")
    if r["gate_failures"]:
        L.append("Gate checks that failed at this commit:\n")
        for g in r["gate_failures"]:
            L.append(f"- {g.replace(a.work, 'DIR')}")
    else:
        L.append("Every gate check passed at this commit.")
    L.append("")
    with open(a.out + ".partial", "w") as o:
        o.write("\n".join(L))
    os.replace(a.out + ".partial", a.out)
    print(f"make_report: wrote {a.out}")
    return 0 if gate_rc in (None, 0) else 1


if __name__ == "__main__":
    sys.exit(main())
