#!/usr/bin/python3
"""scripts/timestep_soils_doc.py on synthetic sweeps: a level that agrees is ok, one that shifts
⟨F⟩ by 30 % is bad, a failed run is listed with its diagnosis, samples pooled into one soil
are paired within each sample."""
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

SCRIPT = os.path.join(HERE, "..", "..", "scripts", "timestep_soils_doc.py")
SEEDS = [round(0.14 + 0.03 * k, 2) for k in range(25)]


class TimestepSoilsDocTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()
        self.sweep = os.path.join(self.tmp, "sweep")

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def add(self, sample, level, shift, rng, status="done", phase=7):
        """Per seed a series whose mean is the seed's own (shared by both levels, as a root
        start's; `phase` makes another sample's) times 1 + shift, plus noise."""
        for i, x in enumerate(SEEDS):
            base = 8.0 + 3.0 * np.sin(phase * i)
            f = np.abs(base * (1 + shift) + rng.normal(0, 0.3, 300))
            rid = "%s__safety%g__x%g" % (sample, level, x)
            write_run(self.sweep, rid, f, np.linspace(1e-4, 1e-2, 300),
                      status=status if i == 0 else "done",
                      meta={"sample": sample, "group": {"time.safety": level},
                            "overrides": {"time.safety": level, "root.seed_x": x,
                                          "root.max_depth": 0.01}})

    def run_doc(self, *extra):
        doc = os.path.join(self.tmp, "out.md")
        p = subprocess.run([sys.executable, SCRIPT, self.sweep, "--doc", doc] + list(extra),
                           capture_output=True, text=True)
        if not os.path.exists(doc):
            return p, ""
        with open(doc) as f:
            return p, f.read()

    def row(self, text, sample, level):
        return next(line for line in text.splitlines()
                    if line.startswith("| %s | " % sample) and " | %s | " % level in line)

    def test_an_agreeing_level_is_ok_and_a_shifted_one_bad(self):
        self.add("same", 0.1, 0.0, np.random.default_rng(1))
        self.add("same", 0.3, 0.0, np.random.default_rng(2))
        self.add("shifted", 0.1, 0.0, np.random.default_rng(3))
        self.add("shifted", 0.3, 0.3, np.random.default_rng(4))
        p, text = self.run_doc("--figure", os.path.join(self.tmp, "f.png"))
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("**ok**", self.row(text, "same", "0.3"))
        self.assertIn("**bad**", self.row(text, "shifted", "0.3"))
        self.assertIn("0.1 (reference)", self.row(text, "same", "0.1 (reference)"))
        self.assertIn("Verdicts: bad 1, ok 1 of 2 soil–level pairs.", text)
        self.assertTrue(os.path.getsize(os.path.join(self.tmp, "f.png")) > 0)

    def test_a_failed_run_is_listed_and_left_out_of_the_pairs(self):
        self.add("soil", 0.1, 0.0, np.random.default_rng(1))
        self.add("soil", 0.3, 0.0, np.random.default_rng(2), status="failed unstable run: at step 12")
        p, text = self.run_doc()
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("| soil__safety0.3__x0.14 | 0.3 | failed: unstable run: at step 12 |", text)
        self.assertIn("| soil | 0 | 0.3 | 24 |", self.row(text, "soil", "0.3"))
        self.assertIn("/24 |", self.row(text, "soil", "0.3"))

    def test_two_directories_are_read_as_one_and_a_run_in_both_is_refused(self):
        self.add("soil", 0.1, 0.0, np.random.default_rng(1))
        self.add("soil", 0.3, 0.0, np.random.default_rng(2))
        more = os.path.join(self.tmp, "more")
        for x in (0.9, 0.95):
            for level in (0.1, 0.3):
                write_run(more, "soil__safety%g__x%g" % (level, x), np.full(50, 8.0),
                          np.linspace(1e-4, 1e-2, 50),
                          meta={"sample": "soil", "overrides": {"time.safety": level, "root.seed_x": x}})
        doc = os.path.join(self.tmp, "out.md")
        p = subprocess.run([sys.executable, SCRIPT, self.sweep, more, "--doc", doc],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(doc) as f:
            self.assertIn("| soil | 0 | 0.3 | 27 |", f.read())
        p = subprocess.run([sys.executable, SCRIPT, self.sweep, self.sweep], capture_output=True,
                           text=True)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("sample soil, time.safety = 0.1, root.seed_x = 0.14 is run twice", p.stderr)

    def test_pooled_samples_make_one_soil_each_run_paired_in_its_own_sample(self):
        # Two preparations of one soil: the same seed positions meet other grains in each, so
        # a pair across samples would differ by up to 6 <m>g and the level would be bad.
        self.add("soil", 0.1, 0.0, np.random.default_rng(1))
        self.add("soil", 0.3, 0.0, np.random.default_rng(2))
        self.add("soil_p2", 0.1, 0.0, np.random.default_rng(3), phase=3)
        self.add("soil_p2", 0.3, 0.0, np.random.default_rng(4), phase=3)
        p, text = self.run_doc("--pool", "soil=soil,soil_p2")
        self.assertEqual(p.returncode, 0, p.stderr)
        row = self.row(text, "soil", "0.3")
        self.assertIn("| soil | 0 | 0.3 | 50 |", row)
        self.assertIn("**ok**", row)
        self.assertIn("/50 |", row)
        self.assertNotIn("| soil_p2 |", text)
        self.assertIn("Soils read as one from several samples", text)
        self.assertIn("soil: soil, soil_p2", text)
        self.assertIn("100 finished runs in 2 samples, 25 seed positions per sample", text)
        self.assertIn("--pool soil=soil,soil_p2", text)
        p, text = self.run_doc()  # unpooled: two soils of 25 pairs each
        self.assertIn("| soil_p2 | 0 | 0.3 | 25 |", self.row(text, "soil_p2", "0.3"))

    def test_a_bad_pool_is_refused_by_name(self):
        self.add("soil", 0.1, 0.0, np.random.default_rng(1))
        self.add("soil", 0.3, 0.0, np.random.default_rng(2))
        p, _ = self.run_doc("--pool", "soil=soil,soil_p9")
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("--pool names sample(s) soil_p9 with no finished run", p.stderr)
        p, _ = self.run_doc("--pool", "a=soil", "--pool", "b=soil")
        self.assertIn("sample soil is in two pools (a and b)", p.stderr)
        p, _ = self.run_doc("--pool", "soil")
        self.assertIn("allowed: SOIL=SAMPLE,SAMPLE", p.stderr)

    def test_a_sample_without_the_reference_level_is_refused(self):
        self.add("soil", 0.1, 0.0, np.random.default_rng(1))
        self.add("other", 0.3, 0.0, np.random.default_rng(2))
        p, _ = self.run_doc()
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("sample other has no finished run at time.safety = 0.1", p.stderr)


if __name__ == "__main__":
    unittest.main()
