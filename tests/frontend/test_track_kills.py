#!/usr/bin/env python3
"""reports/report/track_kills.py and reid_stages.py: a released track's end against the truth
of its last observations, the frame-check test that ended it, the re-identification line of
gpeio track per scene, and refusals by name."""
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
KILLS = os.path.join(HERE, "..", "..", "reports", "report", "track_kills.py")
STAGES = os.path.join(HERE, "..", "..", "reports", "report", "reid_stages.py")
CHECKS = ("feature_id,t_ns,last_obs_t_ns,birth_t_ns,u_birth,v_birth,u_last,v_last,vu,vv,u_pred,"
          "v_pred,u_aligned,v_aligned,ncc,iterations,deformation,quadrant_shift,quadrant_limit,outcome\n")


def run(script, *args):
    return subprocess.run([sys.executable, script, *args], capture_output=True, text=True)


class TrackKills(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        d = self.tmp.name
        # Track 1: 0.1 px off, killed by a quadrant shift (a false kill). Track 2: 2 px off,
        # killed by a 2 px disagreement. Track 3: 0.2 px off, left the image. Track 4 was never
        # released (not counted).
        with open(os.path.join(d, "track_lifecycle.csv"), "w") as f:
            f.write("feature_id,first_t_ns,last_t_ns,updates,released,end,last_u,last_v\n")
            f.write("1,0,40,5,1,frame_mismatch,0,0\n2,0,40,5,1,frame_mismatch,0,0\n")
            f.write("3,0,40,5,1,left_image,0,0\n4,0,40,5,0,frame_mismatch,0,0\n")
        with open(os.path.join(d, "track_errors.csv"), "w") as f:
            f.write("feature_id,t_ns,age_s,u,v,u_gt,v_gt,depth_m\n")
            for i, e in ((1, 0.1), (2, 2.0), (3, 0.2), (4, 0.1)):
                for t in range(0, 50, 10):
                    f.write(f"{i},{t},0,{10 + e},20,10,20,1\n")
        with open(os.path.join(d, "checks.csv"), "w") as f:
            f.write(CHECKS)
            f.write("1,50,40,0,10,20,10,20,0,0,10,20,10.1,20,0.995,4,0.01,0.5,0.3,dropped_offset\n")
            f.write("2,50,40,0,10,20,10,20,0,0,10,20,12,20,0.97,4,0.01,0.1,0.3,dropped_offset\n")
            f.write("4,50,40,0,10,20,10,20,0,0,10,20,10,20,0.5,4,0,0,0.3,dropped_ncc\n")
        self.dir = d

    def tearDown(self):
        self.tmp.cleanup()

    def test_a_kill_within_half_a_pixel_is_false_and_named_by_its_test(self):
        r = run(KILLS, "--case", "s", self.dir)
        self.assertEqual(r.returncode, 0, r.stderr)
        row = [l for l in r.stdout.splitlines() if l.startswith("| s |")][0].split("|")
        cells = [c.strip() for c in row[1:-1]]
        self.assertEqual(cells[2], "2.0")           # released frame_mismatch ends
        self.assertEqual(cells[4], "1.0 (50 %)")    # false kills
        self.assertEqual(cells[5], "0.0 (0.0)")     # ncc
        self.assertEqual(cells[6], "1.0 (0.0)")     # disagreement: track 2, not false
        self.assertEqual(cells[8], "1.0 (1.0)")     # quadrant: track 1, false
        self.assertEqual(cells[9], "1.0")           # false with NCC >= 0.99
        self.assertEqual(cells[10], "1.0")          # left_image ends

    def test_a_frame_mismatch_end_without_its_check_is_refused_naming_the_file(self):
        with open(os.path.join(self.dir, "checks.csv"), "w") as f:
            f.write(CHECKS)
        r = run(KILLS, "--case", "s", self.dir)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("checks.csv", r.stderr)
        self.assertIn("no dropped check of feature 1", r.stderr)

    def test_reid_stages_averages_the_line_of_gpeio_track_per_scene(self):
        logs = []
        for k, (rev, low) in enumerate(((4, 3), (6, 5))):
            p = os.path.join(self.dir, f"t{k}.log")
            with open(p, "w") as f:
                f.write(f"  re-identification: 20 banked, {rev} revived, 10 expired (furthest step: "
                        f"not_searched 0, predicted_outside 7, low_ncc {low}), 2 waiting at the end\n")
            logs += ["--case", "s", p]
        r = run(STAGES, *logs)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("| s | 2 | 20.0 | 5.0 | 10.0 | 2.0 | 0.0 | 7.0 | 4.0 |", r.stdout)

    def test_reid_stages_refuses_a_log_without_the_line_by_name(self):
        p = os.path.join(self.dir, "empty.log")
        open(p, "w").close()
        r = run(STAGES, "--case", "s", p)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("empty.log", r.stderr)


if __name__ == "__main__":
    unittest.main()
