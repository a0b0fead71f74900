#!/usr/bin/python3
"""Tilt (roll/pitch) error, its 1-sigma and its NEES over time for gpeio runs on simulated data.

  /usr/bin/python3 reports/report/tilt_nees.py STUDY_DIR/runs/boxes_gp-imu_s1_* [--times 0.5 1 2 5]

Each argument is a run folder of `gpeio montecarlo` (dataset/groundtruth_full.txt beside
run/trajectory.txt and run/covariance.txt) or a folder with those two sub-folders. Tilt is the
angle between the world's up axis seen in the estimated body frame and in the true one, so it
needs no alignment (yaw and position are the gauge); the ground truth is interpolated by cubic Hermite
with its velocities, as gpeio eval does. Its covariance is the orientation block
of covariance.txt (right perturbation, body frame) projected on the plane orthogonal to the
estimated up axis; NEES has 2 dof (expected 2).
"""
import argparse
import os

import numpy as np


def quat_to_R(q):  # x y z w (Hamilton)
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def load_cov(path):
    out = {}
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        v = line.split()
        u = [float(x) for x in v[1:22]]
        C = np.zeros((6, 6))
        k = 0
        for i in range(6):
            for j in range(i, 6):
                C[i, j] = C[j, i] = u[k]
                k += 1
        out[int(v[0])] = C
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--times", nargs="+", type=float, default=[0.5, 1, 1.5, 2, 3, 4, 5, 7, 9.9],
                    help="seconds after the first estimate")
    a = ap.parse_args()
    from nees_blocks import interpolate  # here: nees_blocks imports this module
    for r in a.runs:
        est = np.loadtxt(os.path.join(r, "run", "trajectory.txt"))
        gt = np.loadtxt(os.path.join(r, "dataset", "groundtruth_full.txt"))
        cov = load_cov(os.path.join(r, "run", "covariance.txt"))
        keys = np.array(sorted(cov))
        tg = gt[:, 0] * 1e-9
        print(f"{r}\n  t_s    tilt_err_deg  tilt_sigma_deg  tilt_NEES(2dof)")
        for t in a.times:
            i = int(np.argmin(abs(est[:, 0] - (est[0, 0] + t))))
            te = est[i, 0]
            if te < tg[0] or te > tg[-1]:
                continue
            # up axis in the true body frame at te (cubic Hermite, as gpeio eval)
            zg = interpolate(gt, te, True)[0].T[:, 2]
            ze = quat_to_R(est[i, 4:8]).T[:, 2]
            d = np.cross(ze, zg)  # body-frame rotation (axis * sin) taking ze to zg
            k = int(keys[np.argmin(abs(keys - int(round(te * 1e9))))])
            C = cov[k][3:, 3:]
            U = np.linalg.svd(np.eye(3) - np.outer(ze, ze))[0][:, :2]
            Ct, dt = U.T @ C @ U, U.T @ d
            print(f"  {t:5.2f}  {np.degrees(np.linalg.norm(d)):12.3f}  {np.degrees(np.sqrt(np.trace(Ct))):14.3f}"
                  f"  {dt @ np.linalg.solve(Ct, dt):15.2f}")


if __name__ == "__main__":
    main()
