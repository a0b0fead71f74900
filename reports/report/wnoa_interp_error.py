#!/usr/bin/python3
"""How far CT-IMU's WNOA interpolation is from the true motion inside a knot interval, with the
TRUE knot states (reports/backend/what_did_not_work.md, the CT-IMU gyro-rotation and window entries).

  /usr/bin/python3 reports/report/wnoa_interp_error.py DATASET [--dt 0.05] [--tracks-every 40]
      [--t0 1 --t1 9]

DATASET is a simulator output folder (groundtruth_full.txt: t_ns p q v_w omega_b biases at
200 Hz; imu.txt; camera.yaml; landmarks.txt; tracks_ideal.txt).

1. Trajectory: on a grid of spacing dt over the ground truth, the WNOA interpolation
   T(tau) = T1 Exp(xi(tau)) from the true knots (T, varpi = [R^T v_w; omega_b]) at every
   ground-truth sample inside each interval, against the true pose. Printed: RMS and maximum of
   the rotation and position errors, and the rotation RMS in pixels at f = 200 px.
2. Tracks (--tracks-every N: every N-th ideal observation with t0 < t < t1): reprojection
   residual per axis (px) of the observation from (a) the true pose (slerp of the 200 Hz
   ground truth; the pixel noise), (b) the WNOA pose from the true knots, (c) (b) with the
   rotation from the gyro (R_1 dR, imu.txt minus the true bias, midpoint rule), as
   BackendConfig::ct_gyro_rotation does.
"""
import argparse
import os

import numpy as np

from gauge_decomp import so3_log
from tilt_nees import quat_to_R


