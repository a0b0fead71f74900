#!/usr/bin/python3
"""Monte-Carlo NEES per time block, split into yaw, tilt and position, beside the ground truth's
angular rate: where an orientation excess comes from (reports/eval/ground_truth_interpolation.md).

  /usr/bin/python3 reports/report/nees_blocks.py --gpeio build/tools/gpeio \\
      "STUDY/runs/poster_gp-imu_s*" [--block 5] [--interp hermite|linear] [--t-offset 0]

Each run folder holds dataset/groundtruth_full.txt (t_ns p q v_w omega_b biases),
run/trajectory.txt and run/covariance.txt (a `gpeio montecarlo` run). The alignment is
`gpeio eval --align posyaw` on the first 5 s (the fit gpeio computes; only its transform is
used; --align posyaw-first fits the first pose only, the estimator's own gauge). The ground truth is interpolated at each estimate time (plus --t-offset seconds) by cubic
Hermite with its velocities (as `gpeio eval` does) or by linear position / SLERP rotation.
Errors are the body-frame right perturbation T_true = T_est Exp([rho; phi]) of covariance.txt;
yaw is phi along the world up axis seen in the body frame (1 dof), tilt the rest (2 dof).
Printed per block: RMS angular rate of the ground truth (rad/s), mean over runs and steps of the
yaw (1 dof), tilt (2 dof), orientation (3 dof) and position (3 dof) NEES, and the mean yaw and
tilt sigmas (deg).
"""
import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tilt_nees import load_cov, quat_to_R  # noqa: E402


def hat(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def so3_exp(w):
    th = np.linalg.norm(w)
    K = hat(w)
    if th < 1e-12:
        return np.eye(3) + K
    return np.eye(3) + np.sin(th) / th * K + (1 - np.cos(th)) / th ** 2 * K @ K


def so3_log(R):
    a = np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1))
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return w * (0.5 if a < 1e-9 else a / (2 * np.sin(a)))


def jr_inv(p):
    th = np.linalg.norm(p)
    K = hat(p)
    if th < 1e-9:
        return np.eye(3) + 0.5 * K
    return np.eye(3) + 0.5 * K + (1 / th ** 2 - (1 + np.cos(th)) / (2 * th * np.sin(th))) * K @ K


def interpolate(gt, t, hermite):
    """Pose (R, p) of groundtruth_full rows gt at t seconds."""
    tg = gt[:, 0] * 1e-9
    j = int(np.clip(np.searchsorted(tg, t), 1, len(tg) - 1))
    dt = tg[j] - tg[j - 1]
    u = (t - tg[j - 1]) / dt
    R0, R1 = quat_to_R(gt[j - 1, 4:8]), quat_to_R(gt[j, 4:8])
    p0, p1 = gt[j - 1, 1:4], gt[j, 1:4]
    phi = so3_log(R0.T @ R1)
    if not hermite:
        return R0 @ so3_exp(u * phi), (1 - u) * p0 + u * p1
    h00, h10 = 2 * u ** 3 - 3 * u ** 2 + 1, u ** 3 - 2 * u ** 2 + u
    h01, h11 = -2 * u ** 3 + 3 * u ** 2, u ** 3 - u ** 2
    tangent = h10 * dt * gt[j - 1, 11:14] + h01 * phi + h11 * dt * jr_inv(phi) @ gt[j, 11:14]
    p = h00 * p0 + h10 * dt * gt[j - 1, 8:11] + h01 * p1 + h11 * dt * gt[j, 8:11]
    return R0 @ so3_exp(tangent), p


