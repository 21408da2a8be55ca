"""sweep --graph: each run through experiment.launch on its own loopback master, judged by
bag_report.py; a run that fails (its seed in a side wall of its sample) fails with the node's
diagnosis; keys the launch file does not
expose are refused."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import yaml

REPO = os.environ.get("RHIZODEM_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
SWEEP = os.path.join(REPO, "scripts", "sweep.py")
CLI = os.environ.get("RHIZODEM_CLI") or os.path.join(REPO, ".ws/devel/lib/rhizodem/rhizodem_cli")


class SweepGraphTest(unittest.TestCase):
    def setUp(self):
        self.assertTrue(os.access(CLI, os.X_OK), "rhizodem_cli not built at %s" % CLI)
        self.tmp = tempfile.mkdtemp(prefix="test_sweep_graph-")
        self.env = dict(os.environ, RHIZODEM_CLI=CLI, RHIZODEM_SOURCE_DIR=REPO)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def spec(self, axes, samples="{small: {prepare: config/small_sample.yaml}}"):
        path = os.path.join(self.tmp, "spec.yaml")
        with open(path, "w") as f:
            f.write("sweep: g\nscene: config/grow_default.yaml\nsamples: %s\n"
                    "set: {root.max_depth: 0.002}\naxes: %s\n" % (samples, axes))
        return path

    def test_graph_runs_and_a_failing_run(self):
        out = os.path.join(self.tmp, "out")
        samples = ("{small: {prepare: config/small_sample.yaml}, walled: {prepare: "
                   "config/small_sample.yaml, set: {root.seed_x: 0.001}}}")
        p = subprocess.run([sys.executable, SWEEP, self.spec("{root.gap_ratio: [1.54]}", samples), "-o", out,
                            "--graph", "--engine", "local", "--jobs", "2"],
                           env=self.env, capture_output=True, text=True, timeout=300)
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        good = os.path.join(out, "runs", "small__s1.54")
        with open(os.path.join(good, "status")) as f:
            self.assertEqual(f.read().strip(), "done")
        self.assertTrue(os.path.getsize(os.path.join(good, "run.bag")) > 0)
        with open(os.path.join(good, "log.txt")) as f:
            log = f.read()
        self.assertIn("roslaunch -p", log)
        self.assertIn("bag_report.py", log)
        # bag_report --csv into a folder it cannot make: said, after the summary, not a traceback.
        a_file = os.path.join(self.tmp, "a_file")
        with open(a_file, "w") as f:
            f.write("x\n")
        r = subprocess.run([sys.executable, os.path.join(REPO, "scripts", "bag_report.py"),
                            os.path.join(good, "run.bag"), "--csv", os.path.join(a_file, "csv")],
                           env=self.env, capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("bag_report: error: --csv %s: cannot write %s (Not a directory)" % (
            os.path.join(a_file, "csv"), os.path.join(a_file, "csv", "cap_force.csv")), r.stderr)
        self.assertNotIn("Traceback", r.stderr)
        with open(os.path.join(good, "run.yaml")) as f:
            self.assertEqual(yaml.safe_load(f)["engine"], "graph")
        with open(os.path.join(out, "runs", "walled__s1.54", "status")) as f:
            st = f.read().strip()
        self.assertTrue(st.startswith("failed "), st)
        self.assertIn("root.seed_x = 0.001 puts the seed (radius 0.0005 m) into a side wall", st)
        self.assertNotIn("\x1b[", st)
        # The same point as a batch run: the analysis reads its CSV and the graph's bag alike,
        # to the last bit (the bag's forces are divided by the summary's <m>g, written in full).
        batch = os.path.join(self.tmp, "batch")
        p = subprocess.run([sys.executable, SWEEP, self.spec("{root.gap_ratio: [1.54]}"), "-o", batch,
                            "--engine", "local", "--jobs", "1"],
                           env=self.env, capture_output=True, text=True, timeout=300)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        from study import runs_io
        series = {}
        for d in (out, batch):
            runs, _ = runs_io.discover(d)
            run = [r for r in runs if r.run_id == "small__s1.54"][0]
            series[d] = runs_io.load_series(run)
        g, c = series[out], series[batch]
        self.assertEqual((g.source.endswith("run.bag"), c.source.endswith("cap_force.csv")), (True, True))
        self.assertEqual(g.mg, c.mg)
        self.assertEqual(list(g.force_mg), list(c.force_mg))

    def test_keys_the_launch_file_does_not_take(self):
        p = subprocess.run([sys.executable, SWEEP, self.spec("{root.kb_ratio: [10, 100]}"), "-o",
                            os.path.join(self.tmp, "out"), "--graph"],
                           env=self.env, capture_output=True, text=True, timeout=60)
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("root.kb_ratio cannot be swept through the node graph", p.stderr)


if __name__ == "__main__":
    unittest.main()
