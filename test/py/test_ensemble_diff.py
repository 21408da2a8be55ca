#!/usr/bin/python3
"""scripts/ensemble_diff.py on synthetic sweeps with a known difference between builds."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from test_analysis_runs_io import write_run  # noqa: E402

SCRIPT = os.path.join(HERE, "..", "..", "scripts", "ensemble_diff.py")
SEEDS = (0.3, 0.4, 0.5, 0.6, 0.7, 0.35, 0.45, 0.55)


class EnsembleDiffTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def sweep(self, name, shift, rng, skip=()):
        """One ensemble: per seed a series whose mean is the seed's level (shared by both
        builds, as a chaotic run's sample) plus noise, plus `shift` for this build."""
        root = os.path.join(self.tmp, name)
        for i, x in enumerate(SEEDS):
            if x in skip:
                continue
            level = 10.0 + 4.0 * np.sin(7 * i)
            f = np.abs(level + shift + rng.normal(0, 0.5, 400))
            write_run(root, "ref__x%g" % x, f, np.linspace(1e-4, 1e-2, 400),
                      meta={"overrides": {"root.seed_x": x}, "group": {}})
        return root

    def run_diff(self, a, b):
        doc = os.path.join(self.tmp, "out.md")
        p = subprocess.run([sys.executable, SCRIPT, a, b, "--doc", doc, "--title", "T"],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(doc) as f:
            return f.read()

    def test_no_change_agrees(self):
        a = self.sweep("a", 0.0, np.random.default_rng(1))
        b = self.sweep("b", 0.0, np.random.default_rng(2))
        text = self.run_diff(a, b)
        self.assertIn("the ensembles agree", text)
        self.assertIn("8 runs in each ensemble", text)

    def test_a_shift_is_found(self):
        a = self.sweep("a", 0.0, np.random.default_rng(1))
        b = self.sweep("b", 3.0, np.random.default_rng(2))
        text = self.run_diff(a, b)
        self.assertIn("the ensembles DIFFER", text)
        paired = float(text.split("(Welch), ")[1].split(" ±")[0])
        self.assertAlmostEqual(paired, 3.0, delta=0.3)

    def test_runs_done_in_one_only_are_left_out(self):
        a = self.sweep("a", 0.0, np.random.default_rng(1), skip=(0.7,))
        b = self.sweep("b", 0.0, np.random.default_rng(2))
        text = self.run_diff(a, b)
        self.assertIn("7 runs in each ensemble", text)
        self.assertIn("left out (done in one directory only): ref__x0.7", text)

    def test_not_a_sweep_is_refused(self):
        p = subprocess.run([sys.executable, SCRIPT, self.tmp, self.tmp], capture_output=True, text=True)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("has no runs/ directory", p.stderr)


if __name__ == "__main__":
    unittest.main()
