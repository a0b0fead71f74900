#!/usr/bin/python3
"""Yaw, tilt and position error against their sigmas over time, with yaw and position aligned
on the FIRST estimate only (the estimator's gauge: its first knot is pinned in yaw and
position), averaged over runs. This is how the unconverged window of max_iterations 6 was
found (reports/backend/convergence.md).

  /usr/bin/python3 reports/report/gauge_decomp.py "STUDY/runs/room_gp-imu_s*" --times 1.6 1.7 2 3

Each run folder holds dataset/groundtruth_full.txt, run/trajectory.txt and run/covariance.txt
(a `gpeio montecarlo` run). Errors are the body-frame right perturbation T_true = T_est Exp(xi),
xi = [rho; phi], as covariance.txt defines it; yaw = phi projected on the world up axis seen in
the body frame, tilt = the rest of phi. Ground truth is interpolated (cubic Hermite with its velocities, as gpeio eval; --interp linear for SLERP) at the estimate
times. Printed: RMS yaw error over runs and mean yaw sigma, mean tilt error / sigma and its
2-dof NEES, mean position error / sigma (mm) and its 3-dof NEES, the 3-dof orientation NEES.
"""
import argparse
import glob
import os

import numpy as np

from nees_blocks import interpolate
from tilt_nees import load_cov, quat_to_R


def so3_log(R):
    c = np.clip((np.trace(R) - 1) / 2, -1.0, 1.0)
    a = np.arccos(c)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return 0.5 * w if a < 1e-9 else a / (2 * np.sin(a)) * w


def first_pose_posyaw(gt, est, hermite=True):
    """(Rz, t) with p_gt ~= Rz p_est + t: the yaw and position of the first estimate (the
    estimator's gauge), for groundtruth_full rows gt and TUM rows est."""
    Rg0, pg0 = interpolate(gt, est[0, 0], hermite)
    Re0, pe0 = quat_to_R(est[0, 4:8]), est[0, 1:4]
    M = Rg0 @ Re0.T  # yaw of R_gt0 R_est0^T
    psi = np.arctan2(M[1, 0] - M[0, 1], M[0, 0] + M[1, 1])
    Rz = np.array([[np.cos(psi), -np.sin(psi), 0], [np.sin(psi), np.cos(psi), 0], [0, 0, 1]])
    return Rz, pg0 - Rz @ pe0


def run_rows(r, times, hermite):
    est = np.loadtxt(os.path.join(r, "run", "trajectory.txt"))
    gt = np.loadtxt(os.path.join(r, "dataset", "groundtruth_full.txt"))
    cov = load_cov(os.path.join(r, "run", "covariance.txt"))
    keys = np.array(sorted(cov))
    tg = gt[:, 0] * 1e-9

    def gt_at(t):
        return interpolate(gt, t, hermite)

    Rz, t_al = first_pose_posyaw(gt, est, hermite)
    rows = []
    for T in times:
        i = int(np.argmin(abs(est[:, 0] - (est[0, 0] + T))))
        te = est[i, 0]
        if te > tg[-1]:
            return None
        Rg, pg = gt_at(te)
        R = Rz @ quat_to_R(est[i, 4:8])
        p = Rz @ est[i, 1:4] + t_al
        C = cov[int(keys[np.argmin(abs(keys - int(round(te * 1e9))))])]
        phi = so3_log(R.T @ Rg)
        rho = R.T @ (pg - p)
        zb = R.T @ np.array([0.0, 0.0, 1.0])
        U = np.linalg.svd(np.eye(3) - np.outer(zb, zb))[0][:, :2]
        Ct, tp = U.T @ C[3:, 3:] @ U, U.T @ phi
        rows.append([phi @ zb, np.sqrt(zb @ C[3:, 3:] @ zb), np.linalg.norm(tp), np.sqrt(np.trace(Ct)),
                     tp @ np.linalg.solve(Ct, tp), np.linalg.norm(rho), np.sqrt(np.trace(C[:3, :3])),
                     rho @ np.linalg.solve(C[:3, :3], rho), phi @ np.linalg.solve(C[3:, 3:], phi)])
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", help="glob of run folders (quote it)")
    ap.add_argument("--times", nargs="+", type=float, default=[0.5, 1, 1.5, 1.9, 2.1, 3, 5, 9.9],
                    help="seconds after the first estimate")
    ap.add_argument("--interp", choices=["hermite", "linear"], default="hermite",
                    help="ground-truth interpolant (linear = SLERP, used before 2026-12-22)")
    a = ap.parse_args()
    A = [x for x in (run_rows(r, a.times, a.interp == "hermite") for r in sorted(glob.glob(a.runs)))
         if x is not None]
    if not A:
        raise SystemExit(f"no complete run folder matches {a.runs}")
    A = np.array(A)
    d = np.degrees
    print(f"{len(A)} runs; yaw: RMS error / mean sigma [deg]; tilt, position: mean error / sigma")
    print("   t_s   yaw err/sig     tilt err/sig  NEES2   pos err/sig [mm]  NEES3  ori NEES3")
    for j, T in enumerate(a.times):
        x = A[:, j, :]
        print(f"{T:6.2f}  {d(np.sqrt((x[:, 0] ** 2).mean())):6.3f}/{d(x[:, 1].mean()):6.3f}"
              f"  {d(x[:, 2].mean()):6.3f}/{d(x[:, 3].mean()):6.3f} {x[:, 4].mean():6.2f}"
              f"  {1e3 * x[:, 5].mean():7.2f}/{1e3 * x[:, 6].mean():7.2f} {x[:, 7].mean():6.2f}"
              f"  {x[:, 8].mean():8.2f}")


if __name__ == "__main__":
    main()
