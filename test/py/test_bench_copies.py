"""The bench's control in one process (bench/scaling.py copies_sample, scaling_in_process):
copies of the smallest bed at the largest N are stepped with the beds by bench-ab, and the
report parts the per-particle cost ratio into the larger data (copies ÷ small bed) and the
larger bed's own work (real bed ÷ copies). Runs the built rhizodem_cli on a small lattice;
no LAMMPS needed."""
import os
import shutil
import tempfile
import unittest

import bench_modules

run_bench = bench_modules.load("run_bench")
report = run_bench.report_md  # bench/report.py, as run_bench loaded it
runner, scaling = run_bench.runner, run_bench.scaling

REPO = bench_modules.REPO
CLI = os.environ.get("RHIZODEM_CLI") or os.path.join(REPO, ".ws/devel/lib/rhizodem/rhizodem_cli")
R = 1.0e-3


def write_lattice(path, columns, rows, x0=0.0):
    """Columns of disks of radius R, 0.2 R apart side by side, each pressing on the one below
    (lines `x y theta r`, as the bench's lattice files): columns × (rows − 1) touching pairs."""
    with open(path, "a") as f:
        for r in range(rows):
            for c in range(columns):
                f.write(f"{x0 + (2.2 * c + 1.1) * R!r} {(2 * r + 1) * R * (1 - 1e-4)!r} 0.0 {R!r}\n")


class CopiesInOneProcess(unittest.TestCase):
    def setUp(self):
        self.out = tempfile.mkdtemp(prefix="rhizodem_copies_")
        os.makedirs(os.path.join(self.out, "logs"))

    def tearDown(self):
        shutil.rmtree(self.out, ignore_errors=True)

    def test_the_copies_are_stepped_with_the_beds(self):
        cols, rows, w = 6, 5, 6 * 2.2 * R
        small = os.path.join(self.out, "small.txt")
        write_lattice(small, cols, rows)
        tile = os.path.join(self.out, "tile60_from30.txt")
        for c in range(2):
            write_lattice(tile, cols, rows, x0=c * w)
        code, _ = runner.run_streaming(
            [CLI, "bench-run", "--scene", runner.FULL_SCENE, "--lattice", small, "--width",
             repr(w), "--steps", "0", "--save", os.path.join(self.out, "bed30.sample")],
            os.path.join(self.out, "logs", "bed.log"), "")
        self.assertEqual(code, 0)
        control = {"copies": 2, "from_n": 30, "tile_file": tile, "tile_width": 2 * w}
        sample = scaling.copies_sample(CLI, control, 60, self.out)
        self.assertTrue(sample.endswith(":strips"))
        self.assertTrue(os.path.isfile(sample[:-len(":strips")]))
        ip = scaling.scaling_in_process(CLI, [30], self.out, 3000, 2, (sample, control))
        c = ip["copies"]
        self.assertEqual((c["n"], c["copies"], c["from_n"]), (60, 2, 30))
        self.assertGreater(c["ns"], 0)
        # The same columns, so the same contacts per disk (none across the seam).
        self.assertEqual(ip["z"]["30"], 2 * cols * (rows - 1) / 30)
        self.assertEqual(c["z"], ip["z"]["30"])
        self.assertAlmostEqual(c["over_small"] * c["bed_over_copies"], ip["rhizodem"], places=12)

    def test_a_missing_lattice_stops_the_bench_with_its_log(self):
        control = {"copies": 2, "from_n": 30, "tile_file": os.path.join(self.out, "none.txt"),
                   "tile_width": 0.01}
        with self.assertRaises(SystemExit) as e:
            scaling.copies_sample(CLI, control, 60, self.out)
        self.assertIn("copies_sample_60.log", str(e.exception))


def in_process():
    return {"sizes": [1500, 96000], "work": 4.8e6, "rounds": 25, "n_small": 1500,
            "n_large": 96000, "ns": {"1500": 10.0, "96000": 12.3}, "z": {"1500": 3.44, "96000": 3.72},
            "rhizodem": 1.23,
            "copies": {"n": 96000, "copies": 64, "from_n": 1500, "ns": 11.2, "z": 3.37,
                       "over_small": 1.12, "bed_over_copies": 12.3 / 11.2}}


class Report(unittest.TestCase):
    def test_the_ratio_is_parted_in_two(self):
        text = report.copiesInProcess(in_process())
        for part in ("64 copies of the N=1500", "11.20 ns", "1.12× the small bed", "1.10× the copies",
                     "Z 3.37 against 3.44", "1.12 × 1.10 = 1.23"):
            self.assertIn(part, text)

    def test_the_result_lines_name_the_copies(self):
        R = {"scaling": {}, "scaling_in_process": in_process(), "meta": {"sizes": []}}
        lines = report.resultLines(R)
        self.assertIn("per_particle_cost_ratio_in_process N=96000/1500 1.23", lines)
        self.assertIn("per_particle_cost_ratio_copies_in_process N=96000/1500 1.12", lines)
        del R["scaling_in_process"]["copies"]
        self.assertFalse(any("copies" in l for l in report.resultLines(R)))

    def test_results_without_the_beds_counts_say_so(self):
        ip = in_process()
        del ip["z"]  # results.json of a bench from before the counts
        text = report.copiesInProcess(ip)
        self.assertIn("against – in the N=1500 bed and – in the N=96000 bed", text)


if __name__ == "__main__":
    unittest.main()
