#!/usr/bin/python3
"""<F>(K_b) fit (scripts/study/kb_fit.py) on points made from known F0, H, a'."""
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))

from study import kb_fit  # noqa: E402

F0, H, A = 6.0, 42.0, 1.3          # <m>g, <m>g, 1/(N m)
KB = np.array([0.05, 0.1, 0.2, 0.4, 0.8, 1.5, 3.0, 6.0])
SEEDS, NOISE = 5, 0.08              # runs per K_b, relative run-to-run std of <F>


def sweep(seed, seeds=SEEDS):
    """Per K_b: mean and std over `seeds` runs whose <F> scatters around the model."""
    rng = np.random.default_rng(seed)
    runs = kb_fit.mean_force_model(KB, F0, H, A)[:, None] * (1 + NOISE * rng.standard_normal((len(KB), seeds)))
    return runs.mean(axis=1), runs.std(axis=1, ddof=1), np.full(len(KB), SEEDS)


class FitTest(unittest.TestCase):
    def test_recovers_the_parameters_within_their_errors(self):
        m, s, n = sweep(3)
        fit = kb_fit.fit_kb(KB, m, s, n)
        self.assertTrue(fit["weighted"])
        self.assertEqual(fit["dof"], len(KB) - 3)
        for name, true in (("F0", F0), ("H", H), ("a_prime", A)):
            self.assertLess(abs(fit[name] - true), 3 * fit[name + "_err"], name)
        self.assertLess(fit["H_err"], 3.0)  # informative error bars

    def test_error_bars_cover_the_truth_about_68_percent_of_the_time(self):
        inside, trials = 0, 60
        for seed in range(trials):
            m, s, n = sweep(1000 + seed)
            fit = kb_fit.fit_kb(KB, m, s, n)
            inside += abs(fit["H"] - H) < fit["H_err"]
        self.assertGreater(inside / trials, 0.45)
        self.assertLess(inside / trials, 0.9)

    def test_three_seeds_keep_honest_error_bars(self):
        # per-point stds of 3 seeds are noisy; the pooled sigma keeps the coverage near 68 %
        inside, trials = 0, 60
        for seed in range(trials):
            fit = kb_fit.fit_kb(KB, *sweep(2000 + seed, seeds=3))
            inside += abs(fit["H"] - H) < fit["H_err"]
        self.assertGreater(inside / trials, 0.5)

    def test_pooled_sigma(self):
        sig = kb_fit.pooled_sigma(np.array([10.0, 20.0]), np.array([1.0, 4.0]), np.array([2, 4]))
        rel = np.sqrt((1 * 0.1 ** 2 + 3 * 0.2 ** 2) / 4)
        np.testing.assert_allclose(sig, [rel * 10 / np.sqrt(2), rel * 20 / 2])
        self.assertIsNone(kb_fit.pooled_sigma(np.ones(3), np.zeros(3), np.ones(3)))

    def test_a_wrong_plateau_is_excluded(self):
        m, s, n = sweep(5)
        fit = kb_fit.fit_kb(KB, m, s, n)
        self.assertGreater(abs(fit["H"] - 1.3 * H), 3 * fit["H_err"])

    def test_three_kb_values_with_the_penetrometer_hardness(self):
        # A soil series' few K_b per sample: H fixed at the penetrometer's, F0 and a' fitted.
        idx = [1, 3, 5]
        inside = 0
        for seed in range(40):
            m, s, n = sweep(500 + seed)
            fit = kb_fit.fit_kb(KB[idx], m[idx], s[idx], n[idx], 3, (H, 0.5))
            self.assertTrue(fit["H_fixed"])
            self.assertEqual((fit["H"], fit["dof"]), (H, 1))
            inside += abs(fit["F0"] - F0) < 3 * fit["F0_err"] and abs(fit["a_prime"] - A) < 3 * fit["a_prime_err"]
        self.assertGreaterEqual(inside, 34)
        m, s, n = sweep(7)
        wrong = kb_fit.fit_kb(KB[idx], m[idx], s[idx], n[idx], 3, (0.5 * H, 0.5))
        self.assertGreater(wrong["chi2"], 20.0)  # a wrong H does not fit (chi2 on 1 dof)
        self.assertIn("need at least 3", kb_fit.fit_kb(KB[:2], m[:2], s[:2], n[:2], 3, (H, 0.5))["note"])

    def test_too_few_points_say_so(self):
        m, s, n = sweep(3)
        fit = kb_fit.fit_kb(KB[:3], m[:3], s[:3], n[:3])
        self.assertIn("too few", fit["note"])
        self.assertNotIn("H", fit)

    def test_single_seed_points_give_an_unweighted_fit(self):
        m, _, _ = sweep(4)
        fit = kb_fit.fit_kb(KB, m, np.zeros(len(KB)), np.ones(len(KB)))
        self.assertFalse(fit["weighted"])
        self.assertIn("no seed spread", fit["weighting"])
        self.assertLess(abs(fit["H"] - H), 4 * fit["H_err"])


class Fake:
    def __init__(self, run_id, kind, kb, mean, gap=0.86, sample="ref"):
        self.run_id, self.kind, self.sample = run_id, kind, sample
        self.group = {"root.kb": kb, "root.gap_ratio": gap} if kind == "grow" else {"root.gap_ratio": gap}
        self.overrides = dict(self.group)
        self.stats = {"mean_mg": mean}

    def value(self, key):
        return self.group.get(key)


class Series:
    mg, mean_d = 2e-4, 3.1e-3


class StudyTest(unittest.TestCase):
    def test_points_over_seeds_and_the_penetrometer_hardness(self):
        grow = [Fake("g%d" % i, "grow", kb, v) for i, (kb, v) in
                enumerate([(0.1, 10), (0.1, 12), (1.0, 30), (1.0, 34), (1.0, 32)])]
        pen = [Fake("p1", "penetrometer", None, 40), Fake("p2", "penetrometer", None, 44),
               Fake("p3", "penetrometer", None, 99, gap=1.54)]
        for r in grow + pen:
            r.series = Series()
        curves = kb_fit.kb_study(grow, pen)
        self.assertEqual(len(curves), 1)
        c = curves[("ref", (("root.gap_ratio", 0.86),))]
        self.assertEqual([(p["kb"], p["n"]) for p in c["points"]], [(0.1, 2), (1.0, 3)])
        self.assertAlmostEqual(c["points"][1]["mean_mg"], 32.0)
        self.assertAlmostEqual(c["points"][1]["std_mg"], 2.0)
        rel = np.sqrt((1 * (np.sqrt(2) / 11) ** 2 + 2 * (2 / 32) ** 2) / 3)
        self.assertAlmostEqual(c["points"][1]["sigma_mg"], rel * 32 / np.sqrt(3))
        self.assertEqual(c["H_measured"]["runs"], ["p1", "p2"])
        self.assertAlmostEqual(c["H_measured"]["H_mg"], 42.0)
        self.assertAlmostEqual(c["H_measured"]["H_std_mg"], np.sqrt(8.0))
        self.assertIn("too few", c["fit"]["note"])


if __name__ == "__main__":
    unittest.main()
