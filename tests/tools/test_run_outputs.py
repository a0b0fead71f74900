#!/usr/bin/python3
"""`gpeio run` outputs are complete or clearly not: interrupts, --force, a full disk, provenance.

Run by ctest (tests/tools/CMakeLists.txt) as
  /usr/bin/python3 test_run_outputs.py GPEIO_EXE TestCase.test_name
Datasets are simulated from scenes/shapes.yaml into a temporary folder (`--no-render` with the
ideal tracks for the back-end), and 6 s of scenes/poster.yaml rendered for the event front-end
(skipped without the shared data its trajectory comes from). A full disk is
produced with the test-only GPEIO_TEST_FULL_DISK hook (gpeio/core/io/output_file.h).
"""
import filecmp
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(os.path.dirname(HERE))
GPEIO = None
OUTPUTS = ("trajectory.txt", "covariance.txt", "states.txt", "timing.csv", "failures.txt", "run.json")


def simulate(out, duration, render=False, seed=1, scene="shapes", env=None, sets=()):
    cmd = [GPEIO, "simulate", "--scene", f"{SRC}/scenes/{scene}.yaml", "--duration", str(duration),
           "--seed", str(seed), "--out", out]
    for s in sets:
        cmd += ["--set", s]
    if not render:
        cmd.append("--no-render")
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if p.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} -> {p.returncode}\n{p.stderr[-2000:]}")
    return out


def same_folder(a, b):
    """Same file names and bytes (run.json included: nothing may touch a complete OUT)."""
    if sorted(os.listdir(a)) != sorted(os.listdir(b)):
        return False
    return all(filecmp.cmp(os.path.join(a, f), os.path.join(b, f), shallow=False) for f in os.listdir(a))


