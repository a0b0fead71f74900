#!/usr/bin/python3
"""`gpeio run` takes the observation model of its track source (estimator/backend/README.md,
"Observation model"): the event tracker's when it runs from events, what a track file declares
in its `# error model` line (the simulator's ideal tracks, `gpeio track`'s files), and --set
over both. Checked in run.json's effective configuration.

Run by ctest (tests/tools/CMakeLists.txt) as
  /usr/bin/python3 test_observation_model.py GPEIO_EXE
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(os.path.dirname(HERE))
GPEIO = None
TRACKER = {"pixel_sigma": 0.24, "obs_corr_share": 0.6, "obs_corr_time_s": 0.2}


def run(*args):
    p = subprocess.run([GPEIO, *args], capture_output=True, text=True)
    if p.returncode not in (0, 3):  # 3: no pose in a short run, still a complete run.json
        raise AssertionError(f"gpeio {' '.join(args)} -> {p.returncode}\n{p.stderr[-2000:]}")
    return p


def model(out):
    with open(os.path.join(out, "run.json")) as f:
        b = json.load(f)["config"]["backend"]
    return {k: b[k] for k in TRACKER}


class ObservationModel(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="gpeio_obs_model_")
        cls.data = os.path.join(cls.tmp, "shapes")
        run("simulate", "--scene", f"{SRC}/scenes/shapes.yaml", "--duration", "1.5", "--seed", "3",
            "--out", cls.data)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def out(self, name):
        return os.path.join(self.tmp, name)

    def test_ideal_tracks_declare_their_independent_noise_and_the_run_takes_it(self):
        with open(os.path.join(self.data, "tracks_ideal.txt")) as f:
            head = [next(f) for _ in range(3)]
        self.assertIn("# error model: sigma_px 0.5 corr_share 0 corr_time_s 0.2\n", head)
        run("run", "--dataset", self.data, "--tracks", os.path.join(self.data, "tracks_ideal.txt"),
            "--quiet", "--out", self.out("ideal"))
        self.assertEqual(model(self.out("ideal")),
                         {"pixel_sigma": 0.5, "obs_corr_share": 0.0, "obs_corr_time_s": 0.2})

    def test_a_declared_model_is_taken_and_set_overrides_it(self):
        src = os.path.join(self.data, "tracks_ideal.txt")
        dst = self.out("declared.txt")
        with open(src) as f, open(dst, "w") as g:
            for line in f:
                g.write("# error model: sigma_px 0.3 corr_share 0.4 corr_time_s 0.1\n"
                        if line.startswith("# error model:") else line)
        run("run", "--dataset", self.data, "--tracks", dst, "--quiet", "--out", self.out("declared"))
        self.assertEqual(model(self.out("declared")),
                         {"pixel_sigma": 0.3, "obs_corr_share": 0.4, "obs_corr_time_s": 0.1})
        run("run", "--dataset", self.data, "--tracks", dst, "--quiet", "--set", "assumed_pixel_sigma=0.45",
            "--out", self.out("overridden"))
        self.assertEqual(model(self.out("overridden")),
                         {"pixel_sigma": 0.45, "obs_corr_share": 0.4, "obs_corr_time_s": 0.1})

    def test_from_events_the_run_and_the_track_file_carry_the_trackers_model(self):
        run("run", "--dataset", self.data, "--quiet", "--out", self.out("events"))
        self.assertEqual(model(self.out("events")), TRACKER)
        run("track", "--dataset", self.data, "--out", self.out("trk"))
        with open(os.path.join(self.out("trk"), "tracks.txt")) as f:
            head = [next(f) for _ in range(3)]
        self.assertIn("# error model: sigma_px 0.24 corr_share 0.6 corr_time_s 0.2\n", head)
        run("run", "--dataset", self.data, "--tracks", os.path.join(self.out("trk"), "tracks.txt"),
            "--quiet", "--out", self.out("from_file"))
        self.assertEqual(model(self.out("from_file")), TRACKER)


if __name__ == "__main__":
    GPEIO = os.path.abspath(sys.argv.pop(1))
    unittest.main()
