#!/usr/bin/python3
"""Is a simulated gyro consistent with its ground truth over a whole sequence? Integrates
imu.txt's gyro minus the TRUE bias (midpoint rule at the IMU rate) from the true first
orientation and prints the world-frame rotation error (yaw = about the world z axis, tilt =
the rest) against the ground truth every few seconds. Only the white noise should remain
(DAVIS: ~0.04 deg after 60 s), so an estimator's larger yaw drift is its own
(reports/backend/what_did_not_work.md, the CT-IMU gyro-rotation and window entries).

  /usr/bin/python3 reports/report/gyro_drift.py DATASET [--every 5]

DATASET holds groundtruth_full.txt (t_ns p q v_w omega_b b_a b_g) and imu.txt (t_s a g).
"""
import argparse
import os

import numpy as np

from gauge_decomp import so3_log
from tilt_nees import quat_to_R
from wnoa_interp_error import so3_exp


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dataset")
    ap.add_argument("--every", type=float, default=5.0, help="print interval, s")
    a = ap.parse_args()
    g = np.loadtxt(os.path.join(a.dataset, "groundtruth_full.txt"))
    tg = g[:, 0].astype(np.int64)
    imu = np.loadtxt(os.path.join(a.dataset, "imu.txt"), comments="#")
    ti = np.round(imu[:, 0] * 1e9).astype(np.int64)
    b_g = np.array([np.interp(ti, tg, g[:, 17 + c]) for c in range(3)]).T
    w = imu[:, 4:7] - b_g
    row = {int(t): k for k, t in enumerate(tg)}
    every_ns = int(round(a.every * 1e9))
    R = quat_to_R(g[0, 4:8])
    print("   t_s   yaw err [deg]   tilt err [deg]")
    for k in range(1, len(ti)):
        R = R @ so3_exp(0.5 * (w[k - 1] + w[k]) * (ti[k] - ti[k - 1]) * 1e-9)
        if ti[k] % every_ns == 0 and int(ti[k]) in row:
            e = so3_log(quat_to_R(g[row[int(ti[k])], 4:8]) @ R.T)  # world frame
            print("%6.1f   %12.4f   %13.4f" % (ti[k] * 1e-9, np.degrees(e[2]),
                                                np.degrees(np.linalg.norm(e[:2]))))


if __name__ == "__main__":
    main()