def alignment(gpeio, gt_path, est_path, method):
    with tempfile.TemporaryDirectory() as td:
        js = os.path.join(td, "e.json")
        subprocess.run([gpeio, "eval", "--gt", gt_path, "--est", est_path, "--align", method,
                        "--no-relative", "--json", js], check=True, stdout=subprocess.DEVNULL)
        al = json.load(open(js))["windowed"]["alignment"]
    return quat_to_R(al["q_gt_est_xyzw"]), np.array(al["t_gt_est_xyz"])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="run folders (globs are expanded)")
    ap.add_argument("--gpeio", required=True)
    ap.add_argument("--block", type=float, default=10.0, help="block length [s]")
    ap.add_argument("--interp", choices=["hermite", "linear"], default="hermite")
    ap.add_argument("--align", choices=["posyaw", "posyaw-first"], default="posyaw",
                    help="gpeio eval --align: yaw + position on the first 5 s or the first pose")
    ap.add_argument("--t-offset", type=float, default=0.0, help="added to estimate times [s]")
    a = ap.parse_args()
    runs = sorted(r for pat in a.runs for r in glob.glob(pat))
    if not runs:
        sys.exit("no run folders match")
    blocks, gt, t_first = {}, None, None
    for r in runs:
        gt_path = os.path.join(r, "dataset", "groundtruth_full.txt")
        est_path = os.path.join(r, "run", "trajectory.txt")
        Ra, ta = alignment(a.gpeio, gt_path, est_path, a.align)
        gt = np.loadtxt(gt_path)
        est = np.loadtxt(est_path)
        cov = load_cov(os.path.join(r, "run", "covariance.txt"))
        t_first = est[0, 0]
        for e in est:
            k = int(round(e[0] * 1e9))
            if k not in cov:
                continue
            C = cov[k]
            Re, pe = Ra @ quat_to_R(e[4:8]), Ra @ e[1:4] + ta
            Rg, pg = interpolate(gt, e[0] + a.t_offset, a.interp == "hermite")
            phi, rho = so3_log(Re.T @ Rg), Re.T @ (pg - pe)
            up = Re.T[:, 2]
            Co = C[3:, 3:]
            U = np.linalg.svd(np.eye(3) - np.outer(up, up))[0][:, :2]
            tilt, Ct = U.T @ phi, U.T @ Co @ U
            b = int((e[0] - t_first) // a.block)
            blocks.setdefault(b, []).append((
                (up @ phi) ** 2 / (up @ Co @ up), tilt @ np.linalg.solve(Ct, tilt),
                phi @ np.linalg.solve(Co, phi), rho @ np.linalg.solve(C[:3, :3], rho),
                np.degrees(np.sqrt(up @ Co @ up)), np.degrees(np.sqrt(np.trace(Ct)))))
    tg = gt[:, 0] * 1e-9
    rate = np.array([np.linalg.norm(so3_log(quat_to_R(gt[i - 1, 4:8]).T @ quat_to_R(gt[i, 4:8])))
                     / (tg[i] - tg[i - 1]) for i in range(1, len(gt))])
    print(f"# {len(runs)} runs, alignment {a.align}, interpolation {a.interp}, "
          f"t-offset {a.t_offset} s")
    print("| block (s) | rate (rad/s) | yaw (1) | tilt (2) | orientation (3) | position (3) | "
          "yaw sigma (deg) | tilt sigma (deg) |")
    print("|---|---|---|---|---|---|---|---|")
    for b in sorted(blocks):
        v = np.array(blocks[b])
        t0 = t_first + b * a.block
        m = (tg[1:] >= t0) & (tg[1:] < t0 + a.block)
        print(f"| {t0:.0f}-{t0 + a.block:.0f} | {np.sqrt(np.mean(rate[m] ** 2)):.2f} | "
              + " | ".join(f"{x:.2f}" for x in v[:, :4].mean(axis=0))
              + f" | {v[:, 4].mean():.3f} | {v[:, 5].mean():.3f} |")
    v = np.concatenate([np.array(x) for x in blocks.values()])
    print("| all | | " + " | ".join(f"{x:.2f}" for x in v[:, :4].mean(axis=0)) + " | | |")


if __name__ == "__main__":
    main()
