"""A tiny real sweep (the 200-disk sample, 2 mm deep, a few seconds a run) with the local
and parallel engines: status files, run.yaml, skip on rerun, failing runs reported with their
diagnosis while the others finish; the dry run's list and estimate; overrides the scenes
refuse (unknown keys, values out of range, in the runs or in prepare_set) and sample files the
build cannot read refused before anything runs."""
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import yaml

REPO = os.environ.get("RHIZODEM_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
SWEEP = os.path.join(REPO, "scripts", "sweep.py")
CLI = os.environ.get("RHIZODEM_CLI") or os.path.join(REPO, ".ws/devel/lib/rhizodem/rhizodem_cli")


def read(path):
    with open(path) as f:
        return f.read()


class SweepRunTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not os.access(CLI, os.X_OK):
            raise AssertionError("rhizodem_cli not built at %s (set RHIZODEM_CLI)" % CLI)
        cls.tmp = tempfile.mkdtemp(prefix="test_sweep_run-")
        cls.sample = os.path.join(cls.tmp, "small.sample")
        subprocess.run([CLI, "prepare", os.path.join(REPO, "config/small_sample.yaml"), "-o", cls.sample,
                        "--quiet"], check=True, capture_output=True)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def write_spec(self, name, body):
        path = os.path.join(self.tmp, name + ".yaml")
        with open(path, "w") as f:
            f.write("sweep: %s\nscene: config/grow_default.yaml\nset: {root.max_depth: 0.002}\n%s" % (name, body))
        return path

    def sweep(self, spec, out, *args):
        env = dict(os.environ, RHIZODEM_CLI=CLI, RHIZODEM_SOURCE_DIR=REPO)
        return subprocess.run([sys.executable, SWEEP, spec, "-o", out] + list(args), env=env,
                              capture_output=True, text=True, timeout=300)

    def status(self, out, run_id):
        return read(os.path.join(out, "runs", run_id, "status")).strip()

    def test_local_engine_bad_point_and_rerun(self):
        spec = self.write_spec("loc", "samples: {small: %s}\naxes:\n  diagnostics.max_overlap: [0.5, 0.001]\n"
                                      "  root.seed_x: [0.4, 0.6]\n" % self.sample)
        out = os.path.join(self.tmp, "loc")
        p = self.sweep(spec, out, "--engine", "local", "--jobs", "2")
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        good = ["small__max_overlap0.5__x0.4", "small__max_overlap0.5__x0.6"]
        bad = ["small__max_overlap0.001__x0.4", "small__max_overlap0.001__x0.6"]
        for r in good:
            self.assertEqual(self.status(out, r), "done")
            self.assertTrue(os.path.exists(os.path.join(out, "runs", r, "summary.yaml")))
        for r in bad:
            st = self.status(out, r)
            self.assertTrue(st.startswith("failed 3 rhizodem: run stopped: unstable run"), st)
            self.assertIn("above diagnostics.max_overlap = 0.001", st)
            self.assertIn("%s (run %d): failed 3" % (r, 2 if r.endswith("0.4") else 3), p.stdout)
        self.assertIn("progress: 2/4 done, 2 failed, 0 left", p.stdout)
        meta = yaml.safe_load(read(os.path.join(out, "runs", good[1], "run.yaml")))
        self.assertEqual(meta["run_id"], good[1])
        self.assertEqual(meta["kind"], "grow")
        self.assertEqual(meta["sample"], "small")
        self.assertEqual(meta["sample_file"], self.sample)
        self.assertEqual(meta["scene"], os.path.join(REPO, "config/grow_default.yaml"))
        self.assertEqual(meta["overrides"], {"root.max_depth": 0.002, "diagnostics.max_overlap": 0.5,
                                             "root.seed_x": 0.6})
        self.assertEqual(meta["group"], {"diagnostics.max_overlap": 0.5})
        self.assertTrue(meta["code_version"])
        self.assertAlmostEqual(meta["mean_d"], 0.0031, delta=2e-4)
        self.assertIn("[grow] dt", read(os.path.join(out, "runs", good[1], "log.txt")))
        rows = read(os.path.join(out, "runs.tsv")).splitlines()
        self.assertEqual(rows[0], "index\trun_id\tkind\tsample\toverrides")
        self.assertEqual(rows[2], "1\tsmall__max_overlap0.5__x0.6\tgrow\tsmall\t"
                                  "root.max_depth=0.002,diagnostics.max_overlap=0.5,root.seed_x=0.6")
        self.assertEqual(read(os.path.join(out, "sweep.yaml")), read(spec))
        # Rerun: done runs are skipped, failed ones run again; a run whose status went missing too.
        stamp = os.stat(os.path.join(out, "runs", good[0], "status")).st_mtime_ns
        os.remove(os.path.join(out, "runs", good[1], "status"))
        p = self.sweep(spec, out, "--engine", "local", "--jobs", "2")
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        self.assertIn("4 runs, 1 done already, 3 to run", p.stdout)
        self.assertEqual(os.stat(os.path.join(out, "runs", good[0], "status")).st_mtime_ns, stamp)
        self.assertEqual(self.status(out, good[1]), "done")
        self.assertTrue(self.status(out, bad[0]).startswith("failed 3 "))
        # A changed fixed override would make a done run wrong: refused, nothing runs.
        changed = read(spec).replace("root.max_depth: 0.002", "root.max_depth: 0.0021")
        with open(spec, "w") as f:
            f.write(changed)
        p = self.sweep(spec, out, "--engine", "local")
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("is done with overrides", p.stderr)

    def test_parallel_engine_unstable_run_and_prepared_sample(self):
        spec = self.write_spec("par", "samples: {small: {prepare: config/small_sample.yaml}}\n"
                                      "axes: {diagnostics.max_overlap: [0.5, 0.001]}\n")
        out = os.path.join(self.tmp, "par")
        p = self.sweep(spec, out, "--engine", "parallel", "--jobs", "2")
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        self.assertTrue(os.path.exists(os.path.join(out, "samples", "small.sample")))
        self.assertTrue(os.path.exists(os.path.join(out, "samples", "small.sample.origin")))
        self.assertIn("preparing sample small", p.stdout)
        self.assertEqual(self.status(out, "small__max_overlap0.5"), "done")
        st = self.status(out, "small__max_overlap0.001")
        self.assertTrue(st.startswith("failed 3 rhizodem: run stopped: unstable run: at step"), st)
        joblog = read(os.path.join(out, "parallel.joblog")).splitlines()
        self.assertEqual(len(joblog), 3)  # header + 2 jobs
        self.assertEqual(sorted(l.split("\t")[6] for l in joblog[1:]), ["0", "3"])
        p = self.sweep(spec, out, "--engine", "parallel")
        self.assertNotIn("preparing sample", p.stdout)
        self.assertIn("2 runs, 1 done already, 1 to run", p.stdout)

    def test_runs_of_a_sample_at_hand_do_not_wait_for_a_preparation(self):
        spec = self.write_spec("mix", "samples:\n  given: %s\n  made: {prepare: config/small_sample.yaml}\n"
                                      "axes: {root.seed_x: [0.4, 0.6]}\n" % self.sample)
        out = os.path.join(self.tmp, "mix")
        p = self.sweep(spec, out, "--engine", "local", "--jobs", "2")
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("2 runs start while 1 sample(s) are prepared (1 of the 2 jobs)", p.stdout)
        # The runs waiting for the preparation are neither done nor left in the first batch.
        self.assertIn("progress: 0/4 done, 0 failed, 2 left, 2 wait for their sample", p.stdout)
        self.assertIn("progress: 4/4 done, 0 failed, 0 left, finished", p.stdout)
        for r in ("given__x0.4", "given__x0.6", "made__x0.4", "made__x0.6"):
            self.assertEqual(self.status(out, r), "done")
        # The prepared sample is the one the preparation makes: its runs are those of a sweep
        # that prepares it first.
        with open(os.path.join(out, "runs", "made__x0.4", "run.yaml")) as f:
            self.assertEqual(yaml.safe_load(f)["sample_file"], os.path.join(out, "samples", "made.sample"))

    def test_samples_prepared_with_other_particle_seeds(self):
        body = ("samples:\n  s1: {prepare: config/small_sample.yaml}\n"
                "  s2: {prepare: config/small_sample.yaml, prepare_set: {particles.seed: %s}}\n"
                "  s9: {prepare: config/small_sample.yaml, prepare_set: {diagnostics.max_overlap: 0.001}}\n"
                "axes: {root.seed_x: [0.5]}\n")
        spec = self.write_spec("seeds", body % 2)
        out = os.path.join(self.tmp, "seeds")
        p = self.sweep(spec, out, "--engine", "local", "--jobs", "1")
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)  # s9's run fails, the others not
        self.assertIn("config/small_sample.yaml --set particles.seed=2 (log", p.stdout)
        self.assertIn("progress: 2/3 done, 1 failed, 0 left, finished", p.stdout)
        samples = os.path.join(out, "samples")
        # s1 is the sample of the scene as it is; s2 another draw of the same soil
        self.assertEqual(read(os.path.join(samples, "s1.sample")), read(self.sample))
        self.assertNotEqual(read(os.path.join(samples, "s2.sample")), read(self.sample))
        self.assertIn("--set particles.seed=2", read(os.path.join(samples, "s2.sample.origin")))
        self.assertIn("--set particles.seed=2", read(os.path.join(samples, "s2.log")))
        for r in ("s1__x0.5", "s2__x0.5"):
            self.assertEqual(self.status(out, r), "done")
        st = self.status(out, "s9__x0.5")
        self.assertIn("sample s9 could not be prepared", st)
        self.assertIn("above diagnostics.max_overlap = 0.001", st)
        # Another seed for s2 in the same directory: refused by name, nothing overwritten
        before = read(os.path.join(samples, "s2.sample"))
        p = self.sweep(self.write_spec("seeds", body % 3), out, "--engine", "local")
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("sample s2: %s was prepared from another scene" % os.path.join(samples, "s2.sample"),
                      p.stderr)
        self.assertIn("--set particles.seed=3 now gives", p.stderr)
        self.assertEqual(read(os.path.join(samples, "s2.sample")), before)

    def test_overrides_refused_before_anything_runs(self):
        out = os.path.join(self.tmp, "refused")
        good = self.write_spec("refused", "samples: {small: %s}\naxes: {root.seed_x: [0.5]}\n" % self.sample)
        p = self.sweep(good, out, "--engine", "local")
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        stamp = os.stat(os.path.join(out, "runs", "small__x0.5", "status")).st_mtime_ns
        good_text = read(good)
        bad = self.write_spec("refused", "samples:\n  small: %s\n"
                                         "  s9: {prepare: config/small_sample.yaml, prepare_set: {particles.sed: 2}}\n"
                                         "axes: {root.kb: [1, -1], root.seed_x: [0.4, 0.6]}\n" % self.sample)
        for args in (["--engine", "local"], ["--dry-run"]):
            p = self.sweep(bad, out, *args)
            self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
            self.assertIn("5 of the spec's runs and preparations have overrides their scene refuses, "
                          "so nothing was run", p.stderr)
            self.assertIn("root.kb = -1 is out of range (0, 1e6] (run small__kb-1__x0.4, run "
                          "small__kb-1__x0.6, run s9__kb-1__x0.4, and 1 more)", p.stderr)
            self.assertIn("override of unknown key 'particles.sed' (sample s9 (prepare_set))", p.stderr)
            self.assertNotIn("[sweep]", p.stdout)
        # Nothing in the folder changed: the done run, the spec it holds, no new runs or samples.
        self.assertEqual(sorted(os.listdir(os.path.join(out, "runs"))), ["small__x0.5"])
        self.assertEqual(os.stat(os.path.join(out, "runs", "small__x0.5", "status")).st_mtime_ns, stamp)
        self.assertEqual(read(os.path.join(out, "sweep.yaml")), good_text)
        self.assertFalse(os.path.exists(os.path.join(out, "samples")))
        # A sample file given that the build cannot read: refused before anything runs too.
        broken = os.path.join(self.tmp, "broken.sample")
        with open(self.sample) as f, open(broken, "w") as g:
            g.write("".join(f.readlines()[:150]))
        spec = self.write_spec("refused_sample", "samples: {small: %s, broken: %s}\n"
                                                 "axes: {root.seed_x: [0.5]}\n" % (self.sample, broken))
        p = self.sweep(spec, out, "--engine", "local")
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("sample broken: sample file '%s' line 150: file ends early" % broken, p.stderr)
        self.assertIn("(nothing was run)", p.stderr)
        self.assertEqual(sorted(os.listdir(os.path.join(out, "runs"))), ["small__x0.5"])
        # The check itself: one line per override list, exit 2 when one is refused.
        lists = os.path.join(self.tmp, "lists.txt")
        with open(lists, "w") as f:
            f.write("root.kb=0.5\n\nroot.kb=-1,root.seed_x=0.4\nroot.kbb=2\n")
        scene = os.path.join(REPO, "config/grow_default.yaml")
        p = subprocess.run([CLI, "check", scene, "--sets", lists], capture_output=True, text=True)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(p.stdout.splitlines(), [
            "ok", "ok", "refused: %s: root.kb = -1 is out of range (0, 1e6]" % scene,
            "refused: %s: override of unknown key 'root.kbb'" % scene])
        p = subprocess.run([CLI, "check", scene, "--set", "root.kb=0.5"], capture_output=True, text=True)
        self.assertEqual((p.returncode, p.stdout), (0, "ok\n"), p.stderr)

    def test_another_sweep_into_the_same_folder_is_refused(self):
        out = os.path.join(self.tmp, "one_folder")
        first = self.write_spec("first", "samples: {small: %s}\naxes: {root.seed_x: [0.5]}\n" % self.sample)
        p = self.sweep(first, out, "--engine", "local")
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        second = self.write_spec("second", "samples: {small: %s}\naxes: {root.seed_x: [0.4]}\n" % self.sample)
        for args in (["--engine", "local"], ["--dry-run"]):
            p = self.sweep(second, out, *args)
            self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
            self.assertIn("%s holds the sweep 'first' (%s), this spec is the sweep 'second'"
                          % (out, os.path.join(out, "sweep.yaml")), p.stderr)
        self.assertEqual(sorted(os.listdir(os.path.join(out, "runs"))), ["small__x0.5"])
        self.assertEqual(read(os.path.join(out, "sweep.yaml")), read(first))

    def test_an_output_folder_that_cannot_be_made_is_named(self):
        spec = self.write_spec("nodir", "samples: {small: %s}\naxes: {root.seed_x: [0.5]}\n" % self.sample)
        a_file = os.path.join(self.tmp, "a_file")
        with open(a_file, "w") as f:
            f.write("x\n")
        p = self.sweep(spec, os.path.join(a_file, "out"), "--engine", "local")
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("sweep: error: -o %s: cannot make the output folder (Not a directory); nothing "
                      "was run" % os.path.join(a_file, "out"), p.stderr)
        self.assertNotIn("Traceback", p.stderr)

    def test_slurm_options_with_another_engine_are_refused(self):
        spec = self.write_spec("opts", "samples: {small: %s}\naxes: {root.seed_x: [0.5]}\n" % self.sample)
        out = os.path.join(self.tmp, "opts")
        for opt in (["--throttle", "2"], ["--wait"], ["--sbatch=--partition=x"]):
            p = self.sweep(spec, out, "--engine", "local", *opt)
            self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
            self.assertIn("sweep: error: " + opt[0].split("=")[0], p.stderr)
            self.assertIn(": only with --engine slurm (the engine here: local", p.stderr)
        self.assertFalse(os.path.exists(out))

    def test_slurm_without_a_cluster_is_refused_before_anything_is_written(self):
        if os.path.exists("/etc/slurm/slurm.conf"):
            self.skipTest("this machine has a Slurm configuration of its own")
        spec = self.write_spec("noslurm", "samples: {small: %s}\naxes: {root.seed_x: [0.5]}\n" % self.sample)
        out = os.path.join(self.tmp, "noslurm")
        env = dict(os.environ, RHIZODEM_CLI=CLI, RHIZODEM_SOURCE_DIR=REPO,
                   RHIZODEM_SLURM_DIR=os.path.join(self.tmp, "no_cluster"))
        env.pop("SLURM_CONF", None)
        p = subprocess.run([sys.executable, SWEEP, spec, "-o", out, "--engine", "slurm"], env=env,
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("--engine slurm: SLURM_CONF is not set, there is no /etc/slurm/slurm.conf and "
                      "the one-node cluster is down", p.stderr)
        self.assertFalse(os.path.exists(out))

    def test_dry_run_lists_runs_and_estimates(self):
        spec = self.write_spec("dry", "samples: {small: %s}\naxes: {root.kb: [1, 3]}\n" % self.sample)
        out = os.path.join(self.tmp, "dry")
        p = self.sweep(spec, out, "--dry-run")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertFalse(os.path.exists(out))
        lines = p.stdout.splitlines()
        self.assertIn("0\tsmall__kb1\tgrow\tsmall\tpending", p.stdout)
        self.assertIn("1\tsmall__kb3\tgrow\tsmall\tpending", p.stdout)
        est = [l for l in lines if "core-hours" in l][0]
        self.assertIn("2 runs (2 to run)", est)
        hours = float(est.split("estimated ")[1].split(" ")[0])
        self.assertGreater(hours, 0.0)
        self.assertLess(hours, 0.05)  # 2 runs of a few seconds
        # root.kb sets the joints' sub-steps, so each K_b is timed on its own
        self.assertIn("timing run of small__kb1", p.stdout)
        self.assertIn("timing run of small__kb3", p.stdout)
        # After the runs: from their summaries.
        self.assertEqual(self.sweep(spec, out, "--engine", "local").returncode, 0)
        p = self.sweep(spec, out, "--dry-run")
        self.assertIn("small/grow root.kb=1: ", p.stdout)
        self.assertEqual(p.stdout.count("mean of 1 finished run in"), 2)
        self.assertIn("2 runs (0 to run); estimated 0 core-hours", p.stdout)

    def test_unknown_scene_key_refused_before_any_run(self):
        spec = self.write_spec("key", "samples: {small: %s}\naxes: {root.kbb: [1, 3]}\n" % self.sample)
        out = os.path.join(self.tmp, "key")
        p = self.sweep(spec, out, "--engine", "local")
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("key 'root.kbb' is not a key of the scene", p.stderr)
        self.assertFalse(os.path.exists(os.path.join(out, "runs")))

    def test_a_second_sweep_in_the_same_directory_is_refused_while_the_first_works(self):
        spec = os.path.join(self.tmp, "busy.yaml")  # runs of a few seconds each
        with open(spec, "w") as f:
            f.write("sweep: busy\nscene: config/grow_default.yaml\nset: {root.max_depth: 0.06}\n"
                    "samples: {small: %s}\naxes: {root.seed_x: [0.3, 0.5, 0.7]}\n" % self.sample)
        out = os.path.join(self.tmp, "busy")
        env = dict(os.environ, RHIZODEM_CLI=CLI, RHIZODEM_SOURCE_DIR=REPO)
        first = subprocess.Popen([sys.executable, SWEEP, spec, "-o", out, "--engine", "local", "--jobs", "1"],
                                 env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                 start_new_session=True)
        try:
            lock = os.path.join(out, "sweep.lock")
            t0 = time.monotonic()
            while not (os.path.exists(lock) and read(lock)) and time.monotonic() - t0 < 60:
                time.sleep(0.05)
            self.assertIn("pid %d" % first.pid, read(lock))
            p = self.sweep(spec, out, "--engine", "local")
            self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
            self.assertIn("another sweep is working in this directory (pid %d" % first.pid, p.stderr)
            self.assertIsNone(first.poll(), "the first sweep ended before the second was tried")
        finally:
            os.killpg(first.pid, signal.SIGKILL)
            first.wait()

    def test_sbatch_options_are_checked_before_any_run(self):
        spec = self.write_spec("sb", "samples: {small: %s}\naxes: {root.seed_x: [0.5]}\n" % self.sample)
        out = os.path.join(self.tmp, "sb")
        for args, want in (
                (["--engine", "local", "--sbatch=--time=10"], "--sbatch --time=10: only with --engine slurm"),
                (["--engine", "slurm", "--sbatch=--array=1-3"], "--sbatch=--array=1-3: --array is set by the sweep"),
                (["--engine", "slurm", "--sbatch=--out=log"], "--output is set by the sweep itself"),
                (["--engine", "slurm", "--sbatch=-c4"], "--cpus-per-task is set by the sweep itself"),
                (["--engine", "slurm", "--sbatch=partition=short"], "not an sbatch option")):
            p = self.sweep(spec, out, *args)
            self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
            self.assertIn(want, p.stderr)
            self.assertFalse(os.path.exists(os.path.join(out, "runs")))

    def test_sbatch_options_go_to_both_jobs(self):
        sys.path.insert(0, os.path.join(REPO, "scripts"))
        from study import engines
        engines.check_sbatch_args(["--partition=short", "--time=00:30:00", "-Aplants", "--mem=2G", "--cpu-freq=low"])
        plan = {"sweep": "s", "repo": "/repo"}
        extra = ["--partition=short", "--time=00:30:00"]
        prep = engines.prepare_job(plan, "/out/slurm", "/out/slurm/prepare.sbatch", [1, 3], extra)
        tasks = engines.array_job(plan, "/out/slurm", "/out/slurm/run.sbatch", "0-2%2", extra, after="17")
        analysis = engines.analysis_job(plan, "/out/slurm", "/out/slurm/analyze.sbatch", extra, ["16", "18"])
        for args in (prep, tasks, analysis):
            self.assertEqual(args[4:6], extra)
        self.assertEqual(prep[prep.index("--array") + 1], "1,3")
        self.assertEqual(tasks[-1], "/out/slurm/run.sbatch")
        self.assertIn("--requeue", tasks)
        self.assertEqual(tasks[tasks.index("--array") + 1], "0-2%2")
        self.assertEqual(tasks[tasks.index("--dependency") + 1], "afterany:17")
        self.assertNotIn("--dependency", engines.array_job(plan, "/o", "/o/run.sbatch", "0", []))
        self.assertEqual(analysis[analysis.index("--dependency") + 1], "afterany:16:18")
    def test_time_limit_hint_from_the_longest_run_to_run(self):
        sys.path.insert(0, os.path.join(REPO, "scripts"))
        from study import estimate
        rows = [({"run_id": "a"}, "done", 1e5, 9000.0), ({"run_id": "b"}, "", 1e5, 1000.0),
                ({"run_id": "c"}, "failed 3 x", 1e5, 400.0), ({"run_id": "d"}, "", None, None)]
        # 3 x 1000 s + 120 s = 52 min, rounded up to 55; the done run does not count
        self.assertEqual(estimate.time_limit_hint(rows), ("00:55:00", "b", 1000.0))
        self.assertEqual(estimate.time_limit_hint([({"run_id": "b"}, "", 1e5, 3600.0)])[0], "03:05:00")
        self.assertIsNone(estimate.time_limit_hint(rows[:1] + rows[3:]))


if __name__ == "__main__":
    unittest.main()
