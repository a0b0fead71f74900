#!/usr/bin/python3
"""gpeio table1: the Table-I runner on simulated sequences named as Table-I sequences.

Run by ctest (tests/harness/CMakeLists.txt) as
  /usr/bin/python3 test_table1.py GPEIO_EXE TestCase.test_name
The data folder holds a ROS1 bag (`gpeio simulate --format bag`, saved as shapes_6dof.bag) and an
ECD text folder (saved as poster_6dof/), both of the shapes scene (6.5 s: the alignment takes the
first 5 s), rendered on the CPU; every run is the real `gpeio run` from events.
"""
import csv
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(os.path.dirname(HERE))
SCENE = os.path.join(SRC, "scenes", "shapes.yaml")
GPEIO = None
OTHERS = ["dynamic_translation", "dynamic_6dof", "poster_translation", "boxes_6dof",
          "indoor_flying1", "indoor_flying2"]


def read(path):
    with open(path) as f:
        return f.read()


class Base(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="gpeio_table1_")
        self.data = os.path.join(self.tmp, "data")
        os.mkdir(self.data)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def simulate(self, out, duration, seed, bag=False):
        cmd = [GPEIO, "simulate", "--scene", SCENE, "--duration", str(duration), "--seed", str(seed),
               "--set", "renderer.backend=cpu_planar", "--out", out]
        if bag:
            cmd += ["--format", "bag"]
        p = subprocess.run(cmd, capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)

    def table1(self, out, *extra):
        return subprocess.run([GPEIO, "table1", "--data", self.data, "--out", out, *extra],
                              capture_output=True, text=True)


class Runs(Base):
    def test_simulated_sequences_give_rows_and_the_others_are_not_found(self):
        self.simulate(os.path.join(self.data, "shapes_6dof.bag"), 6.5, 1, bag=True)
        self.simulate(os.path.join(self.data, "poster_6dof"), 6.5, 2)
        out = os.path.join(self.tmp, "out")
        p = self.table1(out, "--jobs", "2")
        self.assertEqual(p.returncode, 0, p.stderr)
        for name in OTHERS:  # one line each, naming what it looked for
            self.assertIn("gpeio table1: " + name + ": not found; looked for", p.stderr)
        self.assertIn("indoor_flying1_data.hdf5, indoor_flying1_gt.hdf5, indoor_flying1_data.bag", p.stderr)
        self.assertIn("dynamic_6dof.bag, dynamic_6dof/events.txt", p.stderr)
        self.assertIn("[4/4]", p.stderr)  # progress: run i/N, twin

        with open(os.path.join(out, "table1.csv")) as f:
            rows = {r["sequence"]: r for r in csv.DictReader(f)}
        self.assertEqual(len(rows), 8)
        for name in ("shapes_6dof", "poster_6dof"):
            for twin in ("ct-imu", "gp-imu"):
                r = rows[name]
                self.assertIn(r[twin + "_status"], ("ok", "diverged"), r)
                rms, pct = float(r[twin + "_rms_m"]), float(r[twin + "_mpe_pct"])
                self.assertTrue(math.isfinite(rms) and rms > 0, r)
                self.assertTrue(math.isfinite(pct) and pct > 0, r)
                self.assertTrue(os.path.exists(os.path.join(out, name, twin, "trajectory.txt")))
                self.assertTrue(os.path.exists(os.path.join(out, name, twin, "eval.json")))
        for name in OTHERS:
            self.assertEqual(rows[name]["status"], "not found")
            self.assertIn(name, rows[name]["looked_for"])
        # The folder carries its calibration (camera.yaml with T_cam_imu, imu.yaml) and the
        # simulator's body-frame ground truth; the bag carries no T_b_c: the shipped ECD files.
        self.assertIn("camera and T_b_c of the recording", rows["poster_6dof"]["calibration"])
        self.assertIn("groundtruth_full.txt (body)", rows["poster_6dof"]["ground_truth"])
        self.assertIn("ecd_davis240c.yaml", rows["shapes_6dof"]["calibration"])
        self.assertIn("ecd_davis240c_imu.yaml", rows["shapes_6dof"]["calibration"])
        self.assertIn("shapes_6dof.bag (camera)", rows["shapes_6dof"]["ground_truth"])
        # Published figures beside ours, each column from its source (a % never in an m column).
        self.assertEqual(rows["poster_6dof"]["published GP-IMU E+I rms_m [paper]"], "0.084")
        self.assertEqual(rows["poster_6dof"]["published Ultimate SLAM E+I mpe_pct [deio_ecd]"], "0.30")

        md = read(os.path.join(out, "table1.md"))
        self.assertIn("| dynamic_6dof | not found | not found | 0.076 | 0.056 |", md)
        self.assertIn("[1] Li et al.", md)
        m = json.loads(read(os.path.join(out, "manifest.json")))
        self.assertEqual(m["state"], "complete")
        self.assertTrue(m["source_version"])
        self.assertIn("--data", m["command_line"])
        seq = {s["name"]: s for s in m["sequences"]}
        self.assertIn("--calib", seq["shapes_6dof"]["run_commands"]["gp-imu"])
        self.assertNotIn("--calib", seq["poster_6dof"]["run_commands"]["gp-imu"])

        # An existing table is kept unless --force.
        before = read(os.path.join(out, "table1.md"))
        p = self.table1(out)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("table1.md' exists; pass --force", p.stderr)
        self.assertEqual(read(os.path.join(out, "table1.md")), before)

    def test_sigint_stops_the_runs_and_writes_no_table(self):
        self.simulate(os.path.join(self.data, "poster_6dof"), 3, 3)
        out = os.path.join(self.tmp, "out")
        proc = subprocess.Popen([GPEIO, "table1", "--data", self.data, "--out", out, "--twins", "gp-imu"],
                                stderr=subprocess.PIPE, text=True)
        line = ""
        while "running" not in line:
            line = proc.stderr.readline()
            self.assertTrue(line, "the runner ended before starting a run")
        time.sleep(0.5)
        t0 = time.monotonic()
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=30)
        self.assertEqual(proc.returncode, 130, err)
        self.assertLess(time.monotonic() - t0, 5.0, "SIGINT must stop the running run promptly")
        self.assertIn("interrupted; no table written", err)
        self.assertFalse(os.path.exists(os.path.join(out, "table1.md")))
        self.assertEqual(json.loads(read(os.path.join(out, "manifest.json")))["state"], "interrupted")


