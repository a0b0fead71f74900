#!/usr/bin/python3
"""Empirical power spectral density of the body twist varpi = [v_b; omega_b] on a ground truth,
the quantity the WNOA prior's Qc stands for (reports/backend/adaptive_qc.md):
  Qc_i = mean_k (varpi_i(t_k + dt) - varpi_i(t_k))^2 / dt,   v_b = R_w_b^T v_w,
over consecutive steps dt (default 0.05 s, the knot spacing), per time segment.

  /usr/bin/python3 reports/report/twist_psd.py DATASET/groundtruth_full.txt [--dt 0.05] [--segments 2]

groundtruth_full.txt is the simulator's (t_ns p q v_w omega_b biases). Prints one row per
segment: the six diagonal entries (m^2/s^3 for v_b, rad^2/s^3 for omega_b) and max |omega|.
"""
import argparse

import numpy as np

from tilt_nees import quat_to_R


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("groundtruth")
    ap.add_argument("--dt", type=float, default=0.05, help="difference lag in seconds")
    ap.add_argument("--segments", type=int, default=2, help="equal time segments to report")
    a = ap.parse_args()
    g = np.loadtxt(a.groundtruth)
    t = g[:, 0] * 1e-9
    period = np.median(np.diff(t))
    step = max(1, int(round(a.dt / period)))
    vb = np.array([quat_to_R(g[i, 4:8]).T @ g[i, 8:11] for i in range(len(g))])
    tw = np.hstack([vb, g[:, 11:14]])
    d = tw[step::step] - tw[:-step:step]
    lag = t[step::step] - t[:-step:step]
    n = len(d)
    print(f"# {a.groundtruth}: {len(g)} poses, lag {step} samples = {np.median(lag):.4f} s")
    print("# segment [s]            Qc v_b x y z (m^2/s^3)       Qc omega x y z (rad^2/s^3)   max|omega|")
    bounds = np.linspace(0, n, a.segments + 1).astype(int)
    for s in range(a.segments):
        lo, hi = bounds[s], bounds[s + 1]
        q = (d[lo:hi] ** 2).sum(0) / lag[lo:hi].sum()
        wmax = np.abs(g[lo * step:hi * step + 1, 11:14]).max()
        print(f"{t[lo * step]:7.2f} - {t[min(hi * step, len(t) - 1)]:7.2f}   "
              + " ".join(f"{x:8.3f}" for x in q[:3]) + "   "
              + " ".join(f"{x:8.2f}" for x in q[3:]) + f"   {wmax:6.2f}")


if __name__ == "__main__":
    main()
