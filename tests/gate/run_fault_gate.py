#!/usr/bin/env python3
"""Fault gate: each recording fault of the simulator (scene key faults:, simulator/README.md
section 8) on its own, in a short simulated sequence, through `gpeio run` of both twins on the
ideal tracks, checked against tests/gate/fault_thresholds.json.

  run_fault_gate.py --gpeio BUILD/tools/gpeio --scenes SRC/scenes --thresholds FILE --work DIR
                    [--only FAULT ...] [--results FILE]

Steps: `gpeio simulate --no-render` of the thresholds file's sequence once without faults and
once per fault (`--set faults=[...]`); `gpeio run` of every method on every dataset, each under
a wall-time bound (subprocess timeout, "run_timeout_s"); `gpeio eval --per-pose` against
groundtruth_full.txt with the yaw + position fit on the first 5 s (before every fault), so a
trajectory that loses its world frame at the fault shows it in the error after the fault.
Estimate stamps on the recorded clock are mapped back to true time with the dataset's
faults.txt before the comparison (a time_jump moves every recorded stamp after it).

Checks per fault and method, each printed as ok / FAIL:
  outcome   "expect": "refuse" -> gpeio run exits non-zero with an error naming the file and
            line ("imu.txt:<line>"); "run" -> it exits 0 within the time bound;
  finite    no nan / inf in trajectory.txt, covariance.txt, states.txt;
  reported  "reported": true -> failures.txt has a line whose time (recorded clock) lies within
            "report_tol_s" of the fault's window;
  continues the trajectory has poses up to within 1 s of the end;
  accuracy  RMS position error after the fault's window (same alignment as above) at most
            "post_rms_m_max", and the restart count (failures.txt lines other than vision
            outages) at most "restarts_max";
  same      (where set) RMS distance to the fault-free trajectory after the fault at most
            "post_diff_rms_m_max" (a fault the run cannot see must change nothing).
Also recorded: the fault-free run's RMS over the same poses, the RMS position difference to the
fault-free trajectory after the fault, the wall time. Results go to --results (JSON) for
reports/faults/make_report.py. Exit 0 when every check passes, 1 when one fails, 2 on a setup
error.
"""
import argparse
import bisect
import json
import math
import os
import re
import subprocess
import sys
import time

import run_gate


def run(cmd, log, timeout=None):
    """Runs cmd with output to log; returns (returncode or None on timeout, wall seconds)."""
    t0 = time.monotonic()
    with open(log, "w") as f:
        try:
            p = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, timeout=timeout)
            rc = p.returncode
        except subprocess.TimeoutExpired:
            rc = None
    return rc, time.monotonic() - t0


def must(cmd, log):
    rc, _ = run(cmd, log)
    if rc != 0:
        sys.stderr.write(f"fault gate: command failed ({rc}): {' '.join(cmd)}\n")
        sys.stderr.write(open(log).read()[-3000:])
        sys.exit(2)


def yaml_flow(d):
    """A fault's dict as a YAML flow map for --set (values are numbers or plain words)."""
    return "{" + ", ".join(f"{k}: {v}" for k, v in d.items()) + "}"


def read_faults_txt(path):
    """[(type, start_s, end_s, recorded_start_s, jump_s)] from a dataset's faults.txt."""
    out = []
    if not os.path.exists(path):
        return out
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        f = line.split()
        jump = float(f[4].split("=")[1]) if f[4].startswith("jump_s=") else 0.0
        out.append((f[0], float(f[1]), float(f[2]), float(f[3]), jump))
    return out


def to_true_time(t_rec, faults):
    """Inverse of the recorded clock: every time_jump whose recorded start is <= t_rec."""
    t = t_rec
    for typ, start, _, rec_start, jump in faults:
        if typ == "time_jump" and t_rec >= rec_start:
            t -= jump
    return t


def map_trajectory(src, dst, faults):
    with open(src) as f, open(dst, "w") as o:
        for line in f:
            if line.startswith("#") or not line.strip():
                o.write(line)
                continue
            p = line.split()
            p[0] = repr(to_true_time(float(p[0]), faults))
            o.write(" ".join(p) + "\n")


def has_non_finite(path):
    bad = re.compile(r"(?i)(?<![a-z])(nan|inf)(?![a-z])")
    with open(path) as f:
        for line in f:
            if not line.startswith("#") and bad.search(line):
                return True
    return False


def read_failures(path):
    out = []
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        t, _, why = line.partition(" ")
        out.append((float(t), why.strip()))
    return out


def restarts(failures):
    """Lines of failures.txt that are estimator failures (each followed by a restart); vision
    outages are reported there too but restart nothing."""
    return len([1 for _, why in failures if not why.startswith("vision outage")])