class Refusals(Base):
    def test_a_missing_data_folder_is_a_clear_error(self):
        shutil.rmtree(self.data)
        p = self.table1(os.path.join(self.tmp, "out"))
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("--data '" + self.data + "': no such folder", p.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "out")))

    def test_no_sequence_found_names_the_files_and_writes_nothing(self):
        open(os.path.join(self.data, "boxes_6dof.zip"), "w").close()
        p = self.table1(os.path.join(self.tmp, "out"))
        self.assertEqual(p.returncode, 4, p.stderr)
        self.assertIn("boxes_6dof.zip: a zip is not read; unzip it into", p.stderr)
        self.assertIn("no Table-I sequence found", p.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "out")))

    def test_a_foreign_output_folder_is_refused(self):
        out = os.path.join(self.tmp, "out")
        os.mkdir(out)
        open(os.path.join(out, "notes.txt"), "w").close()
        p = self.table1(out)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("is not a table1 folder", p.stderr)

    def test_bad_published_figures_name_the_line(self):
        bad = os.path.join(self.tmp, "published.csv")
        with open(bad, "w") as f:
            f.write("sequence,method,modality,metric,value,source\n"
                    "poster_6dof,CT-IMU,E+I,rms_pct,0.1,paper\n")
        p = self.table1(os.path.join(self.tmp, "out"), "--published", bad)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn(bad + ":2: metric 'rms_pct' is not one of", p.stderr)

    def test_an_unknown_sequence_or_twin_is_refused_by_name(self):
        p = self.table1(os.path.join(self.tmp, "out"), "--sequences", "poster_6dof,poster_9dof")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("'poster_9dof' is not a Table-I sequence", p.stderr)
        p = self.table1(os.path.join(self.tmp, "out"), "--twins", "ct-imu,vins")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("--twins: 'vins' is not ct-imu or gp-imu", p.stderr)


if __name__ == "__main__":
    GPEIO = os.path.abspath(sys.argv.pop(1))
    unittest.main(verbosity=2)
