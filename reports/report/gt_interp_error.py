#!/usr/bin/python3
"""How well a ground-truth interpolant reproduces the ground truth itself: every other sample of
groundtruth_full.txt is dropped, and the dropped ones are re-made from their neighbours by
linear/SLERP and by cubic Hermite (with the samples' v_w, omega_b), as `gpeio eval` does.
Prints per time block the RMS and max rotation error (deg) and the RMS position error (mm) of
each. The errors at the doubled spacing are those of u = 0.5; at the original spacing and
u = 0.4 (GP-IMU's 2 ms off a 5 ms grid) they are about 0.24x (linear, dt^2 u(1-u)) and 1/16x or
less (Hermite, dt^4).

  /usr/bin/python3 reports/report/gt_interp_error.py DATASET/groundtruth_full.txt [--block 10]
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from nees_blocks import interpolate, so3_log  # noqa: E402
from tilt_nees import quat_to_R  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("groundtruth")
    ap.add_argument("--block", type=float, default=10.0)
    a = ap.parse_args()
    gt = np.loadtxt(a.groundtruth)
    sub = gt[::2]
    rows = []
    for i in range(1, len(gt) - 1, 2):
        t = gt[i, 0] * 1e-9
        Rt, pt = quat_to_R(gt[i, 4:8]), gt[i, 1:4]
        err = []
        for hermite in (False, True):
            R, p = interpolate(sub, t, hermite)
            err += [np.degrees(np.linalg.norm(so3_log(R.T @ Rt))), 1e3 * np.linalg.norm(p - pt)]
        rows.append([t] + err)
    e = np.array(rows)
    dt = np.median(np.diff(gt[:, 0])) * 1e-9
    print(f"# {a.groundtruth}: {len(gt)} samples at {dt * 1e3:.1f} ms; every other one re-made "
          f"from neighbours {2 * dt * 1e3:.1f} ms apart")
    print("| block (s) | SLERP rot RMS / max (deg) | linear pos RMS (mm) | Hermite rot RMS / max (deg) | Hermite pos RMS (mm) |")
    print("|---|---|---|---|---|")
    t0 = e[0, 0]
    for b in range(int((e[-1, 0] - t0) // a.block) + 1):
        m = (e[:, 0] >= t0 + b * a.block) & (e[:, 0] < t0 + (b + 1) * a.block)
        if not m.any():
            continue
        r = lambda c: np.sqrt(np.mean(e[m, c] ** 2))
        print(f"| {t0 + b * a.block:.0f}-{t0 + (b + 1) * a.block:.0f} | {r(1):.4f} / {e[m, 1].max():.3f} | "
              f"{r(2):.3f} | {r(3):.5f} / {e[m, 3].max():.4f} | {r(4):.4f} |")


if __name__ == "__main__":
    main()
