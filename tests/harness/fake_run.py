#!/usr/bin/python3
"""Stand-in for `gpeio run` in the harness tests (montecarlo is given it via --run-exe).

Called as: fake_run.py run --dataset D --method M --out O [--init I] [--tracks T] [--set k=v]...
Writes the `gpeio run` outputs (trajectory.txt, covariance.txt, timing.csv, failures.txt,
run.json) from the dataset's ground truth plus a deterministic perturbation seeded by the
ground-truth content and the method, so identical inputs give identical outputs.
Test hooks (back-end --set keys): fake_fail=1 exits 3; fake_offset=X adds a drift of X m/s;
fake_sleep=S sleeps S seconds first. Env FAKE_RUN_LOG: append one line per invocation.
"""
import argparse
import hashlib
import json
import math
import os
import random
import sys
import time

ap = argparse.ArgumentParser()
ap.add_argument("cmd")
ap.add_argument("--dataset", required=True)
ap.add_argument("--method", required=True)
ap.add_argument("--out", required=True)
ap.add_argument("--init", default="auto")
ap.add_argument("--tracks")
ap.add_argument("--set", action="append", default=[])
a = ap.parse_args()
sets = dict(kv.split("=", 1) for kv in a.set)
if os.environ.get("FAKE_RUN_LOG"):
    with open(os.environ["FAKE_RUN_LOG"], "a") as f:
        f.write(a.out + "\n")
time.sleep(float(sets.get("fake_sleep", os.environ.get("FAKE_RUN_SLEEP", "0"))))
if sets.get("fake_fail") == "1":
    print("fake_run: fake failure requested", file=sys.stderr)
    sys.exit(3)
if a.tracks and not os.path.exists(a.tracks):
    print(f"fake_run: {a.tracks}: no such tracks file", file=sys.stderr)
    sys.exit(2)
gt_path = os.path.join(a.dataset, "groundtruth.txt")
raw = open(gt_path, "rb").read()
gt = []
for line in raw.decode().splitlines():
    if line.strip() and not line.startswith("#"):
        gt.append([float(x) for x in line.split()])
rng = random.Random(hashlib.sha256(raw + a.method.encode() + repr(sorted(sets.items())).encode()).hexdigest())
sigma = 0.01 * float(sets.get("qc_scale", "1"))
drift = float(sets.get("fake_offset", "0"))
part = a.out + ".partial"
os.makedirs(part, exist_ok=True)
t0 = gt[0][0]
traj, cov, timing = [], ["# gpeio pose covariance v1"], [
    "t_s,preint_s,solve_s,marg_s,cov_s,total_s,knots,landmarks,projection_factors,motion_factors,iterations,outliers"]
k, j = 0, 0
bias = [0.0, 0.0, 0.0]
while True:
    t_ns = int(round(t0 * 1e9)) + k * 50_000_000
    while j + 1 < len(gt) and gt[j + 1][0] * 1e9 <= t_ns + 1:
        j += 1
    if t_ns > int(round(gt[-1][0] * 1e9)):
        break
    g = gt[j]
    bias = [b + rng.gauss(0, sigma * 0.3) for b in bias]
    dt = (t_ns - t0 * 1e9) / 1e9
    p = [g[1 + i] + bias[i] + rng.gauss(0, sigma) + (drift * dt if i == 0 else 0) for i in range(3)]
    traj.append(f"{t_ns // 1_000_000_000}.{t_ns % 1_000_000_000:09d} {p[0]:.9f} {p[1]:.9f} {p[2]:.9f} "
                f"{g[4]:.9f} {g[5]:.9f} {g[6]:.9f} {g[7]:.9f}")
    s2 = (2 * sigma) ** 2
    up = []
    for r in range(6):
        for c in range(r, 6):
            up.append(f"{(s2 if r < 3 else 1e-4) if r == c else 0.0:.6g}")
    cov.append(f"{t_ns} " + " ".join(up))
    timing.append(f"{dt:.3f},0.001,{0.004 + 0.001 * math.sin(dt):.4f},0.0005,0.0008,0.0065,20,{40 + k % 7},{300 + 3 * (k % 11)},38,3,{k % 3}")
    k += 1
open(os.path.join(part, "trajectory.txt"), "w").write("\n".join(traj) + "\n")
open(os.path.join(part, "covariance.txt"), "w").write("\n".join(cov) + "\n")
open(os.path.join(part, "timing.csv"), "w").write("\n".join(timing) + "\n")
open(os.path.join(part, "failures.txt"), "w").write("# t_s reason\n")
json.dump({"method": a.method, "dataset": os.path.abspath(a.dataset), "wall_s": 0.01,
           "data_s": gt[-1][0] - t0, "realtime_factor": 100.0, "failures": 0, "fake": True},
          open(os.path.join(part, "run.json"), "w"), indent=2)
if os.path.exists(a.out):
    print(f"fake_run: {a.out} exists", file=sys.stderr)
    sys.exit(2)
os.rename(part, a.out)
