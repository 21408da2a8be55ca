"""The bench report's verdict on issue 11's per-particle target (bench/report.py
perParticleVerdict): judged on the figure measured in one process when the run has it,
with a warning when the size-by-size figure is far from it, and no verdict without the
N=96000 bed. No build or LAMMPS needed."""
import unittest

import bench_modules

report = bench_modules.load("report")


def scaling(ratio, n_large=96000):
    return {"n_small": 1500, "n_large": n_large, "rhizodem": ratio, "lammps": 1.3}


def in_process(ratio):
    return {"n_small": 1500, "n_large": 96000, "rhizodem": ratio}


class Verdict(unittest.TestCase):
    def test_the_one_process_figure_decides(self):
        for size_by_size, one_process, word in ((1.01, 1.22, "not met"), (1.20, 1.12, "; met"),
                                                (1.14, 1.16, "not met"), (1.16, 1.15, "; met")):
            with self.subTest(size_by_size=size_by_size, one_process=one_process):
                text = report.perParticleVerdict(scaling(size_by_size), in_process(one_process), 1.15)
                self.assertIn(f"{one_process:.2f} in one process", text)
                self.assertIn(word, text)

    def test_far_apart_figures_are_flagged(self):
        self.assertIn("different spells", report.perParticleVerdict(scaling(1.01), in_process(1.22), 1.15))
        self.assertNotIn("different spells", report.perParticleVerdict(scaling(1.20), in_process(1.22), 1.15))

    def test_without_the_one_process_figure_the_size_by_size_one_decides(self):
        self.assertIn("not met", report.perParticleVerdict(scaling(1.30), None, 1.15))
        self.assertIn("; met", report.perParticleVerdict(scaling(1.10), None, 1.15))

    def test_no_verdict_without_the_large_bed(self):
        text = report.perParticleVerdict(scaling(1.05, n_large=24000), in_process(1.0), 1.15)
        self.assertIn("which this run does not have", text)
        self.assertNotIn("met", text)


if __name__ == "__main__":
    unittest.main()
