#!/usr/bin/python3
"""scripts/prep_safety_doc.py on the 200-disk sample scene (real preparations, about a second),
scripts/fast_root_beds.py on two beds (real runs, about a second), and the refusals of
scripts/prep_safety_doc.py, scripts/fast_root_beds.py, scripts/hard_cases_safety.py and
scripts/hard_case_levels.py."""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.join(HERE, "..", "..", "scripts")
sys.path.insert(0, SCRIPTS)
PREP = os.path.join(SCRIPTS, "prep_safety_doc.py")
HARD = os.path.join(SCRIPTS, "hard_cases_safety.py")
FAST = os.path.join(SCRIPTS, "fast_root_beds.py")
LEVELS = os.path.join(SCRIPTS, "hard_case_levels.py")


def run(*args):
    return subprocess.run([sys.executable] + list(args), capture_output=True, text=True)


class PrepSafetyDocTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.tmp)

    @unittest.skipUnless(os.access(os.environ.get("RHIZODEM_CLI", ""), os.X_OK), "needs RHIZODEM_CLI")
    def test_two_levels_of_the_small_sample_are_compared_seed_by_seed(self):
        doc = os.path.join(self.tmp, "prep.md")
        p = run(PREP, "--scenes", "config/small_sample.yaml", "--seeds", "1:3", "-o", self.tmp,
                "--jobs", "1", "--doc", doc)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(doc) as f:
            text = f.read()
        self.assertIn("Size: 6 samples prepared, 1 scenes × 2 levels × 3 particle seeds", text)
        self.assertIn("| 0.1 (finest) | 3/3 |", text)
        row = next(line for line in text.splitlines() if line.startswith("| 0.3 | ") and "**" in line)
        self.assertRegex(row, r"\*\*(within the spread|open|differs)\*\*")
        steps = [float(m) for m in re.findall(r"^\| 0\.[13][^|]* \| ([0-9.e+]+) \|", text, re.M)]
        self.assertEqual(len(steps), 2)
        self.assertGreater(steps[0] / steps[1], 2.0)  # 3x the step: fewer steps to rest
        # a second call reuses the samples
        p = run(PREP, "--scenes", "config/small_sample.yaml", "--seeds", "1:3", "-o", self.tmp,
                "--jobs", "1", "--doc", doc)
        self.assertEqual(p.returncode, 0, p.stderr)

    def test_bad_arguments_are_refused_by_name(self):
        for args, want in ((["--levels", "0.1"], "--levels '0.1': need at least two levels"),
                           (["--levels", "0.1,2"], "each in (0, 1]"),
                           (["--seeds", "x"], "--seeds 'x': FIRST:LAST or a comma list"),
                           (["--scenes", "config/nope.yaml"], "--scenes: config/nope.yaml does not exist")):
            p = run(PREP, "-o", self.tmp, *args)
            self.assertNotEqual(p.returncode, 0)
            self.assertIn(want, p.stderr)


class FastRootBedsTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.tmp)

    @unittest.skipUnless(os.access(os.environ.get("RHIZODEM_CLI", ""), os.X_OK), "needs RHIZODEM_CLI")
    def test_two_beds_at_two_levels_end_at_the_depth_or_on_the_guard(self):
        doc = os.path.join(self.tmp, "fast.md")
        p = run(FAST, "--levels", "0.3,0.4", "--seeds", "1:2", "--rates", "2", "-o", self.tmp,
                "--doc", doc)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(doc) as f:
            text = f.read()
        self.assertIn("2 beds × 2 preparation levels × 1 rates × 2 run levels = 8 runs", text)
        rows = re.findall(r"^\| 2 \| 0\.[34] \| 0\.[34] \| (\d+) \| (\d+)", text, re.M)
        self.assertEqual(len(rows), 4)
        self.assertTrue(all(int(a) + int(b) == 2 for a, b in rows), rows)  # no failed run
        # the growth's cap sets δt at 2 m/s: at 0.3 and 0.4 one sub-step each, the same bits
        self.assertIn("| 0.3, 0.4 | 4 | 4 | 4 |", text)

    def test_bad_arguments_are_refused_by_name(self):
        for args, want in ((["--levels", "0.3,1.5"], "--levels '0.3,1.5': need at least one level, each in (0, 1]"),
                           (["--rates", "20"], "--rates '20': need at least one rate, each in (0, 10]"),
                           (["--seeds", "a:b"], "--seeds 'a:b': FIRST:LAST or a comma list")):
            p = run(FAST, "-o", self.tmp, *args)
            self.assertNotEqual(p.returncode, 0)
            self.assertIn(want, p.stderr)


class HardCasesSafetyTest(unittest.TestCase):
    def test_the_default_is_read_from_the_header(self):
        import hard_cases_safety
        with open(os.path.join(hard_cases_safety.REPO, hard_cases_safety.HEADER)) as f:
            want = float(re.search(r"double safety = ([0-9.]+);", f.read()).group(1))
        self.assertEqual(hard_cases_safety.repo_default(), want)

    def test_a_safety_out_of_range_is_refused(self):
        p = run(HARD, "--safety", "0")
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("--safety 0 is out of range (0, 1]", p.stderr)

    def test_levels_are_refused_by_name(self):
        for levels, want in (("0.3", "--levels '0.3': need at least two levels, each in (0, 1]"),
                             ("0.1,1.5", "--levels '0.1,1.5': need at least two levels"),
                             ("a,b", "--levels 'a,b': not a comma list of numbers")):
            p = run(LEVELS, "--levels", levels)
            self.assertNotEqual(p.returncode, 0)
            self.assertIn(want, p.stderr)


if __name__ == "__main__":
    unittest.main()