def per_pose(a, gt, traj, work, tag):
    """{t_ns: position error} after the first-5-s yaw + position fit."""
    ev = os.path.join(work, f"eval_{tag}.json")
    must([a.gpeio, "eval", "--gt", gt, "--est", traj, "--json", ev, "--force", "--no-relative",
          "--per-pose", "--align", "posyaw"], os.path.join(work, f"eval_{tag}.log"))
    r = json.load(open(ev))
    t, e = r["t_ns"], r["windowed"]["trans_per_pose_m"]
    if len(t) != len(e):
        sys.stderr.write(f"fault gate: {ev}: {len(t)} stamps but {len(e)} per-pose errors\n")
        sys.exit(2)
    return dict(zip(t, e))


def read_positions(path, faults):
    out = {}
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        p = line.split()
        out[round(to_true_time(float(p[0]), faults) * 1e9)] = tuple(map(float, p[1:4]))
    return out


def matched_positions(pos, ref, t_from_ns, max_dt_ns=25_000_000):
    """(p, p_ref) for the poses of pos at or after t_from_ns and the nearest pose of ref within
    max_dt_ns (half the knot spacing: a restart may put its knots off the fault-free grid)."""
    times = sorted(ref)
    out = []
    for t in sorted(pos):
        if t < t_from_ns:
            continue
        k = bisect.bisect_left(times, t)
        near = [times[j] for j in (k - 1, k) if 0 <= j < len(times)]
        if near:
            tr = min(near, key=lambda x: abs(x - t))
            if abs(tr - t) <= max_dt_ns:
                out.append((pos[t], ref[tr]))
    return out


def rms(v):
    return math.sqrt(sum(x * x for x in v) / len(v)) if v else float("nan")


