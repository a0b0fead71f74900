#!/usr/bin/python3
"""Tests of reports/regenerate.sh, the study files' `report:` recipes and the tree checks
(tests/reports/check_report_paths.py, tests/reports/check_pngs.py), reports/report/track_reid.py
and reports/report/track_trail.py / track_lead.py.

Run by ctest (tests/reports/CMakeLists.txt) as
  /usr/bin/python3 test_reports.py BUILD_DIR TestCase.test_name
BUILD_DIR holds tools/gpeio (the smoke test runs it: whole_room, one seed, 3 s, both twins).
"""
import glob
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(os.path.dirname(HERE))
REGENERATE = os.path.join(SRC, "reports", "regenerate.sh")
BUILD = None


def run(cmd, env=None, cwd=None):
    return subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=cwd)


class Base(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="gpeio_reports_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def regenerate(self, *args, build=None):
        env = dict(os.environ, GPEIO_BUILD_DIR=build or BUILD, TMPDIR=self.tmp)
        return run([REGENERATE, *args], env=env)

    def git_tree(self, files):
        """A scratch git checkout holding files {path: bytes or text}, committed."""
        root = os.path.join(self.tmp, "tree")
        for path, body in files.items():
            p = os.path.join(root, path)
            os.makedirs(os.path.dirname(p), exist_ok=True)
            with open(p, "wb") as f:
                f.write(body if isinstance(body, bytes) else body.encode())
        g = ["git", "-C", root, "-c", "user.name=t", "-c", "user.email=t@t"]
        for c in (["init", "-q"], ["add", "-A"], ["commit", "-qm", "t"]):
            p = run((g[:3] if c[0] == "init" else g) + c)
            self.assertEqual(p.returncode, 0, p.stderr)
        return root


class Regenerate(Base):
    def test_smoke_run_rebuilds_and_compares_a_committed_report(self):
        before = run(["git", "-C", SRC, "status", "--porcelain", "--", "reports"]).stdout
        out = os.path.join(self.tmp, "regen")
        p = self.regenerate("whole_room", "--smoke", "--jobs", "2", "--out", out)
        self.assertEqual(p.returncode, 0, p.stderr[-3000:] + p.stdout[-3000:])
        # the study ran into the scratch folder with the smoke settings, from the study file
        self.assertTrue(os.path.isfile(os.path.join(out, "study", "study.json")))
        smoke = yaml.safe_load(open(os.path.join(out, "smoke_whole_room.yaml")))
        self.assertEqual(smoke["seeds"], [1])
        self.assertEqual(smoke["duration_s"], 3)
        # each report command wrote under RESULTS, and the summary compared the committed tables
        for f in ("report.md", "consistency.md", "consistency_posyaw_first.md"):
            self.assertTrue(os.path.isfile(os.path.join(out, "results", "whole_room", f)), f)
            self.assertRegex(p.stdout, r"(same|CHANGED) +whole_room/" + re.escape(f))
        self.assertRegex(p.stdout, r"'room', 'ct-imu: ok/runs': 2/2 -> 1/1")  # a changed cell
        self.assertRegex(p.stdout, r"\d+ committed files compared")
        # nothing committed was touched
        self.assertEqual(run(["git", "-C", SRC, "status", "--porcelain", "--", "reports"]).stdout, before)

    def test_refuses_a_missing_binary_or_one_built_from_another_commit(self):
        fake = os.path.join(self.tmp, "build")
        p = self.regenerate("whole_room", "--smoke", build=fake)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn(f"'{fake}/tools/gpeio' does not exist", p.stderr)
        os.makedirs(os.path.join(fake, "tools", "generated"))
        exe = os.path.join(fake, "tools", "gpeio")
        with open(exe, "w") as f:
            f.write("#!/bin/sh\necho ran >> \"$0.calls\"\n")
        os.chmod(exe, 0o755)
        parent = run(["git", "-C", SRC, "rev-parse", "--short", "HEAD~1"]).stdout.strip()
        if not parent:
            self.skipTest("the checkout has a single commit")
        with open(os.path.join(fake, "tools", "generated", "gpeio_source_version.h"), "w") as f:
            f.write(f'#pragma once\n#define GPEIO_SOURCE_VERSION "{parent}"\n')
        p = self.regenerate("whole_room", "--smoke", build=fake)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn(f"was built from '{parent}'", p.stderr)
        self.assertIn("rebuild it", p.stderr)
        self.assertFalse(os.path.exists(exe + ".calls"))  # refused before running anything

    def test_refuses_an_out_folder_that_is_not_empty(self):
        out = os.path.join(self.tmp, "taken")
        os.makedirs(out)
        with open(os.path.join(out, "mine.txt"), "w") as f:
            f.write("keep me\n")
        p = self.regenerate("whole_room", "--smoke", "--out", out)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn(f"--out '{out}' exists and is not empty", p.stderr)
        self.assertEqual(os.listdir(out), ["mine.txt"])
        self.assertEqual(open(os.path.join(out, "mine.txt")).read(), "keep me\n")

    def test_names_an_unknown_study_and_a_study_without_recipe(self):
        p = self.regenerate("no_such_study")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("no study file reports/studies/no_such_study.yaml", p.stderr)
        self.assertIn("whole_room", p.stderr)  # the committed studies are listed
        p = run(["/usr/bin/python3", os.path.join(SRC, "reports", "report", "regenerate_tool.py"),
                 "commands", os.path.join(SRC, "reports", "studies", "smoke.yaml")])
        self.assertEqual(p.returncode, 2)
        self.assertIn("smoke.yaml: key 'report'", p.stderr)
        p = self.regenerate("whole_room", "--jobs", "0")
        self.assertEqual(p.returncode, 2)
        self.assertIn("--jobs '0'", p.stderr)


class Recipes(Base):
    def test_every_results_folder_is_written_by_a_study_recipe(self):
        written = {}
        for f in sorted(glob.glob(os.path.join(SRC, "reports", "studies", "*.yaml"))):
            for c in yaml.safe_load(open(f)).get("report", []):
                for folder in re.findall(r'"\$RESULTS/([^/"]+)', c):
                    written.setdefault(folder, []).append(os.path.basename(f))
        folders = sorted(d for d in os.listdir(os.path.join(SRC, "reports", "results"))
                         if os.path.isdir(os.path.join(SRC, "reports", "results", d)))
        self.assertTrue(folders)
        for d in folders:
            # A folder made by another command than a study (e.g. gpeio table1) carries its recipe.
            own = os.path.join(SRC, "reports", "results", d, "REGENERATE.sh")
            if os.access(own, os.X_OK):
                continue
            self.assertIn(d, written, f"reports/results/{d} is written by no study's report: list "
                                      "and holds no executable REGENERATE.sh")
        for d, studies in written.items():
            self.assertIn(d, folders, f"{studies} write reports/results/{d}, which does not exist")


    def test_every_committed_study_file_is_accepted_by_the_harness(self):
        gpeio = os.path.join(BUILD, "tools", "gpeio")
        if not os.path.isfile(gpeio):
            self.skipTest(f"{gpeio} not built")
        shared = os.path.abspath(os.environ.get("GPEIO_SHARED_DATA") or os.path.join(SRC, "..", "shared", "data"))
        env = dict(os.environ, GPEIO_SHARED_DATA=shared)
        for f in sorted(glob.glob(os.path.join(SRC, "reports", "studies", "*.yaml"))):
            if "poster" in open(f).read() and not os.path.isdir(shared):
                continue  # the poster scene's trajectory is in the shared data
            p = run([gpeio, "montecarlo", "--study", f, "--out", os.path.join(self.tmp, "x"), "--list"], env=env)
            self.assertEqual(p.returncode, 0, f"{f}: {p.stderr}")
        bad = os.path.join(self.tmp, "bad.yaml")
        with open(bad, "w") as fh:
            fh.write("name: bad\nscenes: [shapes]\nduration_s: 1\nmethods: [gp-imu]\nseeds: [1]\n"
                     "report: 3\n")
        p = run([gpeio, "montecarlo", "--study", bad, "--out", os.path.join(self.tmp, "y"), "--list"])
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("bad.yaml:6: key 'report': expected a non-empty list", p.stderr)


class TreeChecks(Base):
    def check(self, script, root):
        return run(["/usr/bin/python3", os.path.join(HERE, script), root])

    def test_every_study_and_results_path_named_in_markdown_exists(self):
        p = self.check("check_report_paths.py", SRC)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertRegex(p.stdout, r"[1-9]\d* study / results paths named in markdown files, 0 missing")

    def test_a_missing_path_or_a_path_absent_at_its_commit_is_named(self):
        root = self.git_tree({"reports/studies/a.yaml": "name: a\n",
                              "doc.md": "ok `reports/studies/a.yaml`, placeholder reports/results/NAME\n"})
        p = self.check("check_report_paths.py", root)
        self.assertEqual(p.returncode, 0, p.stderr)
        head = run(["git", "-C", root, "rev-parse", "--short", "HEAD"]).stdout.strip()
        with open(os.path.join(root, "doc.md"), "a") as f:
            f.write(f"gone: `reports/studies/b.yaml`\nat its commit: `{head}:reports/studies/a.yaml`\n"
                    f"never there: `{head}:reports/results/c`\n")
        run(["git", "-C", root, "add", "doc.md"])
        p = self.check("check_report_paths.py", root)
        self.assertEqual(p.returncode, 1)
        self.assertIn("doc.md:2: 'reports/studies/b.yaml' does not exist", p.stderr)
        self.assertIn(f"doc.md:4: '{head}:reports/results/c' does not exist at commit {head}", p.stderr)
        self.assertNotIn("doc.md:3", p.stderr)
        self.assertIn("2 missing", p.stdout)

    def test_no_committed_file_holds_an_absolute_path_of_a_machine(self):
        p = self.check("check_machine_paths.py", SRC)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertRegex(p.stdout, r"[1-9]\d* committed text files, 0 machine paths")

    def test_a_machine_path_in_a_committed_file_is_named(self):
        home, tmp = "/" + "home/alice/gpeio/out", "/" + "tmp/run_1"  # not literal: this file is checked too
        root = self.git_tree({"reports/a.md": f"fine: reports/results/x, https://host{home}\nmade in {home}\n",
                              "reports/b.json": f'{{"run_dir": "{tmp}"}}\n',
                              "reports/c.png": b"\x89PNG\r\n\x1a\n\xff\xfe" + home.encode()})
        p = self.check("check_machine_paths.py", root)
        self.assertEqual(p.returncode, 1)
        self.assertIn(f"reports/a.md:2: '{home}'", p.stderr)
        self.assertIn(f"reports/b.json:1: '{tmp}'", p.stderr)
        self.assertIn("2 machine paths", p.stdout)

    def test_committed_pngs_are_few_per_folder_and_small(self):
        p = self.check("check_pngs.py", SRC)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn(", 0 problems", p.stdout)

    def test_a_large_png_or_a_crowded_results_folder_is_named(self):
        png = b"\x89PNG\r\n\x1a\n"
        files = {f"reports/results/s/f{i}.png": png for i in range(4)}
        files["reports/frontend/big.png"] = png + b"\0" * (100 * 1024)
        p = self.check("check_pngs.py", self.git_tree(files))
        self.assertEqual(p.returncode, 1)
        self.assertIn("reports/frontend/big.png: 102408 bytes (at most 102400", p.stderr)
        self.assertIn("reports/results/s/: 4 PNGs (at most 3", p.stderr)
        self.assertIn("2 problems", p.stdout)


class TrackScripts(Base):
    """The front-end study scripts of reports/report on small hand-made inputs."""

    def write_csv(self, path, header, rows):
        with open(path, "w") as f:
            f.write(",".join(header) + "\n")
            f.writelines(",".join(str(x) for x in r) + "\n" for r in rows)

    def nees_axes_run(self, name, phi_world):
        """A run folder at rest at the identity: the estimate at 0.5 s is off by the rotation
        phi_world (rad; T_true = T_est Exp(phi)), with orientation sigmas 0.01 / 0.02 / 0.03 rad
        about x / y / z (z up)."""
        r = os.path.join(self.tmp, name)
        os.makedirs(os.path.join(r, "dataset"))
        os.makedirs(os.path.join(r, "run"))
        with open(os.path.join(r, "dataset", "groundtruth_full.txt"), "w") as f:
            f.write("# t_ns px py pz qx qy qz qw vx vy vz wx wy wz bax bay baz bgx bgy bgz\n")
            f.writelines(f"{k * 100_000_000} 0 0 0 0 0 0 1" + " 0" * 12 + "\n" for k in range(11))
        a = math.sqrt(sum(x * x for x in phi_world))
        q = [-x / a * math.sin(a / 2) for x in phi_world] + [math.cos(a / 2)]  # R_est = Exp(-phi)
        with open(os.path.join(r, "run", "trajectory.txt"), "w") as f:
            f.write("# timestamp tx ty tz qx qy qz qw\n0.0 0 0 0 0 0 0 1\n")
            f.write("0.5 0 0 0 " + " ".join(f"{x:.12f}" for x in q) + "\n")
        var = [1e-4, 1e-4, 1e-4, 1e-4, 4e-4, 9e-4]
        upper = [var[i] if i == j else 0.0 for i in range(6) for j in range(i, 6)]
        with open(os.path.join(r, "run", "covariance.txt"), "w") as f:
            f.write("# gpeio pose covariance v1\n")
            f.writelines(f"{t} " + " ".join(str(x) for x in upper) + "\n" for t in (0, 500_000_000))
        return r

    def test_nees_axes_puts_an_orientation_error_on_its_covariance_axis_and_in_yaw_or_tilt(self):
        script = os.path.join(SRC, "reports", "report", "nees_axes.py")
        tilt = self.nees_axes_run("tilt", (0.02, 0, 0))  # 2 sigma about x, the smallest axis
        yaw = self.nees_axes_run("yaw", (0, 0, 0.03))    # 1 sigma about z (up), the largest
        p = run(["/usr/bin/python3", script, tilt, yaw, "--step", "1", "--span", "0.4", "1"])
        self.assertEqual(p.returncode, 0, p.stderr)
        rows = [line.split("|") for line in p.stdout.splitlines() if line.startswith(f"| {self.tmp}")]
        self.assertEqual(len(rows), 2, p.stdout)
        for row, ori, axes, yaw_nees, tilt_nees in ((rows[0], 4.0, (4.0, 0.0, 0.0), 0.0, 4.0),
                                                    (rows[1], 1.0, (0.0, 0.0, 1.0), 1.0, 0.0)):
            self.assertAlmostEqual(float(row[5]), ori, places=2)
            self.assertEqual(tuple(float(x) for x in row[9].split("/")), axes)
            self.assertEqual(tuple(float(x) for x in row[10].split("/")), (0.573, 1.146, 1.719))  # deg
            self.assertEqual(float(row[11]), 1.0)  # the largest axis is the up axis
            self.assertAlmostEqual(float(row[12]), yaw_nees, places=2)
            self.assertAlmostEqual(float(row[13]), tilt_nees, places=2)
        p = run(["/usr/bin/python3", script, tilt, "--span", "1", "0"])
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("--span 1.0 0.0", p.stderr)
        os.remove(os.path.join(yaw, "run", "covariance.txt"))
        p = run(["/usr/bin/python3", script, yaw])
        self.assertNotEqual(p.returncode, 0)
        self.assertIn(os.path.join(yaw, "run", "covariance.txt") + ": missing", p.stderr)

    def test_a_revival_onto_another_point_is_counted_as_a_false_match(self):
        d = os.path.join(self.tmp, "trk")
        os.makedirs(d)
        # Features 1 and 2 are revived at t = 1000 ns; feature 3 lives once. After its revival,
        # feature 1 follows another point (4 px off the truth), feature 2 the same one.
        self.write_csv(os.path.join(d, "track_lifecycle.csv"), ["feature_id", "first_t_ns"],
                       [(1, 0), (1, 1000), (2, 0), (2, 1000), (3, 0)])
        rows = []
        for t in range(0, 2000, 100):
            rows.append((1, t, 10.0 + (4.0 if t >= 1000 else 0.2), 20.0, 10.0, 20.0))
            rows.append((2, t, 30.3, 40.0, 30.0, 40.0))
            rows.append((3, t, 50.0, 60.0, 50.0, 60.0))
        self.write_csv(os.path.join(d, "track_errors.csv"), ["feature_id", "t_ns", "u", "v", "u_gt", "v_gt"], rows)
        p = run(["/usr/bin/python3", os.path.join(SRC, "reports", "report", "track_reid.py"), "--case", "sim", d])
        self.assertEqual(p.returncode, 0, p.stderr)
        # 1 run, 2 revivals, 2 revived tracks, both with truth before and after, 1 false
        self.assertIn("| sim | 1 | 2.0 | 2.0 | 2 | 1 (50.0 %) |", p.stdout)

    def test_track_outages_counts_the_bins_without_tracks_and_how_the_tracks_ended(self):
        d = os.path.join(self.tmp, "trk")
        os.makedirs(d)
        # 1 s in 0.1 s bins: tracks 1 and 2 released over 0-0.5 s, none after; track 3 born at
        # 0.6 s ends by smoothness 22 ms later, unreleased; track 4 is born before the window.
        with open(os.path.join(d, "tracks.txt"), "w") as f:
            f.write("# gpeio tracks v1\n")
            for k in range(50):
                t = 10_000_000 * k
                f.write(f"{t} 1 10.0 20.0\n{t} 2 30.0 40.0\n")
        self.write_csv(os.path.join(d, "track_lifecycle.csv"),
                       ["feature_id", "first_t_ns", "last_t_ns", "released", "end"],
                       [(1, 0, 490_000_000, 1, "left_image"), (2, 0, 490_000_000, 1, "left_image"),
                        (3, 600_000_000, 622_000_000, 0, "smoothness"), (4, -5, 0, 0, "epipolar")])
        p = run(["/usr/bin/python3", os.path.join(SRC, "reports", "report", "track_outages.py"),
                 "--case", "sim", d, "--window", "0", "1", "--min-tracks", "2"])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("| sim | 10 | 0 | 1 | 5 | 5 | - |", p.stdout)  # bins, min, median, < 2, empty
        # born 3 in the window, 2 released, median life 490 ms; 2 left the image, 1 smoothness
        self.assertIn("| sim | 3 | 2 | 490 | 2 | 0 | 0 | 0 | 1 | 0 |", p.stdout)
        p = run(["/usr/bin/python3", os.path.join(SRC, "reports", "report", "track_outages.py"),
                 "--case", "sim", os.path.join(self.tmp, "absent")])
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("tracks.txt: missing", p.stderr)

    def test_track_reid_names_a_missing_input(self):
        p = run(["/usr/bin/python3", os.path.join(SRC, "reports", "report", "track_reid.py"),
                 "--case", "sim", os.path.join(self.tmp, "absent")])
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("track_lifecycle.csv: missing", p.stderr)

    def test_track_trail_splits_the_error_along_and_across_the_motion(self):
        d = os.path.join(self.tmp, "trk")
        os.makedirs(d)
        # Feature 1 moves at 100 px/s along +u, 0.1 px behind the truth and 0.05 px to +v;
        # feature 2 at 30 px/s along +v, 0.2 px ahead; feature 3 is 5 px off (left out).
        rows = []
        for k in range(10):
            t = k * 10_000_000
            rows.append((1, t, k * 0.01, 10 + k - 0.1, 20.05, 10 + k, 20.0))
            rows.append((2, t, k * 0.01, 40.0, 50 + 0.3 * k + 0.2, 40.0, 50 + 0.3 * k))
            rows.append((3, t, k * 0.01, 65.0 + k, 60.0, 60.0 + k, 60.0))
        self.write_csv(os.path.join(d, "track_errors.csv"),
                       ["feature_id", "t_ns", "age_s", "u", "v", "u_gt", "v_gt"], rows)
        p = run(["/usr/bin/python3", os.path.join(SRC, "reports", "report", "track_trail.py"), "--case", "sim", d])
        self.assertEqual(p.returncode, 0, p.stderr)
        # 6 inner observations per track; along (-0.1 * 6 + 0.2 * 6) / 12, cross 0.05 * 6 / 12
        self.assertIn("| sim | 12 | +0.050 | +0.025 |", p.stdout)
        self.assertIn("| scene | [20, 50) px/s | [100, 200) px/s |\n|---|---|---|\n| sim | +0.200 (6) | -0.100 (6) |",
                      p.stdout)

    def test_track_trail_names_a_missing_input_and_a_bad_value(self):
        p = run(["/usr/bin/python3", os.path.join(SRC, "reports", "report", "track_trail.py"),
                 "--case", "sim", os.path.join(self.tmp, "absent")])
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("track_errors.csv: missing", p.stderr)
        d = os.path.join(self.tmp, "bad")
        os.makedirs(d)
        self.write_csv(os.path.join(d, "track_errors.csv"),
                       ["feature_id", "t_ns", "age_s", "u", "v", "u_gt", "v_gt"], [(1, 0, 0, "nan", 1, 1, 1)])
        p = run(["/usr/bin/python3", os.path.join(SRC, "reports", "report", "track_trail.py"), "--case", "sim", d])
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("track_errors.csv:2: non-finite value", p.stderr)

    def test_track_first_obs_gives_each_early_observations_along_error_by_birth_speed(self):
        data, trk = os.path.join(self.tmp, "sim"), os.path.join(self.tmp, "trk")
        os.makedirs(data)
        os.makedirs(trk)
        with open(os.path.join(data, "images.txt"), "w") as f:
            f.write("# t image\n0.0 images/0.png\n1.0 images/1.png\n")
        # Feature 1, born at 5 px/s along +u, first observation 0.3 px ahead of the refined point,
        # which is 0.2 px ahead of eval-tracks' grid point; observations 2-5 0.1 px ahead, 6-7 on
        # it. Feature 2, first observed at 2 s at 50 px/s, on its point.
        first = [(1, 0, 0.01, 6, 10.3, 20.0, 10.0, 20.0, 5.0, 0.0, 2.0, 0.1),
                 (2, 2_000_000_000, 0.01, 6, 50.0, 20.0, 50.0, 20.0, 50.0, 0.0, 2.0, 0.1)]
        self.write_csv(os.path.join(trk, "track_first_errors.csv"),
                       ["feature_id", "t_ns", "next_dt_s", "later_obs", "u", "v", "u_gt", "v_gt", "vu_gt",
                        "vv_gt", "depth_m", "later_mean_err_px"], first)
        rows = []
        for k in range(1, 7):
            t = 0.01 * k
            rows.append((1, int(t * 1e9), t, 10.0 + 5 * t + (0.1 if k < 5 else 0.0), 20.0, 9.8 + 5 * t, 20.0))
            rows.append((2, 2_000_000_000 + int(t * 1e9), t, 50.0 + 50 * t, 20.0, 50.0 + 50 * t, 20.0))
        self.write_csv(os.path.join(trk, "track_errors.csv"),
                       ["feature_id", "t_ns", "age_s", "u", "v", "u_gt", "v_gt"], rows)
        script = os.path.join(SRC, "reports", "report", "track_first_obs.py")
        p = run(["/usr/bin/python3", script, "--case", "sim", data, trk, "--by-speed", "5"])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("| sim | 3-10 | 1 | +0.300 (0) | +0.100 (10) | +0.100 (20) | +0.100 (30) | "
                      "+0.100 (40) | +0.000 (55) |", p.stdout)
        self.assertIn("| sim | 30-100 | 1 | +0.000 (0) |", p.stdout)
        p = run(["/usr/bin/python3", script, "--case", "sim", data, trk, "--by-speed", "5", "--first-before", "1"])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("| sim | 3-10 | 1 |", p.stdout)
        self.assertNotIn("| sim | 30-100 |", p.stdout)
        p = run(["/usr/bin/python3", script, "--case", "sim", data, trk, "--by-speed", "-1"])
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("--by-speed must be >= 0, got -1", p.stderr)

    def test_track_lead_measures_a_correction_along_the_motion(self):
        base, corr = os.path.join(self.tmp, "base"), os.path.join(self.tmp, "corr")
        # One feature at 100 px/s along +u, 0.3 px behind the truth; the correction moves it
        # 0.2 px forward, to 0.1 px behind.
        for d, off in ((base, -0.3), (corr, -0.1)):
            os.makedirs(d)
            rows = [(1, k * 10_000_000, k * 0.01, 10 + k + off, 20.0, 10 + k, 20.0) for k in range(10)]
            self.write_csv(os.path.join(d, "track_errors.csv"),
                           ["feature_id", "t_ns", "age_s", "u", "v", "u_gt", "v_gt"], rows)
        p = run(["/usr/bin/python3", os.path.join(SRC, "reports", "report", "track_lead.py"),
                 "--case", "sim", base, corr, "100", "80"])
        self.assertEqual(p.returncode, 0, p.stderr)
        # 6 inner observations; |s| 0.2 px along the motion; RMS 0.3 -> 0.1 px
        self.assertIn("| sim | 6 | 0.200 | 0.200 | 0.200 | 0.200 | 0.0 | 0.0 | 0.000 | 0.300 | 0.100 |", p.stdout)

    def test_track_lead_names_a_missing_input_and_a_bad_image_size(self):
        p = run(["/usr/bin/python3", os.path.join(SRC, "reports", "report", "track_lead.py"),
                 "--case", "sim", os.path.join(self.tmp, "absent"), self.tmp, "100", "80"])
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("track_errors.csv: missing", p.stderr)
        p = run(["/usr/bin/python3", os.path.join(SRC, "reports", "report", "track_lead.py"),
                 "--case", "sim", self.tmp, self.tmp, "100", "x"])
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("image size 100 x x", p.stderr)

    def obs_weighting(self, table_rows, *args):
        path = os.path.join(self.tmp, "process.md")
        with open(path, "w") as f:
            f.write("# report\n\n| scene | 2 ms | 20 ms | 200 ms | 1000 ms | kept / independent |\n"
                    "|---|---:|---:|---:|---:|---:|\n" + "".join(r + "\n" for r in table_rows))
        return run(["/usr/bin/python3", os.path.join(SRC, "reports", "report", "obs_weighting.py"),
                    path, *args])

    def test_obs_weighting_finds_the_independent_weighting_consistent_on_independent_errors(self):
        p = self.obs_weighting(["| sim | 0.00 | 0.00 | 0.00 | 0.00 | 1.0 |"],
                               "--rowsum", "0,0.2", "--rowsum", "0.6,0.2")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("| row sum, c 0, T 0.2 s | 1.00 | 1.00 | 1.00 | 1.00 | 1.00 | 0.00 | 0.00 |", p.stdout)
        # Correlation assumed where there is none: the middle observation k of a track of m gets
        # the variance kappa = 1 + 0.6 (sum_{j < k} exp(-(k - j) / 12) + 1 / (exp(1 / 12) - 1))
        # (one every 1/60 s, T 0.2 s), so its ratio is 1 / kappa; the geometric mean over the
        # four durations.
        logs = []
        for m in (15, 30, 60, 120):
            k = m // 2
            kappa = 1 + 0.6 * (sum(math.exp(-(k - j) / 12) for j in range(k)) + 1 / math.expm1(1 / 12))
            logs.append(-math.log(kappa))
        row = next(l for l in p.stdout.splitlines() if l.startswith("| row sum, c 0.6"))
        self.assertAlmostEqual(float(row.split("|")[5]), math.exp(sum(logs) / 4), delta=0.006)

    def test_obs_weighting_finds_the_track_offset_consistent_on_a_constant_plus_white_error(self):
        # Half of the variance a per-track constant, half white: the offset weighting with that
        # share is exact in every direction, and with no offset it is the row sum.
        p = self.obs_weighting(["| sim | 0.50 | 0.50 | 0.50 | 0.50 | 1.0 |"],
                               "--offset", "0.5,0,0.2", "--offset", "0,0.6,0.2", "--rowsum", "0.6,0.2")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("| track offset 0.5 + row sum, c 0, T 0.2 s | 1.00 | 1.00 | 1.00 | 1.00 | 1.00 | 0.00 | 0.00 |",
                      p.stdout)
        rows = {l.split("|")[1].strip(): l.split("|")[2:] for l in p.stdout.splitlines() if l.startswith("| ")}
        self.assertEqual(rows["track offset 0 + row sum, c 0.6, T 0.2 s"], rows["row sum, c 0.6, T 0.2 s"])
        bad = self.obs_weighting(["| sim | 0.50 | 0.50 | 0.50 | 0.50 | 1.0 |"], "--offset", "0.6,0.6,1")
        self.assertNotEqual(bad.returncode, 0)
        self.assertIn("--offset 0.6,0.6,1: B and C must be non-negative with B + C below 1", bad.stderr)

    def test_obs_weighting_names_a_report_without_its_table(self):
        path = os.path.join(self.tmp, "empty.md")
        with open(path, "w") as f:
            f.write("# nothing here\n")
        p = run(["/usr/bin/python3", os.path.join(SRC, "reports", "report", "obs_weighting.py"), path])
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("empty.md: no autocorrelation table", p.stderr)
        p = self.obs_weighting(["| sim | 0.5 | x | 0.1 | 0.0 | 1.0 |"])
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("process.md:5: not a row of 4 correlations", p.stderr)

    def gross_reach(self, errors_rows, log_rows, *args):
        run_dir = os.path.join(self.tmp, "run")
        os.makedirs(run_dir, exist_ok=True)
        with open(os.path.join(run_dir, "observations.csv"), "w") as f:
            f.write("event,feature_id,t_ns,landmark,chi2\n" + "".join(r + "\n" for r in log_rows))
        errors = os.path.join(self.tmp, "track_errors.csv")
        with open(errors, "w") as f:
            f.write("feature_id,t_ns,age_s,u,v,u_gt,v_gt,depth_m\n" + "".join(r + "\n" for r in errors_rows))
        return run(["/usr/bin/python3", os.path.join(SRC, "reports", "report", "gross_reach.py"),
                    *args, f"{run_dir}:{errors}"])

    def test_gross_reach_sorts_the_used_observations_by_error_and_names_the_lagging_track(self):
        # Track 1 clean (0.5 px); track 2 lags: the truth moves 10 px in u, the tracked point 6 px,
        # so its error grows to -4 px, against the motion. Its last observation is gated and the
        # track dropped.
        errors = ["1,1000,0,10.5,20,10,20,1", "1,2000,1e-06,20.5,20,20,20,1",
                  "2,1000,0,50,60,50,60,1", "2,2000,1e-06,53.5,60,55,60,1", "2,3000,2e-06,56,60,60,60,1"]
        log = ["used,1,1000,0,0", "used,1,2000,0,0", "used,2,1000,1,0", "used,2,2000,1,0",
               "used,2,3000,1,0", "gated,2,3000,1,16", "track_dropped,2,3000,1,0"]
        p = self.gross_reach(errors, log, "--top", "1")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("| run | 5 | 3 / 1 / 0 / 0 | 0 / 0 / 0 / 1 | 1 (1 drops) |", p.stdout)
        self.assertIn("| run | 2 | 0 | 1 | 1 | 1 | (50, 60) | 10.0 | 6.0 | 4.0 | -1.00 |", p.stdout)

    def test_gross_reach_names_a_missing_error_file_and_an_observation_it_lacks(self):
        p = run(["/usr/bin/python3", os.path.join(SRC, "reports", "report", "gross_reach.py"),
                 f"{self.tmp}:{os.path.join(self.tmp, 'none.csv')}"])
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("observations.csv: missing (gpeio run --observation-log)", p.stderr)
        os.makedirs(os.path.join(self.tmp, "run"))
        p = self.gross_reach(["1,1000,0,10,20,10,20,1"], ["used,1,1000,0,0", "used,1,5000,0,0"])
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("1 observations not in", p.stderr)
        p = self.gross_reach(["1,1000,0,10,20,10,20,1"], ["seen,1,1000,0,0"])
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("observations.csv:2: unknown event 'seen'", p.stderr)
        open(os.path.join(self.tmp, "run", "observations.csv"), "w").write("event,feature_id,t_ns,landmark\n")
        p = run(["/usr/bin/python3", os.path.join(SRC, "reports", "report", "gross_reach.py"),
                 f"{os.path.join(self.tmp, 'run')}:{os.path.join(self.tmp, 'none.csv')}"])
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("none.csv: missing (gpeio eval-tracks --details)", p.stderr)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit("usage: test_reports.py BUILD_DIR TestCase.test_name")
    BUILD = os.path.abspath(sys.argv[1])
    sys.exit(0 if unittest.main(argv=[sys.argv[0], sys.argv[2]], exit=False).result.wasSuccessful() else 1)