def hat(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def so3_exp(w):
    a = np.linalg.norm(w)
    if a < 1e-12:
        return np.eye(3) + hat(w)
    K = hat(w / a)
    return np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K


def V(w):
    a = np.linalg.norm(w)
    W = hat(w)
    if a < 1e-9:
        return np.eye(3) + 0.5 * W
    return np.eye(3) + (1 - np.cos(a)) / a**2 * W + (a - np.sin(a)) / a**3 * W @ W


def se3_exp(x):  # x = [rho; phi]
    T = np.eye(4)
    T[:3, :3] = so3_exp(x[3:])
    T[:3, 3] = V(x[3:]) @ x[:3]
    return T


def se3_log(T):
    w = so3_log(T[:3, :3])
    return np.concatenate([np.linalg.solve(V(w), T[:3, 3]), w])


def se3_inv(T):
    Ti = np.eye(4)
    Ti[:3, :3] = T[:3, :3].T
    Ti[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return Ti


def jr_inv_times(xi, w, h=1e-6):
    """J_r^-1(xi) w = d/dh Log(Exp(xi) Exp(h w)) at h = 0 (central difference)."""
    T = se3_exp(xi)
    return (se3_log(T @ se3_exp(h * w)) - se3_log(T @ se3_exp(-h * w))) / (2 * h)


class Groundtruth:
    def __init__(self, path):
        g = np.loadtxt(path)
        self.t = g[:, 0].astype(np.int64)
        self.T = []
        for r in g:
            T = np.eye(4)
            T[:3, :3] = quat_to_R(r[4:8])
            T[:3, 3] = r[1:4]
            self.T.append(T)
        self.v_w, self.omega, self.b_g = g[:, 8:11], g[:, 11:14], g[:, 17:20]

    def twist(self, k):
        return np.concatenate([self.T[k][:3, :3].T @ self.v_w[k], self.omega[k]])

    def slerp(self, t):
        k = np.searchsorted(self.t, t) - 1
        s = (t - self.t[k]) / (self.t[k + 1] - self.t[k])
        return self.T[k] @ se3_exp(s * se3_log(se3_inv(self.T[k]) @ self.T[k + 1]))


def wnoa_pose(T1, w1, T2, w2, tau, dt):
    s = tau / dt
    p11, p12 = 3 * s * s - 2 * s**3, tau * (s * s - s)
    l12 = tau - dt * p11 - p12
    xi21 = se3_log(se3_inv(T1) @ T2)
    return T1 @ se3_exp(l12 * w1 + p11 * xi21 + p12 * jr_inv_times(xi21, w2))


def trajectory_errors(gt, dt):
    step = int(round(dt * 1e9 / (gt.t[1] - gt.t[0])))
    er, ep = [], []
    for k in range(0, len(gt.t) - step, step):
        Dt = (gt.t[k + step] - gt.t[k]) * 1e-9
        for j in range(1, step):
            T = wnoa_pose(gt.T[k], gt.twist(k), gt.T[k + step], gt.twist(k + step),
                          (gt.t[k + j] - gt.t[k]) * 1e-9, Dt)
            e = se3_log(se3_inv(T) @ gt.T[k + j])
            ep.append(np.linalg.norm(e[:3]))
            er.append(np.linalg.norm(e[3:]))
    return np.array(er), np.array(ep)


def track_residuals(d, gt, dt, every, t0, t1):
    try:
        import yaml  # python3-yaml; only the track check reads camera.yaml
    except ImportError:
        raise SystemExit("--tracks-every needs python3-yaml (apt-get install python3-yaml)")
    imu = np.loadtxt(os.path.join(d, "imu.txt"), comments="#")
    ti = np.round(imu[:, 0] * 1e9).astype(np.int64)
    cam = yaml.safe_load(open(os.path.join(d, "camera.yaml")))["cam0"]
    T_c_b = np.array(cam["T_cam_imu"])
    fx, fy, cx, cy = cam["intrinsics"]
    model = cam.get("distortion_model", "none")
    if model not in ("radtan", "equidistant", "none"):
        raise SystemExit("%s: distortion model %r is not supported (radtan, equidistant, none)"
                         % (os.path.join(d, "camera.yaml"), model))
    dc = list(cam.get("distortion_coeffs", [])) + [0.0] * 4
    lm = {int(r[0]): r[1:4] for r in np.loadtxt(os.path.join(d, "landmarks.txt"), comments="#")}
    obs = np.loadtxt(os.path.join(d, "tracks_ideal.txt"), comments="#")
    obs = obs[(obs[:, 0] > t0 * 1e9) & (obs[:, 0] < t1 * 1e9)][::every]

    def project(T_w_b, l):
        pc = (T_c_b @ (se3_inv(T_w_b) @ np.append(l, 1)))[:3]
        x, y = pc[0] / pc[2], pc[1] / pc[2]
        r2 = x * x + y * y
        if model == "radtan":
            rad = 1 + dc[0] * r2 + dc[1] * r2 * r2
            xd = x * rad + 2 * dc[2] * x * y + dc[3] * (r2 + 2 * x * x)
            yd = y * rad + dc[2] * (r2 + 2 * y * y) + 2 * dc[3] * x * y
        elif model == "equidistant" and r2 > 0:
            r, th = np.sqrt(r2), np.arctan(np.sqrt(r2))
            thd = th * (1 + dc[0] * th**2 + dc[1] * th**4 + dc[2] * th**6 + dc[3] * th**8)
            xd, yd = thd / r * x, thd / r * y
        else:
            xd, yd = x, y
        return np.array([fx * xd + cx, fy * yd + cy])

    def gyro_rotation(ta, tb, b_g):  # midpoint rule, rate linear between samples
        ts = np.concatenate([[ta], ti[(ti > ta) & (ti < tb)], [tb]])
        w = np.stack([np.interp(ts, ti, imu[:, c]) for c in (4, 5, 6)], axis=1) - b_g
        R = np.eye(3)
        for k in range(len(ts) - 1):
            R = R @ so3_exp(0.5 * (w[k] + w[k + 1]) * (ts[k + 1] - ts[k]) * 1e-9)
        return R

    step = int(round(dt * 1e9 / (gt.t[1] - gt.t[0])))
    knot_ns = int(round(dt * 1e9))
    res = {"true pose": [], "WNOA": [], "WNOA, gyro rotation": []}
    for t, fid, u, v in obs:
        t = int(t)
        z, l = np.array([u, v]), lm[int(fid)]
        k = (t // knot_ns) * step
        T = wnoa_pose(gt.T[k], gt.twist(k), gt.T[k + step], gt.twist(k + step),
                      (t - gt.t[k]) * 1e-9, (gt.t[k + step] - gt.t[k]) * 1e-9)
        Tg = T.copy()
        Tg[:3, :3] = gt.T[k][:3, :3] @ gyro_rotation(gt.t[k], t, gt.b_g[k])
        res["true pose"].append(project(gt.slerp(t), l) - z)
        res["WNOA"].append(project(T, l) - z)
        res["WNOA, gyro rotation"].append(project(Tg, l) - z)
    return {k: np.sqrt(np.mean(np.square(v))) for k, v in res.items()}, len(obs)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dataset")
    ap.add_argument("--dt", type=float, default=0.05, help="knot spacing, s")
    ap.add_argument("--tracks-every", type=int, default=0,
                    help="check every N-th ideal observation (0: skip the track check)")
    ap.add_argument("--t0", type=float, default=1.0)
    ap.add_argument("--t1", type=float, default=9.0)
    a = ap.parse_args()
    gt = Groundtruth(os.path.join(a.dataset, "groundtruth_full.txt"))
    er, ep = trajectory_errors(gt, a.dt)
    print("WNOA interpolation from the true knots, dt %.3f s, %d samples: rotation RMS %.2e rad "
          "(%.2f px at f = 200), max %.2e rad; position RMS %.2e m, max %.2e m"
          % (a.dt, len(er), np.sqrt(np.mean(er**2)), 200 * np.sqrt(np.mean(er**2)), er.max(),
             np.sqrt(np.mean(ep**2)), ep.max()))
    if a.tracks_every > 0:
        rms, n = track_residuals(a.dataset, gt, a.dt, a.tracks_every, a.t0, a.t1)
        print("ideal-track reprojection, %d observations in (%.1f, %.1f) s, RMS per axis [px]:"
              % (n, a.t0, a.t1))
        for k, v in rms.items():
            print("  %-22s %.3f" % (k, v))


if __name__ == "__main__":
    main()
