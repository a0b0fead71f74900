#!/usr/bin/python3
"""reports/report/track_oracle.py: the partial modes replace (or drop) only what they select."""
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ORACLE = os.path.join(HERE, "..", "..", "reports", "report", "track_oracle.py")

# Track 1: first observation at 10 ms (no truth), later ones 1 px off in u, one of them 5 px
# off; frames at 0 and 50 ms, so its first check is at 50 ms. Track 2 ends at a frame check.
TRACKS = ["# gpeio tracks v1\n"] + [f"{t} 1 {u} 20.0\n" for t, u in
                                   ((10_000_000, 10.0), (30_000_000, 11.0), (60_000_000, 15.0),
                                    (250_000_000, 11.0))] + ["20000000 2 50.0 50.0\n",
                                                             "40000000 2 51.0 50.0\n"]
ERRORS = ["feature_id,t_ns,age_s,u,v,u_gt,v_gt,depth_m\n",
          "1,30000000,0.02,11.0,20.0,10.0,20.0,1\n",
          "1,60000000,0.05,15.0,20.0,10.0,20.0,1\n",
          "1,250000000,0.24,11.0,20.0,10.0,20.0,1\n",
          "2,40000000,0.02,51.0,50.0,50.5,50.0,1\n"]
LIFE = ["feature_id,first_t_ns,last_t_ns,updates,released,end,last_u,last_v\n",
        "1,10000000,250000000,4,1,left_image,11,20\n",
        "2,20000000,40000000,2,1,frame_mismatch,51,50\n"]
FRAMES = ["# t image_path\n", "0.0 images/a.png\n", "0.05 images/b.png\n", "0.3 images/c.png\n"]


class PartialModes(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        d = self.dir.name
        for name, rows in (("tracks.txt", TRACKS), ("errors.csv", ERRORS), ("life.csv", LIFE),
                           ("images.txt", FRAMES)):
            with open(os.path.join(d, name), "w") as f:
                f.writelines(rows)

    def tearDown(self):
        self.dir.cleanup()

    def run_mode(self, *args):
        d = self.dir.name
        out = os.path.join(d, "out_%d.txt" % len(os.listdir(d)))
        r = subprocess.run([sys.executable, ORACLE, "--tracks", os.path.join(d, "tracks.txt"),
                            "--errors", os.path.join(d, "errors.csv"), "--lifecycle",
                            os.path.join(d, "life.csv"), "--frames", os.path.join(d, "images.txt"),
                            "--out", out, *args], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        rows = {}
        for line in open(out):
            if not line.startswith("#"):
                t, fid, u, v = line.split()
                rows[(int(fid), int(t))] = float(u)
        return rows

    def test_exact_gross_replaces_only_the_observations_beyond_the_threshold(self):
        r = self.run_mode("--mode", "exact-gross", "--threshold", "3")
        self.assertEqual(r[(1, 60_000_000)], 10.0)
        self.assertEqual(r[(1, 30_000_000)], 11.0)

    def test_exact_young_replaces_only_the_observations_younger_than_the_age(self):
        r = self.run_mode("--mode", "exact-young", "--age", "0.1")
        self.assertEqual((r[(1, 30_000_000)], r[(1, 60_000_000)], r[(1, 250_000_000)]), (10.0, 10.0, 11.0))

    def test_exact_unchecked_replaces_the_observations_before_the_first_frame_after_the_start(self):
        r = self.run_mode("--mode", "exact-unchecked")
        self.assertEqual((r[(1, 30_000_000)], r[(1, 60_000_000)]), (10.0, 15.0))
        self.assertEqual(r[(1, 10_000_000)], 10.0)  # the first observation is kept as tracked

    def test_exact_doomed_replaces_the_tracks_the_front_end_dropped(self):
        r = self.run_mode("--mode", "exact-doomed")
        self.assertEqual(r[(2, 40_000_000)], 50.5)
        self.assertEqual(r[(1, 60_000_000)], 15.0)

    def test_debias_subtracts_each_tracks_mean_error(self):
        r = self.run_mode("--mode", "debias")
        mean = (1.0 + 5.0 + 1.0) / 3
        self.assertAlmostEqual(r[(1, 60_000_000)], 15.0 - mean, places=5)
        self.assertAlmostEqual(r[(2, 40_000_000)], 50.5, places=5)

    def test_drop_selected_removes_instead_of_replacing(self):
        r = self.run_mode("--mode", "exact-unchecked", "--drop-selected")
        self.assertNotIn((1, 30_000_000), r)
        self.assertIn((1, 60_000_000), r)

    def test_a_partial_mode_without_its_input_is_refused_by_name(self):
        d = self.dir.name
        r = subprocess.run([sys.executable, ORACLE, "--tracks", os.path.join(d, "tracks.txt"),
                            "--errors", os.path.join(d, "errors.csv"), "--mode", "exact-young",
                            "--out", os.path.join(d, "x.txt")], capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("--age", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(d, "x.txt")))


if __name__ == "__main__":
    unittest.main()
