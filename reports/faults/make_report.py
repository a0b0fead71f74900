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
import re
import resource
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
THRESHOLDS = os.path.join(ROOT, "tests", "gate", "fault_thresholds.json")


FINDINGS = """## What the readers and `gpeio run` do, and what would be right

- `imu_duplicate`: an exact repeat (same stamp, same six values) carries no information: the
  ECD reader drops it when `gpeio run` reads the dataset, which prints one warning with the
  count and the first line and writes `imu_repairs` to run.json; the run is then identical to
  the fault-free one (difference 0 in the table). A repeated stamp with other values is still
  refused (`imu.txt:<line>: timestamp ... is repeated`): which sample is true is unknown.
- `imu_out_of_order`: a swapped neighbour pair (a sample older than the previous one but newer
  than the one before that) is put back in order, counted and warned about the same way; the
  run is identical to the fault-free one. A larger disorder stays an error naming the line (it
  is not a transport swap but a broken clock or two files concatenated).
- `nan_imu`: refused with the line and the column (`non-finite value 'nan' in column az`; the
  column named is the last NaN of the accelerometer triple because the three fields are parsed
  in an unspecified order). Right as is: dropping NaN samples would turn corrupt data into a
  silent gap. The estimator's own `addImu` check is a second line of defence.
- `imu_dropout`: reported in `failures.txt` at the gap's end with its length, one restart,
  warm: the state is dead-reckoned across the gap on IMU samples interpolated in a straight
  line between the two sides. The run ends and the trajectory continues, but it carries the
  dead-reckoning error to the end: the restart clears the landmarks, so nothing after the gap
  can pull the pose back to the world frame the data still share (the same landmarks are seen
  before and after). What the estimator does wrong: it should keep the landmarks (and their
  anchors) across a warm restart after a short IMU gap, with the gap's covariance, so vision
  re-anchors the pose.
- `time_jump`: to the estimator a forward step of every stream's clock is an IMU gap, handled
  as a dropout: dead-reckoned over an interval in which, on the true clock, no time passed,
  which gives the largest post-fault error of the gate. A step is visible in the data: every
  stream jumps at the same instant, and the feature tracks are continuous across it (no image
  motion over the "gap"). It should be reported as a clock step and the stamps after it
  corrected (or the run refused with the time of the step), not dead-reckoned.
- `blackout`: bridged by the IMU with no restart, in the same world frame (post-fault errors
  in the tables), and reported in `failures.txt` as a vision outage (`runPipeline` notes every
  stretch of more than 0.5 s of data without an observation): on ideal tracks from the
  blackout's start for its length, through the front-end from the last observation the
  front-end released before it (tracks are released in pieces, so a little earlier) until it
  tracks again after the blackout. Restarts in the tables do not count these lines.
- `event_burst`: on ideal tracks nothing changes (identical trajectories); through the event
  front-end the run continues without a restart, with a larger error after the burst. The
  burst (about 7 M events/s with the scene's own) outruns the front-end's budget of 4 M events
  per second of data: after 0.25 s of modelled lag the events beyond the budget are decimated,
  counted in run.json `frontend_backlog` and warned about (estimator/pipeline/README.md,
  "Backlog"); memory stays flat either way (the buffers are bounded). The front-end loses
  every track in the noise (post-fault errors equal to the blackout's), so `failures.txt`
  reports a vision outage over the burst, as for the blackout.
- `frozen_frames`: on ideal tracks nothing changes; through the event front-end the error after
  the frozen frames is the largest of the event faults. Likely cause (not measured here): the
  front-end checks every live track against each new frame, and a repeated image asks it to
  align moving features to a stale picture. A frame identical to the previous one (same
  pixels) should be skipped and counted. The tracks the stale frames kill leave a vision
  outage in `failures.txt`, the only trace of this fault in the outputs.
- No fault gave a NaN in any output, and with the IMU gap restart fix (estimator, in main) no
  run hangs; before it, `imu_dropout` at 10 s of 20 s was killed at the time bound for both
  twins.
- Writers: input validation on another branch makes `io::writeEcdImu` refuse non-finite
  samples; when it lands, `gpeio simulate` cannot write a `nan_imu` dataset any more (the
  simulator's own output is unaffected, its unit tests still pass). `writeEcdImu` will need an
  explicit opt-in for injected NaN, used by `gpeio simulate` only when the scene has a
  `nan_imu` fault.
"""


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
    cpu_note = ""
    if not a.results:
        cmd = [sys.executable, os.path.join(ROOT, "tests", "gate", "run_fault_gate.py"),
               "--gpeio", a.gpeio, "--scenes", os.path.join(ROOT, "scenes"),
               "--thresholds", THRESHOLDS, "--work", a.work, "--results", results]
        gate_rc = subprocess.run(cmd).returncode
        # CPU of the gate and every program it ran (all waited-for children of this process).
        ru = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu_note = (f" This run of the gate used {ru.ru_utime + ru.ru_stime:.0f} CPU s "
                    f"({ru.ru_utime:.0f} s user, {ru.ru_stime:.0f} s system) over all its programs.")
        if gate_rc == 2:
            sys.exit("make_report: the fault gate could not run (exit 2)")
    r = json.load(open(results))
    th = json.load(open(THRESHOLDS))
    L = []
    L.append("# Fault gate: each recording fault on its own, both twins\n")
    L.append(f"Commit `{commit}`. Made by `python3 reports/faults/make_report.py --gpeio "
             "build/tools/gpeio --work DIR` (Release build, `GPEIO_SHARED_DATA` set), which runs "
             "`tests/gate/run_fault_gate.py` with `tests/gate/fault_thresholds.json` (the same "
             "command as CTest `gate.faults`, label `faults`)." + cpu_note + " One fault alone: "
             "`python3 tests/gate/run_fault_gate.py --gpeio build/tools/gpeio --scenes scenes "
             "--thresholds tests/gate/fault_thresholds.json --work DIR --only blackout`.\n")
    L.append("Every run is `gpeio run` of one twin with every default under a wall-time bound of "
             f"{r['run_timeout_s']} s. Accuracy from `gpeio eval --per-pose --align posyaw` against "
             "`groundtruth_full.txt`, yaw + position fitted on the first 5 s (before every fault), "
             "estimate stamps mapped back to true time with the dataset's `faults.txt`; so a "
             "trajectory that leaves its world frame at the fault shows it after the fault.\n")
    L.append("Two sequences. **ideal_tracks**: every fault, `--no-render`, the twins on "
             "`tracks_ideal.txt`: it asks what the readers and the back-end do with broken input; "
             "a blackout is a gap of every observation there, and "
             "`event_burst` / `frozen_frames`, which change only `events.txt` and the frames, must "
             "leave the run identical. **events**: the three faults of the event and frame "
             "streams, rendered, through the event front-end; shorter, because rendering and the "
             "front-end on every event cost far more per simulated second than ideal tracks, so the "
             "whole gate stays within a few CPU minutes.\n")
    L.append("Columns: outcome (`ran`; `refused` = exit 1 with the reader's `file:line` error; "
             "`hang` = killed at the bound); restarts = lines of `failures.txt` other than vision "
             "outages; post RMS = RMS "
             "position error of the poses after the fault's window; fault-free = the same poses "
             "of the fault-free run; difference = RMS distance between the two trajectories over "
             "those poses.\n")
    for seq_name, seq in r["sequences"].items():
        c = seq["config"]
        sets = ", ".join("`" + x + "`" for x in c["sim_set"]) or "no overrides"
        L.append(f"## {seq_name}\n")
        L.append(f"Scene `{c['scene']}`, {c['duration_s']} s, seed {c['seed']}, {sets}, "
                 f"observations from {'the event front-end' if c['source'] == 'events' else 'tracks_ideal.txt'}. "
                 "Fault-free: " + "; ".join(
                     f"{m} RMS position error {fmt(v['rms_m'])} m, {v['restarts']} restarts"
                     for m, v in seq["clean"].items()) + ".\n")
        L.append("| fault | injected | twin | outcome | restarts | failures.txt (first) | post RMS m | fault-free m | difference m | wall s |")
        L.append("|---|---|---|---|---|---|---|---|---|---|")
        for name, f in seq["faults"].items():
            inj = ", ".join(f"{k} {v}" for k, v in f["fault"].items() if k != "type")
            for m, x in f["methods"].items():
                first = ""
                if x.get("failures"):
                    t, why = x["failures"][0]
                    first = f"{t:.3f} s: {why}"
                elif x.get("outcome") == "refused":
                    first = str(x.get("message", "")).replace(a.work, "DIR").replace("|", "/")
                    first = re.sub(r"\S*/(imu\.txt:\d+)", r"\1", first)
                L.append(f"| {name} | {inj} | {m} | {x['outcome']} | {x.get('restarts', '-')} | {first} | "
                         f"{fmt(x.get('post_rms_m'))} | {fmt(x.get('post_rms_clean_m'))} | "
                         f"{fmt(x.get('post_diff_rms_m'))} | {x['wall_s']:.0f} |")
        L.append("")
        L.append("Expected per fault (the thresholds file's `expect` and reason):\n")
        for name, spec in th["sequences"][seq_name]["faults"].items():
            L.append(f"- `{name}`: {spec['expect']}. {spec.get('reason', '')}")
        L.append("")
    L.append(FINDINGS)
    if r["gate_failures"]:
        L.append("Gate checks that failed at this commit:\n")
        for g in r["gate_failures"]:
            L.append("- " + re.sub(r"/\S*/", "", g))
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