def run_sequence(a, th, seq_name, seq, only, failures):
    """The fault-free run and every fault of one sequence of the thresholds file; returns its results."""
    work = os.path.join(a.work, seq_name)
    os.makedirs(work, exist_ok=True)
    from_events = seq["source"] == "events"
    faults = {k: v for k, v in seq["faults"].items() if not only or k in only}

    def simulate(name, fault):
        data = os.path.join(work, "data_" + name)
        sets = ["faults=[" + yaml_flow(fault) + "]"] if fault else []
        cmd = run_gate.simulate_command(a, seq, data, sets)
        if from_events:
            cmd.remove("--no-render")
        must(cmd, os.path.join(work, f"simulate_{name}.log"))
        return data

    def gpeio_run(data, method, name):
        out = os.path.join(work, f"run_{name}_{method}")
        cmd = [a.gpeio, "run", "--dataset", data, "--method", method, "--out", out, "--force", "--quiet"]
        if not from_events:
            cmd += ["--tracks", os.path.join(data, "tracks_ideal.txt")]
        log = os.path.join(work, f"run_{name}_{method}.log")
        rc, wall = run(cmd, log, timeout=th["run_timeout_s"])
        return out, rc, wall, open(log).read()

    def drop_events(data):
        # events.txt is the bulk of a rendered dataset and no check reads it after the runs.
        if from_events and os.path.exists(os.path.join(data, "events.txt")):
            os.remove(os.path.join(data, "events.txt"))

    clean = simulate("clean", None)
    gt = os.path.join(clean, "groundtruth_full.txt")
    methods = th["methods"]
    results = {"config": {k: seq[k] for k in ("source", "scene", "duration_s", "seed", "sim_set")},
               "clean": {}, "faults": {}}
    clean_err, clean_pos = {}, {}
    for m in methods:
        out, rc, wall, log = gpeio_run(clean, m, "clean")
        if rc != 0:
            sys.stderr.write(f"fault gate: the fault-free {seq_name} {m} run failed ({rc}):\n{log[-3000:]}\n")
            sys.exit(2)
        clean_err[m] = per_pose(a, gt, os.path.join(out, "trajectory.txt"), work, f"clean_{m}")
        clean_pos[m] = read_positions(os.path.join(out, "trajectory.txt"), [])
        results["clean"][m] = {"wall_s": wall, "restarts": restarts(read_failures(os.path.join(out, "failures.txt"))),
                               "rms_m": rms(list(clean_err[m].values()))}
        print(f"{seq_name:12s} clean            {m:7s} rms {results['clean'][m]['rms_m']:.4f} m  wall {wall:.1f} s")
    drop_events(clean)

    def check(name, m, what, ok, detail):
        print(f"{seq_name:12s} {name:16s} {m:7s} {what:9s} {'ok  ' if ok else 'FAIL'} {detail}")
        if not ok:
            failures.append(f"{seq_name} {name} {m} {what}: {detail}")
        return ok

    for name, spec in faults.items():
        data = simulate(name, spec["fault"])
        injected = read_faults_txt(os.path.join(data, "faults.txt"))
        _, f_start, f_end, f_rec_start, f_jump = injected[0]
        f_rec_end = f_rec_start + (f_end - f_start)
        res = results["faults"][name] = {"fault": spec["fault"], "expect": spec["expect"],
                                         "reason": spec.get("reason", ""), "methods": {}}
        for m in methods:
            lim = spec.get(m, {})
            out, rc, wall, log = gpeio_run(data, m, name)
            r = res["methods"][m] = {"wall_s": wall, "exit": rc}
            if rc is None:
                r["outcome"] = "hang"
                check(name, m, "outcome", False, f"no exit within {th['run_timeout_s']} s (killed)")
                continue
            if spec["expect"] == "refuse":
                msg = [l for l in log.splitlines() if "imu.txt:" in l]
                r["outcome"] = "refused" if rc != 0 else "ran"
                r["message"] = msg[0].strip() if msg else log.strip().splitlines()[-1:]
                check(name, m, "outcome", rc != 0 and bool(re.search(r"imu\.txt:\d+", log)),
                      f"exit {rc}: {r['message']}")
                continue
            r["outcome"] = "ran" if rc == 0 else "error"
            if not check(name, m, "outcome", rc == 0, f"exit {rc}: {log.strip().splitlines()[-1:]}"):
                continue
            bad = [f for f in ("trajectory.txt", "covariance.txt", "states.txt")
                   if has_non_finite(os.path.join(out, f))]
            check(name, m, "finite", not bad, "non-finite values in " + ", ".join(bad) if bad else "no nan/inf")
            fl = read_failures(os.path.join(out, "failures.txt"))
            r["failures"] = fl
            r["restarts"] = restarts(fl)
            tol = th["report_tol_s"]
            near = [t for t, _ in fl if f_rec_start - tol <= t <= f_rec_end + tol]
            if spec.get("reported"):
                check(name, m, "reported", bool(near),
                      f"failures.txt: {fl[:3]} (window {f_rec_start:.3f}-{f_rec_end:.3f} s recorded)")
            mapped = os.path.join(work, f"traj_{name}_{m}_true_time.txt")
            map_trajectory(os.path.join(out, "trajectory.txt"), mapped, injected)
            pos = read_positions(mapped, [])
            t_last = max(pos) * 1e-9 if pos else 0.0
            check(name, m, "continues", t_last >= seq["duration_s"] - 1.0, f"last pose at {t_last:.2f} s")
            err = per_pose(a, gt, mapped, work, f"{name}_{m}")
            t_after = f_end * 1e9
            post = [e for t, e in err.items() if t >= t_after]
            post_clean = [e for t, e in clean_err[m].items() if t >= t_after]
            diff = [math.dist(p, q) for p, q in matched_positions(pos, clean_pos[m], t_after)]
            r.update({"post_rms_m": rms(post), "post_rms_clean_m": rms(post_clean),
                      "post_diff_rms_m": rms(diff), "post_poses": len(post)})
            lim_rms = lim.get("post_rms_m_max")
            check(name, m, "accuracy", lim_rms is None or (post and r["post_rms_m"] <= lim_rms),
                  f"post-fault rms {r['post_rms_m']:.4f} m (fault-free {r['post_rms_clean_m']:.4f}, "
                  f"difference {r['post_diff_rms_m']:.4f}) limit {lim_rms}")
            lim_diff = lim.get("post_diff_rms_m_max")
            if lim_diff is not None:
                check(name, m, "same", bool(diff) and r["post_diff_rms_m"] <= lim_diff,
                      f"rms difference to the fault-free trajectory {r['post_diff_rms_m']:.2e} m, "
                      f"limit {lim_diff}")
            lim_rs = lim.get("restarts_max")
            check(name, m, "restarts", lim_rs is None or r["restarts"] <= lim_rs,
                  f"{r['restarts']} restart(s), limit {lim_rs}")
        drop_events(data)
    return results


def main():
    ap = argparse.ArgumentParser()
    run_gate.add_common_arguments(ap)
    ap.add_argument("--only", action="append", default=[], help="run only these faults")
    ap.add_argument("--results", default="", help="JSON results (default WORK/fault_gate.json)")
    a, th = run_gate.parse_common(ap)
    known = {f for seq in th["sequences"].values() for f in seq["faults"]}
    unknown = set(a.only) - known
    if unknown:
        sys.stderr.write(f"fault gate: unknown fault(s) {sorted(unknown)}; known: {sorted(known)}\n")
        return 2
    failures = []
    results = {"run_timeout_s": th["run_timeout_s"], "sequences": {}}
    for seq_name, seq in th["sequences"].items():
        if a.only and not set(a.only) & set(seq["faults"]):
            continue
        results["sequences"][seq_name] = run_sequence(a, th, seq_name, seq, a.only, failures)
    results["gate_failures"] = failures
    path = a.results or os.path.join(a.work, "fault_gate.json")
    with open(path + ".partial", "w") as f:
        json.dump(results, f, indent=1)
    os.replace(path + ".partial", path)
    for f in failures:
        print("GATE FAIL " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
