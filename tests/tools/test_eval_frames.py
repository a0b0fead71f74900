#!/usr/bin/env python3
"""gpeio eval compares like frames: a simulated run (body-frame ground truth, ECD camera) is
evaluated (1) as the body trajectory against the body truth, (2) written in the camera frame
(run --frame camera) and evaluated with --est-frame camera, (3) against its ground truth
converted to the camera frame, with --gt-frame camera. (2) must give the metrics of (1) to the
precision of the trajectory files; (3) the same rotation errors under a first-pose alignment
(frame-independent) and position errors within the lever arm |t_b_c| * rotation error.
Usage: test_eval_frames.py GPEIO SOURCE_DIR"""
import json
import math
import os
import re
import subprocess
import sys
import tempfile


def run(*args):
    p = subprocess.run(list(args), capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("FAIL: %s exited %d\n%s%s" % (" ".join(args), p.returncode, p.stdout, p.stderr))
    return p.stdout + p.stderr


def qmul(a, b):  # (x, y, z, w)
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def qrot(q, v):
    x, y, z, w = qmul(qmul(q, (v[0], v[1], v[2], 0.0)), (-q[0], -q[1], -q[2], q[3]))
    return (x, y, z)


def rot_to_quat(R):
    # Shepperd's method, largest-diagonal branch.
    t = R[0][0] + R[1][1] + R[2][2]
    if t > 0:
        s = math.sqrt(t + 1.0) * 2
        return ((R[2][1] - R[1][2]) / s, (R[0][2] - R[2][0]) / s, (R[1][0] - R[0][1]) / s, 0.25 * s)
    i = max(range(3), key=lambda k: R[k][k])
    j, k = (i + 1) % 3, (i + 2) % 3
    s = math.sqrt(1.0 + R[i][i] - R[j][j] - R[k][k]) * 2
    q = [0.0] * 4
    q[i] = 0.25 * s
    q[j] = (R[j][i] + R[i][j]) / s
    q[k] = (R[k][i] + R[i][k]) / s
    q[3] = (R[k][j] - R[j][k]) / s
    return tuple(q)


def t_b_c(camera_yaml):
    """T_b_c = T_cam_imu^-1 of a Kalibr camchain (rows '  - [a, b, c, d]')."""
    rows = [[float(x) for x in m.split(",")]
            for m in re.findall(r"^\s*- \[([^\]]*)\]", open(camera_yaml).read(), re.M)][:3]
    R_cb = [r[:3] for r in rows]
    R_bc = [[R_cb[j][i] for j in range(3)] for i in range(3)]
    t = [-sum(R_bc[i][k] * rows[k][3] for k in range(3)) for i in range(3)]
    return rot_to_quat(R_bc), t


def main():
    gpeio, src = sys.argv[1], sys.argv[2]
    tmp = tempfile.mkdtemp(prefix="eval_frames_")
    ds, rb, rc = (os.path.join(tmp, d) for d in ("ds", "run_body", "run_camera"))
    run(gpeio, "simulate", "--scene", os.path.join(src, "scenes", "shapes.yaml"), "--out", ds,
        "--duration", "3", "--no-render", "--set", "tracks.num_landmarks=30")
    for out, frame in ((rb, "body"), (rc, "camera")):
        run(gpeio, "run", "--dataset", ds, "--tracks", os.path.join(ds, "tracks_ideal.txt"),
            "--out", out, "--frame", frame, "--no-covariance", "--quiet")

    q_bc, t_bc = t_b_c(os.path.join(ds, "camera.yaml"))
    gt_cam = os.path.join(tmp, "groundtruth_camera.txt")
    with open(os.path.join(ds, "groundtruth.txt")) as f, open(gt_cam, "w") as g:
        g.write("# t px py pz qx qy qz qw  (T_w_c)\n")
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            v = [float(x) for x in line.split()]
            q = tuple(v[4:8])
            p = [a + b for a, b in zip(v[1:4], qrot(q, t_bc))]
            g.write("%.9f %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n" % ((v[0], *p, *qmul(q, q_bc))))

    def ev(name, gt, est, *extra):
        j = os.path.join(tmp, name + ".json")
        text = run(gpeio, "eval", "--gt", gt, "--est", est, "--no-relative", "--align", "se3-first",
                   "--json", j, *extra)
        return json.load(open(j))["windowed"], text

    gt_body = os.path.join(ds, "groundtruth.txt")
    body, _ = ev("body", gt_body, os.path.join(rb, "trajectory.txt"))
    est_cam, text2 = ev("est_camera", gt_body, os.path.join(rc, "trajectory.txt"),
                        "--est-frame", "camera", "--dataset", ds)
    gt_c, text3 = ev("gt_camera", gt_cam, os.path.join(rb, "trajectory.txt"),
                     "--gt-frame", "camera", "--calib", os.path.join(ds, "camera.yaml"))
    fail = []
    for key in ("rmse", "max", "mean"):
        for what in ("trans_m", "rot_deg"):
            a, b = body[what][key], est_cam[what][key]
            if abs(a - b) > 1e-6 * max(1.0, abs(a)):
                fail.append("--est-frame camera: %s %s %.12g != body %.12g" % (what, key, b, a))
    for key in ("rmse", "max"):
        a, c = body["rot_deg"][key], gt_c["rot_deg"][key]
        if abs(a - c) > 1e-6:
            fail.append("--gt-frame camera: rot_deg %s %.12g != body %.12g" % (key, c, a))
    lever = math.sqrt(sum(x * x for x in t_bc)) * math.radians(body["rot_deg"]["max"])
    d = abs(gt_c["trans_m"]["rmse"] - body["trans_m"]["rmse"])
    if d > lever + 1e-9:
        fail.append("--gt-frame camera: trans rmse differs by %.3g m > lever arm bound %.3g m" % (d, lever))
    for t, needle in ((text2, "frames: estimate camera, ground truth body (the estimate is converted"),
                      (text3, "frames: estimate body, ground truth camera (the estimate is converted")):
        if needle not in t:
            fail.append("output lacks '%s'" % needle)
    print("body: trans rmse %.9f m, rot rmse %.9f deg" % (body["trans_m"]["rmse"], body["rot_deg"]["rmse"]))
    print("--est-frame camera: trans rmse %.9f m, rot rmse %.9f deg" %
          (est_cam["trans_m"]["rmse"], est_cam["rot_deg"]["rmse"]))
    print("--gt-frame camera: trans rmse %.9f m, rot rmse %.9f deg (lever-arm bound %.3g m)" %
          (gt_c["trans_m"]["rmse"], gt_c["rot_deg"]["rmse"], lever))
    if fail:
        sys.exit("FAIL:\n" + "\n".join(fail))
    subprocess.run(["rm", "-rf", tmp])


if __name__ == "__main__":
    main()
