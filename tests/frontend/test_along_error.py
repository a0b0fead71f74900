#!/usr/bin/python3
"""reports/report/along_error.py: signed errors along the true motion after the first pose's
position and yaw alignment."""
import math
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
TOOL = os.path.join(HERE, "..", "..", "reports", "report", "along_error.py")


class AlongError(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        d = self.dir.name
        # Truth: along +x at 1 m/s from (2, 3, 1). The run: 10 % too fast along the motion and
        # drifting 0.2 m/s across it (+y), in a frame turned by -90 deg of yaw.
        with open(os.path.join(d, "gt.txt"), "w") as f:
            f.write("# t_ns px py pz qx qy qz qw vx vy vz wx wy wz\n")
            for k in range(101):
                t = k * 0.01
                f.write(f"{k * 10_000_000} {2 + t} 3 1 0 0 0 1 1 0 0 0 0 0\n")
        self.run = os.path.join(d, "run")
        os.makedirs(self.run)
        c, s = math.cos(-math.pi / 2), math.sin(-math.pi / 2)
        qz, qw = math.sin(-math.pi / 4), math.cos(-math.pi / 4)
        with open(os.path.join(self.run, "trajectory.txt"), "w") as ft, \
                open(os.path.join(self.run, "states.txt"), "w") as fs:
            ft.write("# timestamp tx ty tz qx qy qz qw\n")
            fs.write("# t_s vx vy vz bax bay baz bgx bgy bgz\n")
            for k in range(101):
                t = k * 0.01
                x, y = 1.1 * t, 0.2 * t
                ft.write(f"{t:.9f} {c * x - s * y} {s * x + c * y} 0 0 0 {qz} {qw}\n")
                fs.write(f"{t:.9f} {c * 1.1 - s * 0.2} {s * 1.1 + c * 0.2} 0 0 0 0 0 0 0\n")

    def tearDown(self):
        self.dir.cleanup()

    def test_a_run_too_fast_along_the_path_is_ahead_and_its_cross_drift_is_not_along(self):
        r = subprocess.run([sys.executable, TOOL, "--gt", os.path.join(self.dir.name, "gt.txt"), self.run],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        row = [x.strip() for x in r.stdout.splitlines()[2].split("|")[1:-1]]
        self.assertEqual(int(row[1]), 101)
        self.assertAlmostEqual(float(row[2]), 0.05, places=4)  # mean of 0.1 t over t in [0, 1]
        self.assertAlmostEqual(float(row[3]), 0.1, places=4)
        self.assertAlmostEqual(float(row[4]), 0.5 * math.hypot(0.1, 0.2), places=4)

    def test_a_tilted_first_pose_turns_the_run_by_the_gauge_yaw_not_by_its_euler_yaw(self):
        # The truth pitched by 80 deg about y, the run on the true positions and velocities but
        # turned by 0.05 rad about its body z (nearly the world x there: mostly a tilt error).
        # The gauge's yaw (the world-z rotation nearest R_gt R_est^T) is -0.0087 rad, so the run
        # stays on the path (along error ~ -2e-5 m, cross 0.0087 t); the Euler-yaw difference
        # would be -0.28 rad (along -0.019 m, error norm 0.14 m).
        d = self.dir.name
        b, a = math.radians(80), 0.05
        qg = (0, math.sin(b / 2), 0, math.cos(b / 2))
        qe = (math.sin(b / 2) * math.sin(a / 2), math.sin(b / 2) * math.cos(a / 2),
              math.cos(b / 2) * math.sin(a / 2), math.cos(b / 2) * math.cos(a / 2))  # qg * qz(a)
        with open(os.path.join(d, "gt.txt"), "w") as f:
            f.write("# t_ns px py pz qx qy qz qw vx vy vz wx wy wz\n")
            for k in range(101):
                f.write(f"{k * 10_000_000} {2 + k * 0.01} 3 1 {qg[0]} {qg[1]} {qg[2]} {qg[3]} 1 0 0 0 0 0\n")
        with open(os.path.join(self.run, "trajectory.txt"), "w") as ft, \
                open(os.path.join(self.run, "states.txt"), "w") as fs:
            for k in range(101):
                t = k * 0.01
                ft.write(f"{t:.9f} {2 + t} 3 1 {qe[0]} {qe[1]} {qe[2]} {qe[3]}\n")
                fs.write(f"{t:.9f} 1 0 0 0 0 0 0 0 0\n")
        r = subprocess.run([sys.executable, TOOL, "--gt", os.path.join(d, "gt.txt"), self.run],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        row = [x.strip() for x in r.stdout.splitlines()[2].split("|")[1:-1]]
        self.assertLess(abs(float(row[2])), 1e-4)
        self.assertLess(float(row[4]), 0.006)

    def test_a_run_without_its_states_is_refused_naming_the_file(self):
        os.remove(os.path.join(self.run, "states.txt"))
        r = subprocess.run([sys.executable, TOOL, "--gt", os.path.join(self.dir.name, "gt.txt"), self.run],
                           capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("states.txt", r.stderr)


if __name__ == "__main__":
    unittest.main()
