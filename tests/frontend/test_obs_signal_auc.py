#!/usr/bin/env python3
"""reports/report/obs_signal_auc.py: the AUC of a per-observation signal for the edge and drift
labels of reports/frontend/track_set.md, section 17, and refusals by name."""
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "reports", "report", "obs_signal_auc.py")
DIAG = ("t_ns,feature_id,quality,track_mean_quality,flow_angle,flow_angle_change,batch_events,"
        "evaluations,step_px,theta,batch_span_s,age_s,frames_passed,check_ncc,check_quadrant_shift,"
        "check_deformation\n")


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


def write_dataset(d, shift):
    """Tracks 1-4 moving along +u at 1 px per observation. Tracks 1 and 2 straddle an edge
    (a patch depth step of 0.5 at one observation) and have quality 0.7 (+ shift); 3 and 4
    are flat with quality 0.9. Track 1's last observation lags 2 px along the motion (drift)."""
    os.makedirs(d)
    with open(os.path.join(d, "obs_diag.csv"), "w") as f, open(os.path.join(d, "track_errors.csv"), "w") as g:
        f.write(DIAG)
        g.write("feature_id,t_ns,age_s,u,v,u_gt,v_gt,depth_m,patch_depth_step\n")
        for fid in (1, 2, 3, 4):
            q = (0.7 + shift) if fid <= 2 else 0.9
            for i in range(6):
                t = 10 * i + 1
                f.write(f"{t},{fid},{q},{q},0,0,50,2,0.1,0,0.01,{0.01 * i},0,0,0,0\n")
                lag = 2.0 if (fid == 1 and i == 5) else 0.0
                step = 0.5 if (fid <= 2 and i == 2) else 0.01
                g.write(f"{fid},{t},0,{i - lag},5,{i},5,1,{step}\n")


class ObsSignalAuc(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.a = os.path.join(self.tmp.name, "a")
        self.b = os.path.join(self.tmp.name, "b")
        write_dataset(self.a, 0.0)
        write_dataset(self.b, 0.01)

    def tearDown(self):
        self.tmp.cleanup()

    def row(self, out, name, after=""):
        """The cells of the first table row named name after the first line starting with after."""
        lines = out.splitlines()
        if after:
            lines = lines[next(i for i, l in enumerate(lines) if l.startswith(after)):]
        for line in lines:
            if line.startswith(f"| {name} |"):
                return [c.strip() for c in line.strip("|").split("|")]
        self.fail(f"no row {name} in\n{out}")

    def test_a_signal_lower_on_the_edge_tracks_separates_them_completely(self):
        p = run(f"{self.a}:{self.a}", f"{self.b}:{self.b}")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("rows 48; edge (stepmax >= 0.3) 0.500; drift (|along| > 1.0 px) 0.042 (2 rows)", p.stdout)
        q = self.row(p.stdout, "quality")
        self.assertEqual(q[1], "1.000 -")  # edge: lower quality on every edge track's row
        self.assertEqual(self.row(p.stdout, "evaluations")[1], "0.500 +")  # a constant: chance
        # The drift rows (track 1's last: quality 0.7 and 0.71) against the 46 others (11 at
        # 0.7, 11 at 0.71, 24 at 0.9): larger in (0 + 5.5 + 11 + 5.5) / 92 of the pairs.
        self.assertEqual(q[3], "0.761 -")
        combined = self.row(p.stdout, "all signals, logistic regression fitted on the other datasets")
        self.assertGreater(float(combined[1]), 0.99)
        # One sample per track: 8 tracks, 4 of them on an edge, told apart by their quality.
        self.assertIn("tracks 8; edge 0.500;", p.stdout)
        self.assertEqual(self.row(p.stdout, "n", "tracks "), ["n", "0.500 +"])
        self.assertEqual(self.row(p.stdout, "min_quality", "tracks "), ["min_quality", "1.000 -"])

    def test_a_diagnostics_file_without_its_columns_is_refused_naming_the_file(self):
        path = os.path.join(self.a, "obs_diag.csv")
        with open(path, "w") as f:
            f.write("t_ns,feature_id\n1,1\n")
        p = run(f"{self.a}:{self.a}")
        self.assertNotEqual(p.returncode, 0)
        self.assertIn(f"{path}: no column quality, age_s", p.stderr)


if __name__ == "__main__":
    unittest.main()
