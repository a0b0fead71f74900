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
# Track 3's truth moves +1 px in u per 10 ms; it trails by 0.1 / 0.3 px (mean 0.18 px) and sits
# 0.2 px across the motion (in v).
T3_GT = [(100_000_000 + 10_000_000 * k, 30.0 + k) for k in range(5)]
T3_ALONG = [-0.1, -0.3, -0.1, -0.3, -0.1]
TRACKS = ["# gpeio tracks v1\n"] + [f"{t} 1 {u} 20.0\n" for t, u in
                                   ((10_000_000, 10.0), (30_000_000, 11.0), (60_000_000, 15.0),
                                    (250_000_000, 11.0))] + ["20000000 2 50.0 50.0\n",
                                                             "40000000 2 51.0 50.0\n",
                                                             "90000000 3 29.0 40.0\n"] + \
    [f"{t} 3 {u + e} 40.2\n" for (t, u), e in zip(T3_GT, T3_ALONG)]
ERRORS = ["feature_id,t_ns,age_s,u,v,u_gt,v_gt,depth_m\n",
          "1,30000000,0.02,11.0,20.0,10.0,20.0,1\n",
          "1,60000000,0.05,15.0,20.0,10.0,20.0,1\n",
          "1,250000000,0.24,11.0,20.0,10.0,20.0,1\n",
          "2,40000000,0.02,51.0,50.0,50.5,50.0,1\n"] + \
    [f"3,{t},{(t - 90_000_000) * 1e-9},{u + e},40.2,{u},40.0,1\n" for (t, u), e in zip(T3_GT, T3_ALONG)]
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
        rows, self.v = {}, {}
        for line in open(out):
            if not line.startswith("#"):
                t, fid, u, v = line.split()
                rows[(int(fid), int(t))] = float(u)
                self.v[(int(fid), int(t))] = float(v)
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

    def test_exact_along_zeroes_the_along_motion_error_and_keeps_the_cross_motion_one(self):
        r = self.run_mode("--mode", "exact-along")
        for t, u in T3_GT:
            self.assertAlmostEqual(r[(3, t)], u, places=5)
            self.assertAlmostEqual(self.v[(3, t)], 40.2, places=5)
        self.assertEqual(r[(3, 90_000_000)], 29.0)  # the first observation has no truth: kept
        self.assertEqual(r[(1, 60_000_000)], 15.0)  # a truth that does not move: kept

    def test_debias_along_removes_each_tracks_mean_along_motion_error_only(self):
        r = self.run_mode("--mode", "debias-along")
        mean = sum(T3_ALONG) / len(T3_ALONG)
        for (t, u), e in zip(T3_GT, T3_ALONG):
            self.assertAlmostEqual(r[(3, t)], u + e - mean, places=5)
            self.assertAlmostEqual(self.v[(3, t)], 40.2, places=5)

    def test_detrend_along_removes_each_tracks_straight_line_in_time_of_its_along_errors(self):
        # Track 3's along errors plus a drift of -0.1 px per 10 ms: the line goes, the
        # zigzag about it stays.
        d = self.dir.name
        drift = [-0.1 * k for k in range(5)]
        with open(os.path.join(d, "tracks.txt"), "w") as f:
            f.writelines(TRACKS[:8] + [f"{t} 3 {u + e + g} 40.2\n" for (t, u), e, g in zip(T3_GT, T3_ALONG, drift)])
        with open(os.path.join(d, "errors.csv"), "w") as f:
            f.writelines(ERRORS[:5] + [f"3,{t},{(t - 90_000_000) * 1e-9},{u + e + g},40.2,{u},40.0,1\n"
                                       for (t, u), e, g in zip(T3_GT, T3_ALONG, drift)])
        r = self.run_mode("--mode", "detrend-along")
        mean = sum(T3_ALONG) / len(T3_ALONG)  # the zigzag has no slope (symmetric about the middle)
        for (t, u), e in zip(T3_GT, T3_ALONG):
            self.assertAlmostEqual(r[(3, t)], u + e - mean, places=5)
            self.assertAlmostEqual(self.v[(3, t)], 40.2, places=5)

    def test_lead_along_moves_each_observation_forward_along_its_true_motion(self):
        r = self.run_mode("--mode", "lead-along", "--shift", "0.05")
        for (t, u), e in zip(T3_GT, T3_ALONG):
            self.assertAlmostEqual(r[(3, t)], u + e + 0.05, places=5)
            self.assertAlmostEqual(self.v[(3, t)], 40.2, places=5)

    def test_offset_moves_every_observation_of_a_track_by_one_vector_of_the_given_length(self):
        r = self.run_mode("--mode", "offset", "--shift", "0.05", "--seed", "3")
        shifts = [(r[(3, t)] - u - e, self.v[(3, t)] - 40.2) for (t, u), e in zip(T3_GT, T3_ALONG)]
        shifts.append((r[(3, 90_000_000)] - 29.0, self.v[(3, 90_000_000)] - 40.0))
        for du, dv in shifts:
            self.assertAlmostEqual(du, shifts[0][0], places=5)
            self.assertAlmostEqual(dv, shifts[0][1], places=5)
        self.assertAlmostEqual((shifts[0][0] ** 2 + shifts[0][1] ** 2) ** 0.5, 0.05, places=5)
        d1 = (r[(1, 10_000_000)] - 10.0, self.v[(1, 10_000_000)] - 20.0)
        self.assertNotAlmostEqual(d1[0], shifts[0][0], places=4)  # another track, another direction

    def test_process_adds_a_per_track_offset_correlated_part_and_white_noise_by_their_shares(self):
        def deviations(*args):
            r = self.run_mode("--mode", "process", "--sigma", "0.3", "--seed", "4", *args)
            return [(r[(3, t)] - u, self.v[(3, t)] - 40.0) for t, u in T3_GT]
        offset = deviations("--process", "1,0,0.05")  # all of the variance one constant per track
        for du, dv in offset:
            self.assertAlmostEqual(du, offset[0][0], places=5)
            self.assertAlmostEqual(dv, offset[0][1], places=5)
        self.assertGreater(abs(offset[0][0]) + abs(offset[0][1]), 1e-3)
        slow = deviations("--process", "0,1,1000")  # correlated over 1000 s: nearly constant
        for du, dv in slow:
            self.assertAlmostEqual(du, slow[0][0], delta=0.01)
        white = deviations("--process", "0,0,1")
        self.assertGreater(max(abs(a[0] - b[0]) for a, b in zip(white, white[1:])), 0.01)
        self.assertEqual(white, deviations("--process", "0,0,1"))  # the seed repeats it

    def test_jitter_perturbs_every_observation_and_the_seed_repeats_it(self):
        a = self.run_mode("--mode", "jitter", "--sigma", "0.02", "--seed", "5")
        b = self.run_mode("--mode", "jitter", "--sigma", "0.02", "--seed", "5")
        c = self.run_mode("--mode", "jitter", "--sigma", "0.02", "--seed", "6")
        self.assertEqual(a, b)
        self.assertNotEqual(a, c)
        d = [a[(3, t)] - u - e for (t, u), e in zip(T3_GT, T3_ALONG)]
        self.assertTrue(all(0 < abs(x) < 0.2 for x in d), d)

    def test_select_replaces_only_the_observations_meeting_every_condition(self):
        r = self.run_mode("--mode", "exact", "--select", "age>=0.04,t<0.2")
        self.assertEqual((r[(1, 30_000_000)], r[(1, 60_000_000)], r[(1, 250_000_000)]), (11.0, 10.0, 11.0))
        r = self.run_mode("--mode", "exact", "--select", "life<0.1")  # track 2 lives 0.02 s, track 1 0.24 s
        self.assertEqual((r[(2, 40_000_000)], r[(1, 60_000_000)]), (50.5, 15.0))
        r = self.run_mode("--mode", "exact", "--select", "radius<15", "--principal-point", "0", "20")
        self.assertEqual(r[(1, 60_000_000)], 10.0)  # truth 10 px from the point
        self.assertAlmostEqual(r[(3, T3_GT[0][0])], T3_GT[0][1] + T3_ALONG[0], places=5)  # 30 px: kept

    def test_select_by_patch_depth_step_replaces_the_observations_of_tracks_that_straddle_an_edge(self):
        # The same errors with eval-tracks' patch_depth_step: track 1 straddles an occlusion edge
        # at 60 ms only (step 0.8), tracks 2 and 3 never (0.02).
        d = self.dir.name
        with open(os.path.join(d, "errors.csv"), "w") as f:
            f.write(ERRORS[0].rstrip("\n") + ",patch_depth_step\n")
            f.writelines(r.rstrip("\n") + (",0.8\n" if r.startswith("1,60000000,") else ",0.02\n")
                         for r in ERRORS[1:])
        r = self.run_mode("--mode", "exact", "--select", "step>=0.3")  # that observation only
        self.assertEqual((r[(1, 30_000_000)], r[(1, 60_000_000)], r[(1, 250_000_000)]), (11.0, 10.0, 11.0))
        r = self.run_mode("--mode", "exact", "--select", "stepmax>=0.3")  # every observation of track 1
        self.assertEqual((r[(1, 30_000_000)], r[(1, 60_000_000)], r[(1, 250_000_000)]), (10.0, 10.0, 10.0))
        self.assertEqual(r[(2, 40_000_000)], 51.0)
        r = self.run_mode("--mode", "exact", "--select", "stepmax<0.3")
        self.assertEqual((r[(1, 60_000_000)], r[(2, 40_000_000)]), (15.0, 50.5))

    def test_exact_along_with_select_zeroes_the_along_error_of_the_selected_observations_only(self):
        r = self.run_mode("--mode", "exact-along", "--select", "age<0.025")  # track 3 at 10 and 20 ms of age
        for k, (t, u) in enumerate(T3_GT):
            self.assertAlmostEqual(r[(3, t)], u if k < 2 else u + T3_ALONG[k], places=5)
            self.assertAlmostEqual(self.v[(3, t)], 40.2, places=5)

    def test_time_shift_moves_each_exact_pixel_to_the_truth_at_the_shifted_time(self):
        r = self.run_mode("--mode", "exact", "--time-shift", "0.001")
        for t, u in T3_GT:  # the truth moves 100 px/s in u
            self.assertAlmostEqual(r[(3, t)], u + 0.1, places=5)
            self.assertAlmostEqual(self.v[(3, t)], 40.0, places=5)
        self.assertEqual(r[(1, 60_000_000)], 10.0)  # a truth that does not move stays

    def test_a_bad_select_or_time_shift_is_refused_by_name(self):
        d = self.dir.name
        for args, word in ((["--mode", "exact", "--select", "radius<5"], "--principal-point"),
                           (["--mode", "exact", "--select", "speed<5"], "speed<5"),
                           (["--mode", "debias", "--select", "t<1"], "--select"),
                           (["--mode", "exact", "--select", "stepmax>=0.3"], "patch_depth_step"),
                           (["--mode", "exact-young", "--age", "0.1", "--time-shift", "0.001"], "--time-shift")):
            r = subprocess.run([sys.executable, ORACLE, "--tracks", os.path.join(d, "tracks.txt"),
                                "--errors", os.path.join(d, "errors.csv"), *args,
                                "--out", os.path.join(d, "x.txt")], capture_output=True, text=True)
            self.assertNotEqual(r.returncode, 0, args)
            self.assertIn(word, r.stderr)
            self.assertFalse(os.path.exists(os.path.join(d, "x.txt")))

    def test_a_partial_mode_without_its_input_is_refused_by_name(self):
        d = self.dir.name
        r = subprocess.run([sys.executable, ORACLE, "--tracks", os.path.join(d, "tracks.txt"),
                            "--errors", os.path.join(d, "errors.csv"), "--mode", "exact-young",
                            "--out", os.path.join(d, "x.txt")], capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("--age", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(d, "x.txt")))
        for mode, extra, why in (("process", [], "--process B,C,T goes with --mode process"),
                                 ("process", ["--process", "0.6,0.6,1"], "B + C at most 1"),
                                 ("iid", ["--process", "0,0,1"], "--process B,C,T goes with --mode process")):
            r = subprocess.run([sys.executable, ORACLE, "--tracks", os.path.join(d, "tracks.txt"),
                                "--errors", os.path.join(d, "errors.csv"), "--mode", mode, *extra,
                                "--out", os.path.join(d, "x.txt")], capture_output=True, text=True)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn(why, r.stderr)


if __name__ == "__main__":
    unittest.main()
