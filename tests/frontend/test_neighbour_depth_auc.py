#!/usr/bin/env python3
"""reports/report/neighbour_depth_auc.py: the AUC of the neighbour depth step for the edge label
of reports/frontend/track_set.md, section 18, and refusals by name."""
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "reports", "report", "neighbour_depth_auc.py")
HEAD = "feature_id,t_ns,age_s,u,v,u_gt,v_gt,depth_m,patch_depth_step\n"


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


def write_dataset(d):
    """Five tracks, six observations each, 1 ms apart. Tracks 1 (1 m) and 2 (2 m) are 5 px apart
    and straddle an edge at their third observation (a patch depth step of 0.5 for track 1, inf for
    track 2: a ray of its patch misses the scene); tracks 3 and 4 are 5 px apart at 1.5 m, track 5
    100 px from all, at 3 m: flat."""
    os.makedirs(d)
    where = {1: (50, 50, 1.0), 2: (55, 50, 2.0), 3: (150, 50, 1.5), 4: (150, 55, 1.5), 5: (100, 150, 3.0)}
    with open(os.path.join(d, "track_errors.csv"), "w") as f:
        f.write(HEAD)
        for fid, (u, v, z) in where.items():
            for i in range(6):
                step = (0.5 if fid == 1 else "inf") if (fid <= 2 and i == 2) else 0.01
                f.write(f"{fid},{1000000 * i + fid},0,{u},{v},{u},{v},{z},{step}\n")


class NeighbourDepthAuc(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.a = os.path.join(self.tmp.name, "a")
        write_dataset(self.a)

    def tearDown(self):
        self.tmp.cleanup()

    def row(self, out, r):
        for line in out.splitlines():
            if line.startswith(f"| {r} | 0 |"):
                return [c.strip() for c in line.strip("|").split("|")]
        self.fail(f"no row for R {r} in\n{out}")

    def test_the_two_depths_beside_an_edge_track_separate_it_completely(self):
        p = run("--radius", "12,4", "--noise", "0", self.a)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("rows 30; edge (stepmax >= 0.3) 0.400; own step >= 0.3 0.067 (infinite, a ray of the patch "
                      "misses the scene: 0.500 of them)", p.stdout)
        # R 12: tracks 1 and 2 see a step of 1 (2 m against 1 m), 3 and 4 of 0, 5 no neighbour.
        # Own step: its 2 rows against 10 rows at 1 and 18 at 0: (18 + 10 / 2) / 28.
        # Every edge row's running maximum reaches 0.3, no other row's.
        self.assertEqual(self.row(p.stdout, "12"), ["12", "0", "0.800", "1.000", "0.821", "1.000", "0.821",
                                                    "1.000", "0.821", "1.000", "1.000", "0.000"])
        # R 4: no neighbour for anyone, every signal 0: chance; no row with a neighbour.
        r4 = self.row(p.stdout, "4")
        self.assertEqual((r4[2], r4[3], r4[9]), ("0.000", "0.500", "-"))

    def assert_refused(self, mode, text, message):
        """Writes text to the dataset's file (mode "w" or "a"); the script must refuse it with
        message, preceded by the file's path."""
        path = os.path.join(self.a, "track_errors.csv")
        with open(path, mode) as f:
            f.write(text)
        p = run(self.a)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn(f"{path}: {message}", p.stderr)

    def test_a_file_without_the_patch_depth_column_is_refused_naming_it(self):
        self.assert_refused("w", "feature_id,t_ns,u,v,depth_m\n1,1,0,0,1\n", "no column patch_depth_step")

    def test_a_depth_that_is_not_positive_is_refused_naming_its_line(self):
        self.assert_refused("a", "9,1,0,0,0,0,0,-1,0\n", "line 32: depth_m not positive")


if __name__ == "__main__":
    unittest.main()
