#!/usr/bin/env python3
"""gpeio simulate --format bag round trip: the same scene, seed and duration written as an ECD
folder and as a bag; the bag read back by the repository's own bag reader (gpeio convert) gives
byte-identical events.txt, imu.txt, images.txt and frame PNGs, and its /optitrack/davis poses
(the camera's, as the ECD's motion capture) evaluated against the folder's body-frame ground
truth with --gt-frame camera have zero error; the Kalibr files written beside the bag equal the
folder's camera.yaml and imu.yaml. A second bag on the same path needs --force.
Usage: test_simulate_bag.py GPEIO SOURCE_DIR"""
import filecmp
import json
import os
import subprocess
import sys
import tempfile


def run(*args, ok=True):
    p = subprocess.run(list(args), capture_output=True, text=True)
    if ok and p.returncode != 0:
        sys.exit("FAIL: %s exited %d\n%s%s" % (" ".join(args), p.returncode, p.stdout, p.stderr))
    return p


def main():
    gpeio, src = sys.argv[1], sys.argv[2]
    tmp = tempfile.mkdtemp(prefix="simulate_bag_")
    scene = os.path.join(src, "scenes", "shapes.yaml")
    folder, bag, conv = (os.path.join(tmp, n) for n in ("folder", "sim.bag", "conv"))
    common = ["--scene", scene, "--duration", "0.4", "--seed", "11"]
    run(gpeio, "simulate", *common, "--out", folder)
    run(gpeio, "simulate", *common, "--out", bag, "--format", "bag")
    fail = []
    if os.path.exists(bag + ".partial"):
        fail.append("the partial bag was left behind")
    for name, sidecar in (("camera.yaml", "sim.camchain.yaml"), ("imu.yaml", "sim.imu.yaml")):
        side = os.path.join(tmp, sidecar)
        if not os.path.exists(side) or not filecmp.cmp(os.path.join(folder, name), side, shallow=False):
            fail.append("%s beside the bag is missing or differs from the folder's %s" % (sidecar, name))
    p = run(gpeio, "simulate", *common, "--out", bag, "--format", "bag", ok=False)
    if p.returncode == 0 or "exists; pass --force" not in p.stderr:
        fail.append("an existing bag was replaced without --force: %s" % p.stderr)
    run(gpeio, "convert", bag, "--out", conv)
    for name in ("events.txt", "imu.txt", "images.txt"):
        if not filecmp.cmp(os.path.join(folder, name), os.path.join(conv, name), shallow=False):
            fail.append("%s differs between the folder and the bag" % name)
    pngs = sorted(os.listdir(os.path.join(folder, "images")))
    if not pngs or pngs != sorted(os.listdir(os.path.join(conv, "images"))):
        fail.append("frame lists differ: %s vs %s" % (pngs, os.listdir(os.path.join(conv, "images"))))
    for f in pngs:
        if not filecmp.cmp(os.path.join(folder, "images", f), os.path.join(conv, "images", f), shallow=False):
            fail.append("frame %s differs" % f)
    j = os.path.join(tmp, "eval.json")
    run(gpeio, "eval", "--gt", bag, "--gt-frame", "camera", "--dataset", folder,
        "--est", os.path.join(folder, "groundtruth.txt"), "--align", "none", "--no-relative",
        "--json", j)
    r = json.load(open(j))["windowed"]
    n_gt = sum(1 for line in open(os.path.join(folder, "groundtruth.txt")) if not line.startswith("#"))
    if r["trans_m"]["n"] != n_gt:
        fail.append("%d of %d ground-truth poses matched" % (r["trans_m"]["n"], n_gt))
    if r["trans_m"]["max"] > 1e-9 or r["rot_deg"]["max"] > 1e-6:
        fail.append("bag ground truth vs folder: max error %.3g m, %.3g deg" %
                    (r["trans_m"]["max"], r["rot_deg"]["max"]))
    events = sum(1 for _ in open(os.path.join(folder, "events.txt")))
    print("%d events, %d frames, %d poses round-tripped" % (events, len(pngs), n_gt))
    if fail:
        sys.exit("FAIL:\n" + "\n".join(fail))
    subprocess.run(["rm", "-rf", tmp])


if __name__ == "__main__":
    main()
