#!/usr/bin/python3
"""Estimated IMU biases against the simulator's true ones over time, for gpeio runs on
simulated data (reports/backend/what_did_not_work.md, the CT-IMU gyro-rotation and window entries).

  /usr/bin/python3 reports/report/bias_error.py RUN_FOLDER [...] [--times 2 5 10 20 30 40 50 59]

Each RUN_FOLDER holds dataset/groundtruth_full.txt (t_ns p q v_w omega_b b_a b_g) and
run/states.txt + run/trajectory.txt (a `gpeio montecarlo` run folder, or one made of two
links). Printed per time: the gyro-bias error b_g,est - b_g,true in the body frame (1e-4
rad/s), its component about the world vertical (R_w_b (b_g,est - b_g,true))_z in rad/s, which
turns into yaw drift, and the accelerometer-bias error (1e-3 m/s^2).
"""
import argparse
import os

import numpy as np

from tilt_nees import quat_to_R


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--times", type=float, nargs="+", default=[2, 5, 10, 20, 30, 40, 50, 59])
    a = ap.parse_args()
    for run in a.runs:
        g = np.loadtxt(os.path.join(run, "dataset", "groundtruth_full.txt"))
        tg = g[:, 0] * 1e-9
        s = np.loadtxt(os.path.join(run, "run", "states.txt"), comments="#")
        tr = np.loadtxt(os.path.join(run, "run", "trajectory.txt"), comments="#")
        print(os.path.basename(os.path.normpath(run)))
        print("   t_s   b_g err body [1e-4 rad/s]    about world z [rad/s]   b_a err [1e-3 m/s^2]")
        for t in a.times:
            k = int(np.argmin(np.abs(s[:, 0] - t)))
            j = int(np.argmin(np.abs(tg - s[k, 0])))
            i = int(np.argmin(np.abs(tr[:, 0] - s[k, 0])))
            R_w_b = quat_to_R(tr[i, 4:8])
            dbg = s[k, 7:10] - g[j, 17:20]
            dba = s[k, 4:7] - g[j, 14:17]
            print("%6.1f   %7.1f %7.1f %7.1f   %14.2e   %7.0f %7.0f %7.0f"
                  % ((s[k, 0],) + tuple(dbg * 1e4) + ((R_w_b @ dbg)[2],) + tuple(dba * 1e3)))


if __name__ == "__main__":
    main()