class Base(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="gpeio_run_outputs_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def path(self, name):
        return os.path.join(self.tmp, name)

    def ideal(self, duration=8):
        d = self.path(f"ideal{duration}")
        if not os.path.exists(d):
            simulate(d, duration)
        return d

    def run_args(self, dataset, out, *extra, tracks=True):
        cmd = [GPEIO, "run", "--dataset", dataset, "--out", out, *extra]
        if tracks:
            cmd += ["--tracks", os.path.join(dataset, "tracks_ideal.txt")]
        return cmd

    def run_ok(self, cmd, env=None):
        p = subprocess.run(cmd, capture_output=True, text=True, env=env)
        self.assertEqual(p.returncode, 0, f"{' '.join(cmd)}\n{p.stderr[-2000:]}")
        return p

    def interrupt_mid_run(self, cmd, sig=signal.SIGINT):
        """Starts cmd, sends sig once its first progress line is out (>= 1 s into the data loop),
        returns (exit code, stderr, seconds from the signal to the exit)."""
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        seen = b""
        while b"[run " not in seen:
            c = p.stderr.read(1)
            if not c:
                break
            seen += c
        self.assertIn(b"[run ", seen, "the run ended before its first progress line")
        t_sig = time.monotonic()
        p.send_signal(sig)
        _, err = p.communicate(timeout=60)
        return p.returncode, (seen + err).decode(), time.monotonic() - t_sig


class Interrupt(Base):
    def test_sigint_with_force_keeps_the_complete_out_and_marks_the_partial(self):
        ds = self.ideal()
        out = self.path("out")
        self.run_ok(self.run_args(ds, out, "--max-duration", "2", "--quiet"))
        ref = self.path("ref")
        shutil.copytree(out, ref)
        rc, err, stop_s = self.interrupt_mid_run(self.run_args(ds, out, "--force"))
        self.assertEqual(rc, 130, err)
        self.assertLess(stop_s, 2.0, "the signal must be honoured within a second or so")
        self.assertTrue(same_folder(out, ref), "an interrupted --force run replaced the complete OUT")
        part = out + ".partial"
        self.assertTrue(os.path.isdir(part), err)
        rj = json.load(open(os.path.join(part, "run.json")))
        self.assertTrue(rj["interrupted"])
        self.assertIn(part, err)
        self.assertIn("interrupted by SIGINT at", err)
        # a complete --force run does replace it (and clears the stale partial)
        self.run_ok(self.run_args(ds, out, "--force", "--max-duration", "3", "--quiet"))
        self.assertFalse(json.load(open(os.path.join(out, "run.json")))["interrupted"])
        self.assertFalse(os.path.exists(part))
        self.assertFalse(same_folder(out, ref))

    def test_sigterm_without_force_creates_no_out(self):
        ds = self.ideal()
        out = self.path("fresh")
        rc, err, stop_s = self.interrupt_mid_run(self.run_args(ds, out), signal.SIGTERM)
        self.assertEqual(rc, 130, err)
        self.assertLess(stop_s, 2.0)
        self.assertFalse(os.path.exists(out), "an interrupted run must not create a complete-looking OUT")
        part = out + ".partial"
        self.assertTrue(json.load(open(os.path.join(part, "run.json")))["interrupted"])
        poses = [l for l in open(os.path.join(part, "trajectory.txt")) if not l.startswith("#")]
        self.assertGreater(len(poses), 0, "the partial output keeps what was estimated")
        self.assertIn("interrupted by SIGTERM", err)

    def test_frontend_run_stops_on_sigint(self):
        # The poster scene (about 9 M events in 10 s): the run from events must last past its
        # first progress line (1 s of wall time) even on an idle machine, where 5 s of the
        # shapes scene were done within that second.
        shared = os.environ.get("GPEIO_SHARED_DATA", os.path.join(SRC, "..", "shared", "data"))
        if not os.path.isdir(shared):
            self.skipTest(f"the poster scene replays a trajectory from {shared}, which is absent")
        ds = simulate(self.path("rendered"), 6, render=True, scene="poster",
                      env=dict(os.environ, GPEIO_SHARED_DATA=shared))
        out = self.path("fe")
        rc, err, stop_s = self.interrupt_mid_run(self.run_args(ds, out, tracks=False))
        self.assertEqual(rc, 130, err)
        self.assertLess(stop_s, 2.0, "the front-end and reader threads must stop too")
        self.assertFalse(os.path.exists(out))
        rj = json.load(open(os.path.join(out + ".partial", "run.json")))
        self.assertTrue(rj["interrupted"])
        self.assertEqual(rj["config"]["frontend"]["tracker"]["contrast_hint"], 0.3)  # the default


class FullDisk(Base):
    def test_each_output_on_a_full_disk_is_an_error_naming_it(self):
        ds = self.ideal(3)
        out = self.path("out")
        self.run_ok(self.run_args(ds, out, "--max-duration", "1.5", "--quiet"))
        ref = self.path("ref")
        shutil.copytree(out, ref)
        for name in OUTPUTS:
            env = dict(os.environ, GPEIO_TEST_FULL_DISK=name)
            for force in (False, True):
                o = out if force else self.path("new_" + name)
                cmd = self.run_args(ds, o, "--max-duration", "1.5", "--quiet", *(["--force"] if force else []))
                p = subprocess.run(cmd, capture_output=True, text=True, env=env)
                self.assertEqual(p.returncode, 74, f"{name}: {p.stderr}")
                self.assertIn(os.path.join(o + ".partial", name) + ": write failed: No space left on device",
                              p.stderr)
                if force:
                    self.assertTrue(same_folder(out, ref), f"{name}: a failed run replaced OUT")
                else:
                    self.assertFalse(os.path.exists(o), f"{name}: a failed run created OUT")

    def test_eval_json_on_a_full_disk_leaves_no_file(self):
        ds = self.ideal(3)
        out = self.path("out")
        self.run_ok(self.run_args(ds, out, "--quiet"))
        js = self.path("eval.json")
        cmd = [GPEIO, "eval", "--gt", os.path.join(ds, "groundtruth.txt"), "--est",
               os.path.join(out, "trajectory.txt"), "--json", js]
        p = subprocess.run(cmd, capture_output=True, text=True,
                           env=dict(os.environ, GPEIO_TEST_FULL_DISK="eval.json"))
        self.assertEqual(p.returncode, 74, p.stderr)
        self.assertIn(js + ": write failed: No space left on device", p.stderr)
        self.assertFalse(os.path.exists(js), "a truncated --json file was left")
        self.run_ok(cmd)
        self.assertIn("windowed", json.load(open(js)))


def expected_version():
    """`git describe --always` of the source (the binary adds -dirty for a modified tree)."""
    try:
        p = subprocess.run(["git", "-C", SRC, "describe", "--always"], capture_output=True, text=True)
    except OSError:
        return None
    return p.stdout.strip() if p.returncode == 0 else None


class Provenance(Base):
    def test_run_json_records_source_version_and_effective_config(self):
        ds = self.ideal(3)
        out = self.path("out")
        self.run_ok(self.run_args(ds, out, "--quiet", "--max-duration", "2", "--set", "window_knots=30"))
        rj = json.load(open(os.path.join(out, "run.json")))
        want = expected_version()
        if want is None:
            self.assertEqual(rj["source_version"], "unknown")
        else:
            self.assertRegex(rj["source_version"], "^" + want + "(-dirty)?$")
        b = rj["config"]["backend"]
        self.assertEqual(b["window_knots"], 30)    # the override
        self.assertEqual(b["max_landmarks"], 80)   # a default, not overridden
        self.assertEqual(b["method"], "gp-imu")
        imu = open(os.path.join(ds, "imu.yaml")).read()
        m = re.search(r"gyroscope_noise_density:\s*([-+0-9.eE]+)", imu)
        self.assertAlmostEqual(b["inertial"]["preintegration"]["noise"]["gyro_noise_density"],
                               float(m.group(1)), places=12)  # from the dataset's imu.yaml
        self.assertEqual(len(b["inertial"]["wnoa"]["Qc"]), 6)
        self.assertIsNone(rj["config"]["frontend"], "--tracks: the front-end did not run")


class Memory(Base):
    def peak_rss_kb(self, cmd):
        """ru_maxrss of the child alone (os.wait4), in KiB."""
        p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        _, status, usage = os.wait4(p.pid, 0)
        p.returncode = os.waitstatus_to_exitcode(status)
        err = p.stderr.read().decode()
        p.stderr.close()
        self.assertEqual(p.returncode, 0, err)
        return usage.ru_maxrss

    def test_peak_memory_is_flat_in_input_length(self):
        """Three times the data must not need much more memory: the window, the track reader
        and the outputs are bounded or small (labelled `memory`: sanitizers change the heap)."""
        short, long_ = self.ideal(3), self.ideal(9)
        rss = [self.peak_rss_kb(self.run_args(d, self.path("out_%d" % k), "--quiet"))
               for k, d in enumerate((short, long_))]
        print(f"peak RSS: 3 s of data {rss[0]} KiB, 9 s {rss[1]} KiB, ratio {rss[1] / rss[0]:.3f}")
        self.assertLess(rss[1] / rss[0], 1.25, rss)

    def test_peak_memory_from_events_is_flat_in_length_and_bounded_under_a_burst(self):
        """Through the event front-end (rendered shapes scene): three times the data, or 6 M
        noise events/s for 1 s (the fault gate's event_burst), must not need much more memory,
        and the burst must be reported in run.json, not dropped silently."""
        burst = "faults=[{type: event_burst, start_s: 0.5, duration_s: 1, rate_hz: 6.0e6}]"
        data = [simulate(self.path("ev2"), 2, render=True), simulate(self.path("ev6"), 6, render=True),
                simulate(self.path("ev2_burst"), 2, render=True, sets=[burst])]
        outs = [self.path(f"run_{k}") for k in range(3)]
        rss = [self.peak_rss_kb(self.run_args(d, o, "--quiet", tracks=False)) for d, o in zip(data, outs)]
        backlog = [json.load(open(os.path.join(o, "run.json")))["frontend_backlog"] for o in outs]
        print(f"peak RSS from events: 2 s {rss[0]} KiB, 6 s {rss[1]} KiB (ratio {rss[1] / rss[0]:.3f}), "
              f"2 s with the burst {rss[2]} KiB (ratio {rss[2] / rss[0]:.3f}); burst backlog {backlog[2]}")
        self.assertLess(rss[1] / rss[0], 1.3, rss)
        self.assertLess(rss[2] / rss[0], 1.3, rss)
        for b in backlog[:2]:
            self.assertFalse(b["engaged"], b)
            self.assertEqual(b["events_decimated"], 0, b)
        b = backlog[2]
        self.assertTrue(b["engaged"], b)
        self.assertGreater(b["events_decimated"], 1000000, b)  # 6 M in, 4 M/s budget
        self.assertLessEqual(b["max_lag_s"], b["lag_limit_s"], b)
        self.assertTrue(0.5 <= b["first_t_s"] <= b["last_t_s"] <= 1.5, b)


if __name__ == "__main__":
    GPEIO = os.path.abspath(sys.argv.pop(1))
    unittest.main(verbosity=2)
