"""The bench's options (bench/run_bench.py parse_args): a value out of range or not a number
stops it before anything runs, with exit status 2 and a message naming the option, the value
given and what is allowed. No build or LAMMPS needed."""
import os
import subprocess
import sys
import tempfile
import unittest

import bench_modules

RUN_BENCH = os.path.join(bench_modules.BENCH, "run_bench.py")


def run(*args):
    out = tempfile.mkdtemp(prefix="rhizodem_bench_args_")
    r = subprocess.run([sys.executable, RUN_BENCH, "--out", out, *args],
                       capture_output=True, text=True, timeout=60)
    leftover = os.listdir(out)
    os.rmdir(out)
    return r, leftover


class BadOptions(unittest.TestCase):
    def check(self, args, *words):
        r, leftover = run(*args)
        self.assertEqual(r.returncode, 2, r.stderr)
        last = r.stderr.strip().splitlines()[-1]
        for w in words:
            self.assertIn(w, last)
        self.assertEqual(leftover, [], "nothing is written before the options are checked")

    def test_sizes_not_numbers(self):
        self.check(["--sizes", "1500,abc"], "--sizes", "'1500,abc'", "comma-separated integers")

    def test_a_size_too_small(self):
        self.check(["--sizes", "5,1500"], "--sizes", "'5,1500'", ">= 10")

    def test_reps_zero(self):
        self.check(["--reps", "0"], "--reps 0", ">= 1")

    def test_root_reps_negative(self):
        self.check(["--root-reps", "-2"], "--root-reps -2", ">= 1")

    def test_a_report_where_it_cannot_be_written(self):
        self.check(["--report", "/no/such/dir/P.md"], "--report /no/such/dir/P.md",
                   "a file name in an existing, writable directory")
        self.check(["--report", tempfile.gettempdir()], "--report " + tempfile.gettempdir())


if __name__ == "__main__":
    unittest.main()
