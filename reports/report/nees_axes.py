#!/usr/bin/python3
"""Where a run's position and orientation NEES come from: the error per body axis over its
sigma, the joint 6-dof pose NEES against the sum of the 3-dof ones, and how strongly the
estimator's covariance couples position and orientation.

  /usr/bin/python3 reports/report/nees_axes.py "STUDY/runs/shapes_gp-imu_s*" [--step 5] [--span 0 1]

Each run folder holds dataset/groundtruth_full.txt, run/trajectory.txt and run/covariance.txt
(a `gpeio montecarlo` run, or folders linking a dataset and a `gpeio run` output). Yaw and
position are aligned on the first estimate (the estimator's gauge, as gauge_decomp.py and
`gpeio eval --align posyaw-first`); the ground truth is interpolated by cubic Hermite with its
velocities. Errors are the body-frame right perturbation T_true = T_est Exp([rho; phi]) of
covariance.txt. Printed per glob, averaged over runs and over every --step-th estimate:
- NEES6 (6 dof) and the position / orientation NEES (3 dof each; their sum is NEES6 when the
  covariance does not couple them);
- the per-axis ratio e_k^2 / C_kk of position and orientation in the body frame (1 each when
  consistent; the body frame of the simulated rig is within 1 deg of the camera's, z along the
  optical axis);
- the largest canonical correlation between the position and orientation blocks of the
  covariance (1: a direction where a position error and an orientation error are
  indistinguishable);
- the orientation NEES along the principal axes of the orientation covariance, from its
  smallest to its largest sigma (1 each; their sum is the orientation NEES), with the mean
  sigmas and the mean |cosine| of the largest axis with the world's up axis (near 1: that axis is
  the yaw, the gauge direction of visual-inertial odometry);
- the world-frame yaw NEES (1 dof) and tilt NEES (2 dof), each against its marginal
  covariance: the orientation NEES exceeds their sum when the errors break the correlation
  the covariance holds between yaw and tilt.
"""
import argparse
import glob
import os
import sys

import numpy as np

from gauge_decomp import first_pose_posyaw, so3_log
from nees_blocks import interpolate
from tilt_nees import load_cov, quat_to_R


def run_rows(r, step, span=(-np.inf, np.inf)):
    """Per kept estimate: [NEES6, NEES pos, NEES ori, canonical corr, pos x y z, ori x y z]."""
    for f in ("run/trajectory.txt", "run/covariance.txt", "dataset/groundtruth_full.txt"):
        if not os.path.isfile(os.path.join(r, f)):
            sys.exit(f"{os.path.join(r, f)}: missing")
    est = np.loadtxt(os.path.join(r, "run", "trajectory.txt"), ndmin=2)
    gt = np.loadtxt(os.path.join(r, "dataset", "groundtruth_full.txt"), ndmin=2)
    cov = load_cov(os.path.join(r, "run", "covariance.txt"))
    if len(est) == 0 or not cov:
        sys.exit(f"{r}: empty trajectory.txt or covariance.txt")
    keys = np.array(sorted(cov))
    Rz, t_al = first_pose_posyaw(gt, est, True)
    rows = []
    for i in range(0, len(est), step):
        te = est[i, 0]
        if te > gt[-1, 0] * 1e-9:
            break
        if not span[0] <= te - est[0, 0] < span[1]:
            continue
        Rg, pg = interpolate(gt, te, True)
        R = Rz @ quat_to_R(est[i, 4:8])
        p = Rz @ est[i, 1:4] + t_al
        C = cov[int(keys[np.argmin(abs(keys - int(round(te * 1e9))))])]
        rho, phi = R.T @ (pg - p), so3_log(R.T @ Rg)
        x = np.r_[rho, phi]
        try:
            Lp, Lo = np.linalg.cholesky(C[:3, :3]), np.linalg.cholesky(C[3:, 3:])
        except np.linalg.LinAlgError:
            sys.exit(f"{r}/run/covariance.txt: the covariance at t = {te:.3f} s is not positive definite")
        K = np.linalg.solve(Lp, C[:3, 3:]) @ np.linalg.inv(Lo).T  # whitened cross-covariance
        ev, V = np.linalg.eigh(C[3:, 3:])  # ascending
        w, Cw = R @ phi, R @ C[3:, 3:] @ R.T  # world frame
        rows.append(np.r_[x @ np.linalg.solve(C, x), rho @ np.linalg.solve(C[:3, :3], rho),
                          phi @ np.linalg.solve(C[3:, 3:], phi), np.linalg.svd(K, compute_uv=False)[0],
                          x ** 2 / np.diag(C), (V.T @ phi) ** 2 / ev, np.degrees(np.sqrt(ev)),
                          abs(V[:, 2] @ (R.T @ np.array([0.0, 0.0, 1.0]))), w[2] ** 2 / Cw[2, 2],
                          w[:2] @ np.linalg.solve(Cw[:2, :2], w[:2])])
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", help="globs of run folders (quote them)")
    ap.add_argument("--step", type=int, default=5, help="use every STEP-th estimate (5)")
    ap.add_argument("--span", type=float, nargs=2, metavar=("FROM", "TO"), default=[-np.inf, np.inf],
                    help="s since each run's first estimate: use the estimates in [FROM, TO) only")
    a = ap.parse_args()
    if not a.span[0] < a.span[1]:
        sys.exit(f"--span {a.span[0]} {a.span[1]}: FROM must be below TO")
    if a.step < 1:
        sys.exit(f"--step {a.step}: at least 1")
    groups = [(g, sorted(glob.glob(g))) for g in a.runs]
    for g, folders in groups:
        if not folders:
            sys.exit(f"no run folder matches {g}")
    print("| runs | n | NEES6 | NEES pos | NEES ori | pos x / y / z | ori x / y / z | pos-ori canonical corr "
          "| ori NEES on cov axes small / mid / large | their sigmas deg | large axis . up | yaw NEES | tilt NEES |")
    print("|---|---:|---:|---:|---:|---|---|---:|---|---|---:|---:|---:|")
    for g, folders in groups:
        A = np.array([row for r in folders for row in run_rows(r, a.step, a.span)]).mean(0)
        print(f"| {g} | {len(folders)} | {A[0]:.2f} | {A[1]:.2f} | {A[2]:.2f} | "
              f"{A[4]:.2f} / {A[5]:.2f} / {A[6]:.2f} | {A[7]:.2f} / {A[8]:.2f} / {A[9]:.2f} | {A[3]:.2f} | "
              f"{A[10]:.2f} / {A[11]:.2f} / {A[12]:.2f} | {A[13]:.3f} / {A[14]:.3f} / {A[15]:.3f} | {A[16]:.2f} | "
              f"{A[17]:.2f} | {A[18]:.2f} |")


if __name__ == "__main__":
    main()
