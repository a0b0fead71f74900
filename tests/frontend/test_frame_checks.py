#!/usr/bin/env python3
"""reports/report/frame_checks.py: along / cross errors of the start and the result against the
track truth, the share of the start's error the result keeps, and refusals by name."""
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "reports", "report", "frame_checks.py")
HEADER = ("feature_id,t_ns,last_obs_t_ns,birth_t_ns,u_birth,v_birth,u_last,v_last,vu,vv,u_pred,"
          "v_pred,u_aligned,v_aligned,ncc,iterations,outcome\n")


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


class FrameChecks(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        d = self.tmp.name
        # One track moving +x at 100 px/s: truth u = 10 + 100 t, v = 20.
        self.errors = os.path.join(d, "track_errors.csv")
        with open(self.errors, "w") as f:
            f.write("feature_id,t_ns,age_s,u,v,u_gt,v_gt,depth_m\n")
            for k in range(0, 21):
                t = k * 10_000_000
                f.write(f"7,{t},0,0,0,{10 + 100 * t * 1e-9},20,1\n")
        # Checks at 50 and 150 ms: the start trails by 0.4 and 0.2 px, the result by a tenth of
        # that and 0.05 px across (+v, the motion rotated by +90 degrees in (u, v)); a dropped
        # check is left out.
        self.checks = os.path.join(d, "checks.csv")
        with open(self.checks, "w") as f:
            f.write(HEADER)
            for t, lag in ((50_000_000, 0.4), (150_000_000, 0.2)):
                u = 10 + 100 * t * 1e-9
                f.write(f"7,{t},{t - 5_000_000},0,10,20,0,0,100,0,{u - lag},20,"
                        f"{u - lag / 10},20.05,0.99,3,kept\n")
            f.write("7,100000000,95000000,0,10,20,0,0,100,0,5,5,5,5,0.2,8,dropped_ncc\n")

    def tearDown(self):
        self.tmp.cleanup()

    def test_errors_along_and_cross_the_motion_and_the_kept_share(self):
        r = run("--truth", "track", "--case", "demo", "-", self.checks, self.errors)
        self.assertEqual(r.returncode, 0, r.stderr)
        row = [l for l in r.stdout.splitlines() if l.startswith("| demo | 2 |")]
        self.assertEqual(len(row), 1, r.stdout)
        cells = [c.strip() for c in row[0].strip("|").split("|")]
        # scene, checks, start along, start cross, start rms, result along, cross, rms, share
        self.assertEqual(cells[2], "-0.300")
        self.assertEqual(cells[3], "+0.000")
        self.assertEqual(cells[5], "-0.030")
        self.assertEqual(cells[6], "+0.050")
        self.assertEqual(cells[8], "+0.100")

    def test_birth_truth_without_its_binary_is_refused_by_name(self):
        r = run("--case", "demo", "-", self.checks, self.errors)
        self.assertEqual(r.returncode, 2)
        self.assertIn("--gpeio", r.stderr)

    def test_a_checks_file_without_its_columns_is_refused_naming_the_file(self):
        bad = os.path.join(self.tmp.name, "bad.csv")
        with open(bad, "w") as f:
            f.write("feature_id,t_ns\n1,2\n")
        r = run("--truth", "track", "--case", "demo", "-", bad, self.errors)
        self.assertEqual(r.returncode, 2)
        self.assertIn("bad.csv", r.stderr)
        self.assertIn("u_pred", r.stderr)


if __name__ == "__main__":
    unittest.main()
