#!/usr/bin/python3
"""Harness tests: gpeio montecarlo / merge / report and `gpeio simulate --set`.

Run by ctest (tests/harness/CMakeLists.txt) as
  /usr/bin/python3 test_montecarlo.py GPEIO_EXE TestCase.test_name
The `run` step uses fake_run.py (a deterministic stand-in for `gpeio run`, via --run-exe)
except in E2E, which uses the real `gpeio run` and exits 77 (skip) when it is absent.
Every run is tiny: `simulate --no-render`, 1 s.
"""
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
SKIP = 77


def rows_of(d):
    with open(os.path.join(d, "results.jsonl")) as f:
        return [json.loads(l) for l in f if l.strip()]


def yaml_number(text, key):
    m = re.search(r"\b" + key + r":\s*([-+0-9.eE]+)", text)
    if not m:
        raise AssertionError(f"no '{key}:' in\n{text}")
    return float(m.group(1))


def comparable(r):
    """A result row without wall times and provenance (which differ between executions)."""
    r = dict(r)
    for k in ("wall_s", "merged_from", "steps"):
        r.pop(k, None)
    return r


class Base(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="gpeio_harness_")
        self.counter = os.path.join(self.tmp, "fake_calls.txt")
        self.fake = os.path.join(self.tmp, "fake_run.sh")
        with open(self.fake, "w") as f:
            f.write(f'#!/bin/sh\nexec /usr/bin/python3 "{HERE}/fake_run.py" "$@"\n')
        os.chmod(self.fake, 0o755)
        self.env = dict(os.environ, FAKE_RUN_LOG=self.counter)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def study(self, name, body, duration=1):
        p = os.path.join(self.tmp, name + ".yaml")
        with open(p, "w") as f:
            f.write(f"name: {name}\nscene_dir: {SRC}/scenes\nduration_s: {duration}\ninput: ideal\n" + body)
        return p

    def mc(self, study, out, *args, check=True, fake=True):
        cmd = [GPEIO, "montecarlo", "--study", study, "--out", out, "--jobs", "2", *args]
        if fake:
            cmd += ["--run-exe", self.fake]
        p = subprocess.run(cmd, env=self.env, capture_output=True, text=True)
        if check and p.returncode != 0:
            self.fail(f"{' '.join(cmd)} -> {p.returncode}\n{p.stderr[-3000:]}")
        return p

    def calls(self):
        if not os.path.exists(self.counter):
            return 0
        with open(self.counter) as f:
            return len(f.read().splitlines())


SMALL = ("scenes: [shapes, boxes]\nmethods: [ct-imu, gp-imu]\nseeds: {first: 1, count: 5}\n"
         "set:\n  tracks.num_landmarks: 20\n")


class Expansion(Base):
    def test_shards_partition_the_run_list(self):
        s = self.study("exp", SMALL + "sweeps:\n  qc_scale: [1, 2]\n")
        full = self.mc(s, "unused", "--list").stdout.splitlines()[1:]
        self.assertEqual(len(full), 2 * 2 * 2 * 5)
        again = self.mc(s, "unused", "--list").stdout.splitlines()[1:]
        self.assertEqual(full, again, "expansion must be deterministic")
        ids = [l.split()[1] for l in full]
        self.assertEqual(len(set(ids)), len(ids), "run ids must be unique")
        shards = [self.mc(s, "unused", "--list", "--shard", f"{i}/3").stdout.splitlines()[1:] for i in range(3)]
        merged = sorted(sum(shards, []), key=lambda l: int(l.split()[0]))
        self.assertEqual(merged, full)
        self.assertEqual(sum(len(x) for x in shards), len(full))
        # the id depends on the run's own parameters only: adding a seed keeps the old ids
        s2 = self.study("exp", SMALL.replace("count: 5", "count: 6") + "sweeps:\n  qc_scale: [1, 2]\n")
        ids6 = {l.split()[1] for l in self.mc(s2, "unused", "--list").stdout.splitlines()[1:]}
        self.assertTrue(set(ids) <= ids6)

    def test_per_scene_duration(self):
        body = SMALL.replace("count: 5", "count: 1")
        p = os.path.join(self.tmp, "dur.yaml")
        with open(p, "w") as f:
            f.write(f"name: dur\nscene_dir: {SRC}/scenes\nduration_s: {{shapes: 1.5, boxes: 2}}\n"
                    "input: ideal\n" + body)
        lines = self.mc(p, "unused", "--list").stdout.splitlines()[1:]
        self.assertEqual(len(lines), 4)
        for l in lines:
            want = "duration_s=1.5" if "scene=shapes" in l else "duration_s=2"
            self.assertIn(want + ";", l)
        with open(p, "w") as f:
            f.write(f"name: dur\nscene_dir: {SRC}/scenes\nduration_s: {{shapes: 1.5}}\n"
                    "input: ideal\n" + body)
        r = self.mc(p, "unused", "--list", check=False)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("no duration for scene 'boxes'", r.stderr)

    def test_bad_study_names_the_key(self):
        s = self.study("bad", SMALL + "sweeps:\n  events.C_poss: [0.2]\n")
        p = self.mc(s, os.path.join(self.tmp, "o"), check=False)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("events.C_poss", p.stderr)
        s = self.study("bad2", SMALL + "sweeps:\n  no_such_param: [1]\n")
        p = self.mc(s, os.path.join(self.tmp, "o"), check=False)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("bad2.yaml:", p.stderr)
        self.assertIn("no_such_param", p.stderr)


