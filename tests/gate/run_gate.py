#!/usr/bin/env python3
"""CI correctness gate: a short simulated run of both back-end twins on ideal tracks, checked
against the thresholds recorded in tests/gate/thresholds.json.

  run_gate.py --gpeio BUILD/tools/gpeio --scenes SRC/scenes --thresholds FILE --work DIR
              [--sim-set key=value ...] [--expect-fail]

Steps: `gpeio simulate --no-render` (IMU, ground truth, tracks_ideal.txt; the thresholds file's
"sim_set" entries are passed as --set), `gpeio run` for each method (automatic
initialisation), `gpeio eval` against groundtruth_full.txt (its velocities give the Hermite
association; accuracy after yaw + position fitted on the first 5 s by default, roll and
pitch stay as estimated; NEES with the covariance file under eval's default gauge, the first
pose's yaw and position). Checks per method: position RMS (m and % of path), orientation RMS (deg), and
the time-averaged position and orientation NEES below a ceiling (3 dof each; a consistent
estimator averages 3). Determinism: the first method is run a second time and its trajectory
and covariance files must be byte-identical. `gpeio bench-backend` runs 2 s of CT-IMU with and
without the WNOA segment cache, whose trajectories must be identical.

Exit 0 when every check passes, 1 when one fails (each failure printed as GATE FAIL ...), 2 on
a setup error. With --expect-fail the meaning flips for the threshold checks (exit 0 when at
least one trips): the injected-regression test uses it with doubled pixel noise.
"""
import argparse
import filecmp
import json
import os
import subprocess
import sys


def run(cmd, log):
    with open(log, "w") as f:
        p = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if p.returncode != 0:
        sys.stderr.write(f"gate: command failed ({p.returncode}): {' '.join(cmd)}\n")
        sys.stderr.write(open(log).read()[-3000:])
        sys.exit(2)


def add_common_arguments(ap):
    """The options every gate script takes (this one and run_fault_gate.py)."""
    ap.add_argument("--gpeio", required=True)
    ap.add_argument("--scenes", required=True)
    ap.add_argument("--thresholds", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--shared-data-default", default="",
                    help="GPEIO_SHARED_DATA to use when the environment does not set it")


def parse_common(ap):
    """Parses the arguments, sets GPEIO_SHARED_DATA if unset, makes --work; returns (args, thresholds)."""
    a = ap.parse_args()
    if not os.environ.get("GPEIO_SHARED_DATA") and a.shared_data_default:
        os.environ["GPEIO_SHARED_DATA"] = a.shared_data_default
    os.makedirs(a.work, exist_ok=True)
    return a, json.load(open(a.thresholds))


def simulate_command(a, th, data, sets):
    """`gpeio simulate --no-render` of the thresholds file's scene, length, seed and sim_set."""
    sim = [a.gpeio, "simulate", "--scene", os.path.join(a.scenes, th["scene"] + ".yaml"),
           "--duration", str(th["duration_s"]), "--seed", str(th["seed"]), "--out", data,
           "--no-render", "--force"]
    for s in th.get("sim_set", []) + sets:
        sim += ["--set", s]
    return sim


def main():
    ap = argparse.ArgumentParser()
    add_common_arguments(ap)
    ap.add_argument("--sim-set", action="append", default=[])
    ap.add_argument("--expect-fail", action="store_true")
    a, th = parse_common(ap)
    data = os.path.join(a.work, "data")
    sim = simulate_command(a, th, data, a.sim_set)
    run(sim, os.path.join(a.work, "simulate.log"))

    failures = []
    results = {}
    for i, (method, lim) in enumerate(th["methods"].items()):
        out = os.path.join(a.work, "run_" + method)
        cmd = [a.gpeio, "run", "--dataset", data, "--tracks", os.path.join(data, "tracks_ideal.txt"),
               "--method", method, "--out", out, "--force", "--quiet"]
        run(cmd, os.path.join(a.work, f"run_{method}.log"))
        ev = os.path.join(a.work, f"eval_{method}.json")
        run([a.gpeio, "eval", "--gt", os.path.join(data, "groundtruth_full.txt"), "--est",
             os.path.join(out, "trajectory.txt"), "--cov", os.path.join(out, "covariance.txt"),
             "--json", ev, "--force", "--no-relative", "--align", th.get("align", "posyaw")], os.path.join(a.work, f"eval_{method}.log"))
        r = json.load(open(ev))
        w = r["windowed"]
        got = {
            "pos_rms_m": w["trans_m"]["rmse"],
            "pos_rms_pct": w["trans_rmse_pct_of_length"],
            "rot_rms_deg": w["rot_deg"]["rmse"],
            "nees_pos": r["nees"]["mean_pos"],
            "nees_rot": r["nees"]["mean_ori"],
        }
        results[method] = got
        for key, value in got.items():
            limit = lim.get(key + "_max")
            status = "ok" if limit is None or value <= limit else "FAIL"
            print(f"{method:7s} {key:12s} {value:10.4f}  limit {limit}  {status}")
            if status == "FAIL":
                failures.append(f"{method} {key} = {value:.4f} > {limit}")
        if i == 0:  # determinism
            out2 = out + "_repeat"
            run(cmd[:cmd.index("--out") + 1] + [out2, "--force", "--quiet"],
                os.path.join(a.work, f"run_{method}_repeat.log"))
            for f in ("trajectory.txt", "covariance.txt", "states.txt"):
                if not filecmp.cmp(os.path.join(out, f), os.path.join(out2, f), shallow=False):
                    print(f"GATE FAIL determinism: {method} {f} differs between two runs")
                    return 1
            print(f"{method:7s} determinism  identical trajectory.txt, covariance.txt and states.txt")
    if not a.expect_fail and "ct-imu" in th["methods"]:
        # The benchmark program end to end (and CT-IMU's shared WNOA segment): 2 s of the same
        # data with and without the segment cache must give identical trajectories.
        log = os.path.join(a.work, "bench_backend.log")
        run([a.gpeio, "bench-backend", "--dataset", data, "--tracks",
             os.path.join(data, "tracks_ideal.txt"), "--method", "ct-imu", "--variant",
             "ct_segment_cache=0", "--max-duration", "2", "--rounds", "1", "--no-covariance"], log)
        if "trajectories identical: yes" not in open(log).read():
            print("GATE FAIL bench-backend: ct_segment_cache=0 changed the CT-IMU trajectory")
            return 1
        print("ct-imu  bench-backend identical trajectory with and without the segment cache")
    json.dump(results, open(os.path.join(a.work, "gate_results.json"), "w"), indent=2)
    for f in failures:
        print("GATE FAIL " + f)
    if a.expect_fail:
        if failures:
            print(f"gate: the injected regression tripped {len(failures)} check(s), as expected")
            return 0
        print("gate: the injected regression was NOT detected")
        return 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
