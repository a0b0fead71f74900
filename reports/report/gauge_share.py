#!/usr/bin/python3
"""How much of each pose covariance is the first knot's gauge prior, and the NEES without it
(reports/backend/gauge_prior.md).

  /usr/bin/python3 reports/report/gauge_share.py "STUDY/runs/shapes_gp-imu_s*" \\
      [--sigma-position 1e-3] [--sigma-yaw 1e-3] [--per-run]

Each run folder holds dataset/groundtruth_full.txt, run/trajectory.txt and run/covariance.txt
(a `gpeio montecarlo` run). The first knot's prior pins position and yaw (the gauge) with
sigmas sigma_p and sigma_yaw (BackendConfig::init_sigma_position / init_sigma_yaw). Nothing
else observes them, so the prior's spread reaches every later pose unchanged through the gauge
action: a world shift dp and a yaw dpsi about the first pose p0 move pose k by
  rho = R_k^T (dp + dpsi e_z x (p_k - p0)),  phi = dpsi R_k^T e_z
(the right perturbation T_true = T_est Exp([rho; phi]) of covariance.txt), so its share is
G_k diag(sigma_p^2 I3, sigma_yaw^2) G_k^T. An evaluation aligned on the first pose's yaw and
position (posyaw-first, gpeio eval's NEES default) removes exactly that error, so the
covariance it should be compared with is P_k minus that share.
Errors: ground truth interpolated by cubic Hermite (as gpeio eval), yaw and position aligned on
the first estimate. Printed: the mean over runs and steps of the 3-dof position and orientation
NEES with P_k and with the share removed, and the share's fraction of the trace of the
position and orientation blocks.
"""
import argparse
import glob
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gauge_decomp import first_pose_posyaw, so3_log  # noqa: E402
from nees_blocks import interpolate  # noqa: E402
from tilt_nees import load_cov, quat_to_R  # noqa: E402


def run_means(r, sp, sy):
    est = np.loadtxt(os.path.join(r, "run", "trajectory.txt"), ndmin=2)
    gt = np.loadtxt(os.path.join(r, "dataset", "groundtruth_full.txt"), ndmin=2)
    cov = load_cov(os.path.join(r, "run", "covariance.txt"))
    Rz, t_al = first_pose_posyaw(gt, est)
    pe0 = est[0, 1:4]
    Sg = np.diag([sp ** 2] * 3 + [sy ** 2])
    ez = np.array([0.0, 0.0, 1.0])
    rows = []
    for row in est:
        key = int(round(row[0] * 1e9))
        if key not in cov or row[0] > gt[-1, 0] * 1e-9:
            continue
        C = cov[key]
        Re, pe = quat_to_R(row[4:8]), row[1:4]
        Rg, pg = interpolate(gt, row[0], True)
        # The ground truth in the estimate's world (first-pose yaw and position).
        rho = Re.T @ (Rz.T @ (pg - t_al) - pe)
        phi = so3_log(Re.T @ (Rz.T @ Rg))
        G = np.zeros((6, 4))
        G[:3, :3] = Re.T
        G[:3, 3] = Re.T @ np.cross(ez, pe - pe0)
        G[3:, 3] = Re.T @ ez
        Cg = G @ Sg @ G.T
        Cr = C - Cg
        rows.append([rho @ np.linalg.solve(C[:3, :3], rho), phi @ np.linalg.solve(C[3:, 3:], phi),
                     rho @ np.linalg.solve(Cr[:3, :3], rho), phi @ np.linalg.solve(Cr[3:, 3:], phi),
                     np.trace(Cg[:3, :3]) / np.trace(C[:3, :3]),
                     np.trace(Cg[3:, 3:]) / np.trace(C[3:, 3:])])
    return np.array(rows).mean(axis=0) if rows else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", help="glob of run folders (quote it)")
    ap.add_argument("--sigma-position", type=float, default=1e-3,
                    help="the runs' init_sigma_position, m (1e-3 before 2026-12-23)")
    ap.add_argument("--sigma-yaw", type=float, default=1e-3,
                    help="the runs' init_sigma_yaw, rad (1e-3 before 2026-12-23)")
    ap.add_argument("--per-run", action="store_true", help="also print each run's means")
    a = ap.parse_args()
    res = []
    for r in sorted(glob.glob(a.runs)):
        if not os.path.isfile(os.path.join(r, "run", "covariance.txt")):
            continue
        m = run_means(r, a.sigma_position, a.sigma_yaw)
        if m is None:
            continue
        res.append(m)
        if a.per_run:
            print(os.path.basename(r), " ".join(f"{x:.3f}" for x in m))
    if not res:
        raise SystemExit(f"no complete run folder matches {a.runs}")
    m = np.mean(res, axis=0)
    print(f"{len(res)} runs; NEES pos / ori: {m[0]:.2f} / {m[1]:.2f} as written, "
          f"{m[2]:.2f} / {m[3]:.2f} without the gauge prior's share; "
          f"that share: {100 * m[4]:.1f} % / {100 * m[5]:.1f} % of the position / orientation trace")


if __name__ == "__main__":
    main()