class Reeval(Base):
    def test_reeval_repeats_only_the_eval_step(self):
        s = self.study("re", SMALL.replace("count: 5", "count: 2"))
        out = os.path.join(self.tmp, "re")
        self.mc(s, out)
        before = rows_of(out)
        n_calls = self.calls()
        for r in before:  # forget the metrics: --reeval must restore them from the run folders
            r["metrics"] = {}
        with open(os.path.join(out, "results.jsonl"), "w") as f:
            f.write("".join(json.dumps(r) + "\n" for r in before))
        self.mc(s, out, "--reeval")
        after = rows_of(out)
        self.assertEqual(self.calls(), n_calls, "--reeval must not run the back-end again")
        self.assertEqual(len(after), len(before))
        fresh = rows_of(out)
        self.mc(s, os.path.join(self.tmp, "re2"))
        ref = {r["id"]: r for r in rows_of(os.path.join(self.tmp, "re2"))}
        for r in fresh:
            self.assertEqual(r["status"], ref[r["id"]]["status"])
            self.assertEqual(r["metrics"], ref[r["id"]]["metrics"])


class ShardMerge(Base):
    def test_resume_then_two_shards_merged_equal_unsharded(self):
        s = self.study("sm", SMALL)
        full, a, b = (os.path.join(self.tmp, n) for n in ("full", "a", "b"))
        # unsharded, interrupted after 6 runs (--max-runs) and resumed: no run is redone
        p = self.mc(s, full, "--max-runs", "6", check=False)
        self.assertEqual(p.returncode, 3, p.stderr)
        self.assertEqual(len(rows_of(full)), 6)
        self.assertEqual(self.calls(), 6)
        self.mc(s, full)
        self.assertEqual(self.calls(), 20, "finished runs must not be redone")
        self.mc(s, full)  # complete: nothing to do
        self.assertEqual(self.calls(), 20)
        with open(os.path.join(full, "results.csv")) as f:
            self.assertEqual(len(f.read().splitlines()), 21)
        self.mc(s, a, "--shard", "0/2")
        self.mc(s, b, "--shard", "1/2")
        m = os.path.join(self.tmp, "merged")
        p = subprocess.run([GPEIO, "merge", "--out", m, b, a], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        rf, rm = rows_of(full), rows_of(m)
        self.assertEqual(len(rf), 20)
        self.assertTrue(all(r["status"] == "ok" for r in rf), [r["reason"] for r in rf])
        self.assertEqual([r["index"] for r in rm], list(range(20)))
        self.assertEqual(sorted(map(comparable, rf), key=lambda r: r["index"]), list(map(comparable, rm)))
        for r in rm:
            self.assertTrue(os.path.exists(os.path.join(m, r["run_dir"], "eval.json")))
        # duplicates (a shard given twice) are dropped deterministically
        p = subprocess.run([GPEIO, "merge", "--out", m + "2", a, b, a], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("duplicate", p.stdout)
        self.assertEqual(list(map(comparable, rows_of(m + "2"))), list(map(comparable, rm)))
        # another study is refused (a copy of shard a claiming another study hash)
        o = os.path.join(self.tmp, "other")
        shutil.copytree(a, o, symlinks=True)
        sj = json.load(open(os.path.join(o, "study.json")))
        sj["study_hash"] = "0123456789abcdef"
        json.dump(sj, open(os.path.join(o, "study.json"), "w"))
        p = subprocess.run([GPEIO, "merge", "--out", m + "3", a, o], capture_output=True, text=True)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("not the same study", p.stderr)


class Sharding(Base):
    """The sharded study end to end, as the committed Slurm example runs it."""
    SBATCH = os.path.join(SRC, "reports", "studies", "slurm_example.sbatch")

    def sbatch_commands(self):
        """The `gpeio ...` command lines in the example's comment (merge and report)."""
        with open(self.SBATCH) as f:
            return [l.lstrip("# ").strip() for l in f if re.match(r"^#\s+gpeio ", l)]

    def test_three_shards_one_after_another_merged_equal_unsharded(self):
        s = self.study("sh3", SMALL.replace("count: 5", "count: 3") + "sweeps:\n  qc_scale: [1, 2]\n")
        full = os.path.join(self.tmp, "full")
        self.mc(s, full)
        root = os.path.join(self.tmp, "mc")
        # GPEIO as the job script calls it, with the fake back-end step added
        wrapper = os.path.join(self.tmp, "gpeio_fake.sh")
        with open(wrapper, "w") as f:
            f.write(f'#!/bin/sh\nexec "{GPEIO}" "$@" --run-exe "{self.fake}"\n')
        os.chmod(wrapper, 0o755)
        for i in range(3):  # the array tasks, one after another
            env = dict(self.env, GPEIO=wrapper, SLURM_ARRAY_TASK_COUNT="3", SLURM_ARRAY_TASK_ID=str(i),
                       SLURM_CPUS_PER_TASK="2")
            p = subprocess.run(["bash", self.SBATCH, s, root], env=env, capture_output=True, text=True)
            self.assertEqual(p.returncode, 0, p.stderr[-3000:])
            self.assertEqual(json.load(open(os.path.join(root, f"shard_{i}", "study.json")))["shard"], f"{i}/3")
        merge = [c for c in self.sbatch_commands() if c.startswith("gpeio merge")]
        self.assertEqual(len(merge), 1, "the example names one merge command")
        argv = merge[0].split()
        self.assertEqual(argv[1:3], ["merge", "--out"])
        merged = os.path.join(root, "merged")
        shards = sorted(os.path.join(root, d) for d in os.listdir(root) if d.startswith("shard_"))
        self.assertEqual(len(shards), 3)
        p = subprocess.run([GPEIO, "merge", "--out", merged, *shards], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        rf, rm = rows_of(full), rows_of(merged)
        self.assertEqual(len(rf), 24)
        self.assertTrue(all(r["status"] == "ok" for r in rf), [r["reason"] for r in rf])
        self.assertEqual([r["index"] for r in rm], list(range(24)))
        self.assertEqual(sorted(map(comparable, rf), key=lambda r: r["index"]), list(map(comparable, rm)))
        for r in rm:  # every run's estimate is byte-identical to the unsharded one
            with open(os.path.join(merged, r["run_dir"], "run", "trajectory.txt"), "rb") as a, \
                    open(os.path.join(full, r["run_dir"], "run", "trajectory.txt"), "rb") as b:
                self.assertEqual(a.read(), b.read(), r["id"])
        sj = json.load(open(os.path.join(merged, "study.json")))
        self.assertEqual(sj["shard"], "merged")
        self.assertEqual(len(sj["runs"]), 24)
        self.assertEqual(sj["study_hash"], json.load(open(os.path.join(full, "study.json")))["study_hash"])

    def test_slurm_example_matches_the_cli(self):
        with open(self.SBATCH) as f:
            script = f.read()
        m = re.search(r'exec "\$GPEIO" (montecarlo .*?)\n(?!\s)', script, re.S)
        self.assertIsNotNone(m, "the job script runs gpeio montecarlo")
        used = set(re.findall(r"(--[a-z-]+)", m.group(1)))
        self.assertTrue({"--study", "--out", "--shard", "--jobs"} <= used, used)
        for cmd, opts in (("montecarlo", used), ("merge", {"--out"}), ("report", set())):
            h = subprocess.run([GPEIO, cmd, "--help"], capture_output=True, text=True)
            self.assertEqual(h.returncode, 0, h.stderr)
            for o in opts:
                self.assertIn(o, h.stdout, f"gpeio {cmd} has no {o}")
        self.assertEqual({c.split()[1] for c in self.sbatch_commands()}, {"merge", "report"})
        # the shard is 0-based like SLURM_ARRAY_TASK_ID: the last task's I/N is accepted,
        # N/N is refused
        s = self.study("sl", SMALL.replace("count: 5", "count: 1"))
        self.assertEqual(self.mc(s, "unused", "--list", "--shard", "3/4").returncode, 0)
        p = self.mc(s, "unused", "--list", "--shard", "4/4", check=False)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("--shard", p.stderr)


class Resume(Base):
    def test_sigint_then_resume(self):
        s = self.study("sig", "scenes: [shapes]\nmethods: [ct-imu, gp-imu]\nseeds: [1, 2, 3]\n")
        out = os.path.join(self.tmp, "out")
        env = dict(self.env, FAKE_RUN_SLEEP="1.5")
        cmd = [GPEIO, "montecarlo", "--study", s, "--out", out, "--jobs", "2", "--run-exe", self.fake]
        proc = subprocess.Popen(cmd, env=env, stderr=subprocess.PIPE, text=True)
        deadline = time.time() + 30
        while time.time() < deadline and not (os.path.exists(os.path.join(out, "results.jsonl")) and
                                              len(rows_of(out)) >= 2):
            time.sleep(0.1)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=20)
        self.assertEqual(proc.returncode, 130, err)
        done = rows_of(out)  # every line parses: the file is consistent
        self.assertGreaterEqual(len(done), 2)
        self.assertLess(len(done), 6)
        before = self.calls()
        self.mc(s, out)
        self.assertEqual(len(rows_of(out)), 6)
        # only the unfinished runs were started again
        self.assertEqual(self.calls() - before, 6 - len(done))


class Interrupts(Base):
    """What already works and must keep working: a killed or damaged study resumes."""
    STUDY = "scenes: [shapes]\nmethods: [ct-imu, gp-imu]\nseeds: [1, 2, 3]\n"

    def reference(self):
        ref = os.path.join(self.tmp, "ref")
        self.mc(self.study("kill", self.STUDY), ref)
        return sorted(map(comparable, rows_of(ref)), key=lambda r: r["index"])

    def start(self, out, sleep):
        cmd = [GPEIO, "montecarlo", "--study", self.study("kill", self.STUDY), "--out", out,
               "--jobs", "2", "--run-exe", self.fake]
        return subprocess.Popen(cmd, env=dict(self.env, FAKE_RUN_SLEEP=str(sleep)),
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)

    def wait_for(self, cond, what, timeout=60):
        deadline = time.time() + timeout
        while not cond():
            if time.time() > deadline:
                self.fail("timed out waiting for " + what)
            time.sleep(0.05)

    def test_sigkill_then_resume_gives_identical_metrics(self):
        want = self.reference()
        out = os.path.join(self.tmp, "out")
        proc = self.start(out, 0.7)
        results = os.path.join(out, "results.jsonl")
        self.wait_for(lambda: os.path.exists(results) and len(rows_of(out)) >= 2, "two rows")
        proc.send_signal(signal.SIGKILL)
        proc.communicate(timeout=20)
        self.assertEqual(proc.returncode, -signal.SIGKILL)
        self.assertLess(len(rows_of(out)), 6)
        self.mc(self.study("kill", self.STUDY), out)
        got = sorted(map(comparable, rows_of(out)), key=lambda r: r["index"])
        self.assertEqual(got, want, "the resumed study must equal an uninterrupted one")

    def test_damaged_row_is_redone(self):
        want = self.reference()
        out = os.path.join(self.tmp, "ref")
        path = os.path.join(out, "results.jsonl")
        lines = open(path).read().splitlines(True)
        damaged = [1, len(lines) - 1]
        lines[1] = lines[1][: len(lines[1]) // 2] + "\n"  # a row cut by a crash, then more rows
        lines[-1] = lines[-1][: len(lines[-1]) // 3]      # the last write cut off, no newline
        open(path, "w").write("".join(lines))
        before = self.calls()
        p = self.mc(self.study("kill", self.STUDY), out)
        self.assertIn("dropping an unreadable result row", p.stderr)
        self.assertEqual(self.calls() - before, len(damaged), "exactly the damaged runs are redone")
        got = sorted(map(comparable, rows_of(out)), key=lambda r: r["index"])
        self.assertEqual(got, want)

    def test_sigint_stops_a_study_within_two_seconds(self):
        out = os.path.join(self.tmp, "out")
        proc = self.start(out, 30)
        self.wait_for(lambda: self.calls() >= 2, "two runs started")
        t0 = time.monotonic()
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=30)
        elapsed = time.monotonic() - t0
        self.assertEqual(proc.returncode, 130, err)
        self.assertLess(elapsed, 2.0, "SIGINT must stop the running steps promptly")
        self.assertIn("rerun the same command to resume", err)


class DiskFull(Base):
    STUDY = "scenes: [shapes]\nmethods: [gp-imu]\nseeds: [1, 2]\n"

    def full_disk_then_resume(self, name, *needles):
        s = self.study("full", self.STUDY)
        ref = os.path.join(self.tmp, "ref")
        self.mc(s, ref)
        out = os.path.join(self.tmp, "out")
        cmd = [GPEIO, "montecarlo", "--study", s, "--out", out, "--jobs", "2", "--run-exe", self.fake]
        p = subprocess.run(cmd, env=dict(self.env, GPEIO_TEST_FULL_DISK=name), capture_output=True,
                           text=True)
        self.assertEqual(p.returncode, 74, p.stderr)  # an error exit, not an abort (-6)
        self.assertIn("No space left on device", p.stderr)
        for n in needles:
            self.assertIn(n, p.stderr)
        self.assertIn("rerun the same command to resume", p.stderr)
        self.mc(s, out)  # the disk has room again: the study resumes and completes
        self.assertEqual(sorted(map(comparable, rows_of(out)), key=lambda r: r["index"]),
                         sorted(map(comparable, rows_of(ref)), key=lambda r: r["index"]))

    def test_results_append_on_a_full_disk_stops_then_resumes(self):
        self.full_disk_then_resume("results.jsonl", os.path.join(self.tmp, "out", "results.jsonl") + ": ")

    def test_run_folder_output_on_a_full_disk_stops_then_resumes(self):
        self.full_disk_then_resume("eval.json", "eval.json: write failed")

    def test_step_exiting_74_stops_then_resumes(self):
        self.full_disk_then_resume("scene_effective.yaml", "simulate could not write its output",
                                   "scene_effective.yaml: write failed")


class Provenance(Base):
    def test_study_manifest_records_source_version_and_settings(self):
        s = self.study("prov", "scenes: [shapes]\nmethods: [gp-imu]\nseeds: [1]\n")
        out = os.path.join(self.tmp, "out")
        self.mc(s, out)
        sj = json.load(open(os.path.join(out, "study.json")))
        self.assertRegex(sj["source_version"], r"^(unknown|\S+)$")
        self.assertNotEqual(sj["source_version"], "")
        eff = sj["effective"]
        self.assertEqual(eff["timeout_s"], 900)  # defaults of settings the file did not give
        self.assertEqual(eff["diverge_threshold_m"], 10)
        self.assertEqual(eff["input"], "ideal")
        self.assertTrue(eff["scene_paths"][0].endswith("shapes.yaml"))

    def test_study_manifest_records_the_tree_the_study_file_and_each_runs_settings(self):
        s = self.study("prov", "scenes: [shapes]\nmethods: [gp-imu]\nseeds: [1, 2]\n")
        out = os.path.join(self.tmp, "out")
        self.mc(s, out)
        sj = json.load(open(os.path.join(out, "study.json")))
        # the study file sits outside any checkout here: its tree is unknown, the binary's is not
        self.assertEqual(sj["tree_version"], "unknown")
        self.assertNotEqual(sj["source_version"], "")
        self.assertRegex(sj["study_file_hash"], r"^[0-9a-f]{16}$")
        scene_hash = sj["effective"]["scene_hashes"]["shapes"]
        self.assertRegex(scene_hash, r"^[0-9a-f]{16}$")
        shutil.copy(os.path.join(SRC, "scenes", "shapes.yaml"), os.path.join(self.tmp, "shapes.yaml"))
        os.symlink(os.path.join(SRC, "scenes", "assets"), os.path.join(self.tmp, "assets"))
        with open(os.path.join(self.tmp, "shapes.yaml"), "a") as f:
            f.write("# an edit\n")
        s2 = self.study("prov2", "scenes: [shapes.yaml]\nmethods: [gp-imu]\nseeds: [1]\n")
        self.mc(s2, os.path.join(self.tmp, "out2"))
        sj2 = json.load(open(os.path.join(self.tmp, "out2", "study.json")))
        self.assertNotEqual(sj2["effective"]["scene_hashes"]["shapes"], scene_hash)  # content, not name
        self.assertNotEqual(sj2["study_file_hash"], sj["study_file_hash"])
        for r in sj["runs"]:
            rj = os.path.join(out, r["run_json"])
            self.assertEqual(r["run_json"], "runs/" + r["id"] + "/run/run.json")
            self.assertTrue(os.path.isfile(rj), rj)  # each run's effective back-end settings
            self.assertTrue(os.path.isfile(os.path.join(out, r["scene_effective_yaml"])))
        # inside a checkout the tree's own describe is recorded
        tree = os.path.join(self.tmp, "tree")
        os.makedirs(tree)
        g = ["git", "-C", tree, "-c", "user.name=t", "-c", "user.email=t@t"]
        shutil.copy(s, os.path.join(tree, "prov.yaml"))
        for c in (["init", "-q"], ["add", "-A"], ["commit", "-qm", "t"]):
            subprocess.run((g[:3] if c[0] == "init" else g) + c, check=True, capture_output=True)
        head = subprocess.run(g + ["rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
        self.mc(os.path.join(tree, "prov.yaml"), os.path.join(self.tmp, "out3"))
        sj3 = json.load(open(os.path.join(self.tmp, "out3", "study.json")))
        self.assertTrue(sj3["tree_version"].startswith(head[:7]), sj3["tree_version"])


class Failures(Base):
    def test_failing_diverging_timeout_recorded(self):
        s = self.study("fail", "scenes: [shapes]\nmethods: [gp-imu]\nseeds: [1, 2]\n"
                       "sweep_mode: one_at_a_time\ntimeout_s: 5\ndiverge_threshold_m: 1\n"
                       "sweeps:\n  backend.fake_fail: [0, 1]\n  backend.fake_offset: [5]\n"
                       "  backend.fake_sleep: [20]\n")
        out = os.path.join(self.tmp, "out")
        p = self.mc(s, out)  # exit 0: failing runs do not stop the study
        rows = rows_of(out)
        self.assertEqual(len(rows), 8)
        st = {}
        for r in rows:
            key = next(iter(r["params"].items()))
            st.setdefault(key, set()).add(r["status"])
        self.assertEqual(st[("backend.fake_fail", "0")], {"ok"})
        self.assertEqual(st[("backend.fake_fail", "1")], {"failed"})
        self.assertEqual(st[("backend.fake_offset", "5")], {"diverged"})
        self.assertEqual(st[("backend.fake_sleep", "20")], {"timeout"})
        failed = [r for r in rows if r["status"] == "failed"]
        self.assertTrue(all("fake failure" in r["reason"] and r["failed_step"] == "run" for r in failed))
        self.assertIn("failed", p.stderr)

    def test_every_run_failed_is_not_success(self):
        s = self.study("allfail", "scenes: [shapes]\nmethods: [gp-imu]\nseeds: [1, 2]\n"
                       "set:\n  backend.fake_fail: 1\n")
        p = self.mc(s, os.path.join(self.tmp, "out"), check=False)
        self.assertEqual(p.returncode, 4, p.stderr)
        self.assertIn("every run failed", p.stderr)
        self.assertEqual({r["status"] for r in rows_of(os.path.join(self.tmp, "out"))}, {"failed"})


class SceneSet(Base):
    def test_simulate_set_and_imu_noise_scale(self):
        d = os.path.join(self.tmp, "ds")
        p = subprocess.run([GPEIO, "simulate", "--scene", f"{SRC}/scenes/shapes.yaml", "--duration", "0.5",
                            "--no-render", "--out", d, "--set", "events.C_pos=0.21",
                            "--set", "tracks.pixel_sigma=1.5"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        eff = open(os.path.join(d, "scene_effective.yaml")).read()
        self.assertAlmostEqual(yaml_number(eff, "C_pos"), 0.21, places=12)
        self.assertAlmostEqual(yaml_number(eff, "pixel_sigma"), 1.5, places=12)
        p = subprocess.run([GPEIO, "simulate", "--scene", f"{SRC}/scenes/shapes.yaml", "--duration", "0.5",
                            "--no-render", "--out", d + "2", "--set", "events.C_poss=1"],
                           capture_output=True, text=True)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("events.C_poss", p.stderr)
        self.assertIn("unknown key", p.stderr)
        s = self.study("imu", "scenes: [shapes]\nmethods: [gp-imu]\nseeds: [1]\nsweeps:\n  imu_noise_scale: [3]\n")
        out = os.path.join(self.tmp, "mc")
        self.mc(s, out)
        r = rows_of(out)[0]
        imu = open(os.path.join(out, r["run_dir"], "dataset", "imu.yaml")).read()
        base = open(os.path.join(d, "imu.yaml")).read()  # the scene's own densities
        for k in ("accelerometer_noise_density", "accelerometer_random_walk",
                  "gyroscope_noise_density", "gyroscope_random_walk"):
            self.assertGreater(yaml_number(base, k), 0, k)
            self.assertAlmostEqual(yaml_number(imu, k) / yaml_number(base, k), 3.0, places=9, msg=k)


class Report(Base):
    def test_study_and_run_reports(self):
        s = self.study("rep", "scenes: [shapes]\nmethods: [ct-imu, gp-imu]\nseeds: [1, 2]\n"
                       "sweeps:\n  qc_scale: [0.5, 2]\n", duration=2)
        out = os.path.join(self.tmp, "mc")
        self.mc(s, out)
        p = subprocess.run([GPEIO, "report", out], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        rep = os.path.join(out, "report")
        md = open(os.path.join(rep, "report.md")).read()
        self.assertIn("| shapes |", md)
        for png in ("sweep_qc_scale.png", "mcnees_0.png"):
            self.assertGreater(os.path.getsize(os.path.join(rep, png)), 10000, png)
        pngs = [f for f in os.listdir(rep) if f.endswith(".png")]
        for kind in ("traj_top", "traj_axes", "errors", "nees", "timing"):
            self.assertTrue(any(kind in f for f in pngs), kind)
        for f in pngs:
            self.assertIn(f"({f})", md)
        # a single run folder (the `gpeio run` layout)
        r = rows_of(out)[0]
        p = subprocess.run([GPEIO, "report", os.path.join(out, r["run_dir"], "run"), "--out",
                            os.path.join(self.tmp, "single")], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("position RMSE", open(os.path.join(self.tmp, "single", "report.md")).read())

    def test_report_names_paths_relative_to_the_study_folder(self):
        # a committed report must not carry the machine's folders
        s = self.study("rel", "scenes: [shapes]\nmethods: [gp-imu]\nseeds: [1]\n", duration=2)
        out = os.path.join(self.tmp, "mc")
        self.mc(s, out)
        p = subprocess.run([GPEIO, "report", out], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        md = open(os.path.join(out, "report", "report.md")).read()
        self.assertNotIn(self.tmp, md)
        r = rows_of(out)[0]
        self.assertIn(f"Run folder `{os.path.relpath(os.path.join(out, r['run_dir'], 'run'), out)}`", md)

    def test_report_manifest_holds_no_absolute_path(self):
        # manifest.json names its paths relative to the report folder, which they resolve from
        s = self.study("man", "scenes: [shapes]\nmethods: [gp-imu]\nseeds: [1]\n", duration=2)
        out = os.path.join(self.tmp, "mc")
        self.mc(s, out)
        r = rows_of(out)[0]
        single = os.path.join(self.tmp, "elsewhere", "single")
        for src, rep in ((out, os.path.join(out, "report")),
                         (os.path.join(out, r["run_dir"], "run"), single)):
            p = subprocess.run([GPEIO, "report", src, "--out", rep], capture_output=True, text=True)
            self.assertEqual(p.returncode, 0, p.stderr)
            man = json.load(open(os.path.join(rep, "manifest.json")))
            absolute = []

            def walk(x, where):
                if isinstance(x, dict):
                    for k, v in x.items():
                        walk(v, f"{where}.{k}")
                elif isinstance(x, list):
                    for i, v in enumerate(x):
                        walk(v, f"{where}[{i}]")
                elif isinstance(x, str) and os.path.isabs(x):
                    absolute.append(f"{where} = {x}")
            walk(man, "manifest")
            self.assertEqual(absolute, [], rep)
            self.assertEqual(os.path.realpath(os.path.join(rep, man["source"])), os.path.realpath(src))
            sec = man["examples"][0]
            self.assertTrue(os.path.isfile(os.path.join(rep, sec["run_dir"], "run.json")), sec["run_dir"])
            self.assertTrue(os.path.isfile(os.path.join(rep, sec["timing_csv"])), sec["timing_csv"])
            self.assertTrue(os.path.isdir(os.path.join(rep, sec["run"]["dataset"])), sec["run"]["dataset"])


class InProcess(Base):
    """execution: in_process: one child simulates and runs, events and frames in memory."""
    BODY = ("scenes: [shapes]\nmethods: [gp-imu]\nseeds: [2]\ninput: events\n"
            "diverge_threshold_m: 1000\n")

    def real_run_or_skip(self):
        if subprocess.run([GPEIO, "run", "--help"], capture_output=True).returncode != 0:
            print("SKIP: this gpeio has no `run` subcommand")
            sys.exit(SKIP)

    def test_in_process_run_equals_the_text_dataset_run(self):
        self.real_run_or_skip()
        out = {}
        for mode in ("processes", "in_process"):
            s = self.study("inproc", self.BODY + f"execution: {mode}\n", duration=1.5)
            out[mode] = os.path.join(self.tmp, mode)
            self.mc(s, out[mode], fake=False)
        a, b = rows_of(out["processes"]), rows_of(out["in_process"])
        self.assertEqual(len(a), 1)
        self.assertEqual(len(b), 1)
        self.assertEqual(a[0]["status"], "ok", a[0]["reason"])
        self.assertEqual(b[0]["status"], "ok", b[0]["reason"])
        self.assertEqual(a[0]["id"], b[0]["id"], "the execution is not part of the run's identity")
        self.assertEqual(set(b[0]["steps"]), {"simulate-run", "eval"})
        ma, mb = dict(a[0]["metrics"]), dict(b[0]["metrics"])
        ma.pop("realtime_factor")
        mb.pop("realtime_factor")
        self.assertEqual(ma, mb)
        for f in ("trajectory.txt", "covariance.txt", "states.txt"):
            with open(os.path.join(out["processes"], a[0]["run_dir"], "run", f), "rb") as x, \
                    open(os.path.join(out["in_process"], b[0]["run_dir"], "run", f), "rb") as y:
                self.assertEqual(x.read(), y.read(), f + " must be byte-identical")
        ds = os.path.join(out["in_process"], b[0]["run_dir"], "dataset")
        self.assertFalse(os.path.exists(os.path.join(ds, "events.txt")))
        self.assertFalse(os.path.exists(os.path.join(ds, "images")))
        self.assertTrue(os.path.exists(os.path.join(ds, "groundtruth_full.txt")))
        sj = json.load(open(os.path.join(out["in_process"], "study.json")))
        self.assertEqual(sj["effective"]["execution"], "in_process")
        # the report reads an in-process run folder like any other
        p = subprocess.run([GPEIO, "report", out["in_process"]], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)

    def test_in_process_sigint_stops_within_two_seconds_then_resumes(self):
        self.real_run_or_skip()
        s = self.study("inproc_sig", self.BODY.replace("seeds: [2]", "seeds: [1, 2]") +
                       "execution: in_process\n", duration=8)
        out = os.path.join(self.tmp, "out")
        cmd = [GPEIO, "montecarlo", "--study", s, "--out", out, "--jobs", "2"]
        proc = subprocess.Popen(cmd, env=self.env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                text=True)
        logs = lambda: [os.path.join(out, "runs", d, "simulate-run.log")
                        for d in (os.listdir(os.path.join(out, "runs")) if os.path.isdir(os.path.join(out, "runs")) else [])]
        deadline = time.time() + 60
        # wait until a run is inside `gpeio run` (its progress line), the simulator streaming
        running = lambda: any(os.path.exists(l) and "[run " in open(l).read() for l in logs())
        while time.time() < deadline and not running():
            time.sleep(0.1)
        self.assertTrue(running(), "no in-process run reached `gpeio run` within 60 s")
        t0 = time.monotonic()
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=30)
        self.assertEqual(proc.returncode, 130, err)
        self.assertLess(time.monotonic() - t0, 2.0, "SIGINT must stop the in-process runs promptly")
        self.assertIn("rerun the same command to resume", err)
        self.assertEqual(len(rows_of(out)) if os.path.exists(os.path.join(out, "results.jsonl")) else 0, 0)
        self.mc(s, out, fake=False)  # the same command resumes and completes
        rows = rows_of(out)
        self.assertEqual(len(rows), 2)
        self.assertTrue(all(r["status"] == "ok" for r in rows), [r["reason"] for r in rows])

    def test_in_process_timeout_is_recorded(self):
        self.real_run_or_skip()
        s = self.study("inproc_to", self.BODY + "execution: in_process\ntimeout_s: 1\n", duration=8)
        out = os.path.join(self.tmp, "out")
        p = self.mc(s, out, fake=False, check=False)
        self.assertEqual(p.returncode, 4, p.stderr)  # its only run timed out
        r = rows_of(out)[0]
        self.assertEqual(r["status"], "timeout")
        self.assertIn("simulate-run exceeded timeout_s", r["reason"])

    def test_in_process_refuses_another_run_executable(self):
        s = self.study("inproc_exe", self.BODY + "execution: in_process\n")
        p = self.mc(s, os.path.join(self.tmp, "o"), check=False)  # with --run-exe (the fake)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("execution", p.stderr)
        self.assertIn("--run-exe", p.stderr)
        s = self.study("inproc_bad", self.BODY + "execution: threads\n")
        p = self.mc(s, os.path.join(self.tmp, "o2"), check=False, fake=False)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("key 'execution'", p.stderr)
        self.assertIn("in_process", p.stderr)


class E2E(Base):
    def test_real_run(self):
        p = subprocess.run([GPEIO, "run", "--help"], capture_output=True, text=True)
        if p.returncode != 0:
            print("SKIP: this gpeio has no `run` subcommand yet")
            sys.exit(SKIP)
        s = self.study("e2e", "scenes: [shapes]\nmethods: [ct-imu, gp-imu]\nseeds: [1]\n"
                       "diverge_threshold_m: 1000\ntimeout_s: 50\n"
                       "set:\n  tracks.num_landmarks: 40\n  tracks.max_rate_hz: 40\n", duration=1.5)
        out = os.path.join(self.tmp, "mc")
        self.mc(s, out, fake=False)
        rows = rows_of(out)
        self.assertEqual(len(rows), 2)
        for r in rows:
            self.assertIn(r["status"], ("ok", "diverged"), r["reason"])
            self.assertTrue(r["metrics"]["path_length_m"] > 0)


if __name__ == "__main__":
    GPEIO = os.path.abspath(sys.argv.pop(1))
    unittest.main(verbosity=2)
