#!/usr/bin/python3
"""Force-pdf fit (scripts/study/pdf_fit.py) on series drawn from the model's pdf."""
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))

from study import pdf_fit  # noqa: E402

ALPHA = 0.4
BETA = float(np.sqrt(0.6 * 1.6))


def runs_of(alpha, beta, n_runs=10, n=12000, seed=7, scale=30.0):
    """n_runs synthetic runs of F = scale * x, x from the model pdf; each run its own scale."""
    rng = np.random.default_rng(seed)
    return [scale * (1 + 0.2 * i) * pdf_fit.sample_model(alpha, beta, n, rng) for i in range(n_runs)]


class SamplerTest(unittest.TestCase):
    def test_model_pdf_is_normalized_and_has_mean_one(self):
        x = np.linspace(1e-6, 60, 600001)
        p = pdf_fit.model_pdf(x, ALPHA, BETA)
        self.assertAlmostEqual(np.trapz(p, x), 1.0, places=2)
        self.assertAlmostEqual(np.trapz(x * p, x), 1.0, places=2)

    def test_inverse_cdf_draws_follow_the_pdf(self):
        x = pdf_fit.sample_model(ALPHA, BETA, 200000, np.random.default_rng(1))
        k = pdf_fit.model_k(ALPHA, BETA)
        self.assertAlmostEqual(np.mean(x < 1), k / (1 - ALPHA), delta=0.005)
        self.assertAlmostEqual(np.mean(x < 0.1), k * 0.1 ** (1 - ALPHA) / (1 - ALPHA), delta=0.004)
        self.assertAlmostEqual(np.mean(x > 3), k * np.exp(-2 * BETA) / BETA, delta=0.003)
        self.assertAlmostEqual(np.mean(x), 1.0, delta=0.01)


class FitTest(unittest.TestCase):
    def test_recovers_alpha_and_beta_within_error_bars(self):
        fit = pdf_fit.fit_group(runs_of(ALPHA, BETA), n_boot=300)
        self.assertEqual(fit["runs"], 10)
        self.assertEqual(fit["resampled"], "runs")
        self.assertLess(abs(fit["alpha"] - ALPHA), 3 * fit["alpha_err"])
        self.assertLess(abs(fit["beta"] - BETA), 3 * fit["beta_err"])
        # the error bars are informative, not inflated
        self.assertLess(fit["alpha_err"], 0.03)
        self.assertLess(fit["beta_err"], 0.03)
        self.assertNotEqual(fit["verdict"], "inconsistent")  # a 3-sigma criterion, as for alpha, beta
        self.assertLess(abs(fit["beta_pred"] - BETA), 3 * fit["beta_pred_err"])

    def test_a_wrong_alpha_is_rejected(self):
        # data made with alpha = 0: the fit must be far (> 5 sigma) from the claimed 0.4
        fit = pdf_fit.fit_group(runs_of(0.0, np.sqrt(2.0)), n_boot=300)
        self.assertLess(abs(fit["alpha"] - 0.0), 3 * fit["alpha_err"])
        self.assertGreater(abs(fit["alpha"] - ALPHA), 5 * fit["alpha_err"])
        # and data made with alpha = 0.4 is far from a claimed 0.6
        good = pdf_fit.fit_group(runs_of(ALPHA, BETA, seed=11), n_boot=300)
        self.assertGreater(abs(good["alpha"] - 0.6), 5 * good["alpha_err"])

    def test_beta_off_the_prediction_is_flagged(self):
        fit = pdf_fit.fit_group(runs_of(ALPHA, 2.0), n_boot=300)
        self.assertEqual(fit["verdict"], "inconsistent")
        self.assertGreater(abs(fit["z"]), 3)

    def test_error_bars_match_the_spread_of_repeated_sweeps(self):
        alphas, errs = [], []
        for seed in range(12):
            fit = pdf_fit.fit_group(runs_of(ALPHA, BETA, n_runs=5, n=3000, seed=100 + seed), n_boot=200)
            alphas.append(fit["alpha"])
            errs.append(fit["alpha_err"])
        ratio = np.std(alphas, ddof=1) / np.mean(errs)
        self.assertGreater(ratio, 0.5)
        self.assertLess(ratio, 2.0)

    def test_zero_force_records_are_counted_and_left_out(self):
        runs = runs_of(ALPHA, BETA)
        plain = pdf_fit.fit_group(runs, n_boot=100)
        # a quarter of zeros (no contact): every run's mean drops to 3/4, x scales by 4/3;
        # a power law is scale-free, so alpha is unchanged below the new mean
        with_zeros = [np.concatenate([f, np.zeros(len(f) // 3)]) for f in runs]
        fit = pdf_fit.fit_group(with_zeros, n_boot=100)
        self.assertLess(abs(fit["alpha"] - ALPHA), 3 * fit["alpha_err"])
        self.assertAlmostEqual(fit["zero_fraction"], 0.25, delta=0.001)
        self.assertGreaterEqual(fit["below_cutoff_fraction"], fit["zero_fraction"])
        self.assertEqual(fit["fit_records_high"] + fit["fit_records_low"]
                         + round(fit["below_cutoff_fraction"] * fit["records"]), fit["records"])
        self.assertEqual(plain["zero_fraction"], 0.0)

    def test_fitted_pieces_follow_the_model_where_it_holds(self):
        fit = pdf_fit.fit_group(runs_of(ALPHA, BETA), n_boot=50)
        x = np.array([0.1, 0.5, 0.99, 1.0, 2.0, 5.0])
        np.testing.assert_allclose(pdf_fit.fitted_pdf(x, fit), pdf_fit.model_pdf(x, ALPHA, BETA), rtol=0.05)
        self.assertTrue(np.isnan(pdf_fit.fitted_pdf([0.01], fit)[0]))

    def test_two_runs_give_no_verdict(self):
        fit = pdf_fit.fit_group(runs_of(ALPHA, BETA, n_runs=2), n_boot=100)
        self.assertIn("undecided", fit["verdict"])

    def test_a_single_run_is_resampled_in_blocks(self):
        fit = pdf_fit.fit_group(runs_of(ALPHA, BETA, n_runs=1, n=40000), n_boot=200)
        self.assertIn("blocks", fit["resampled"])
        self.assertLess(abs(fit["alpha"] - ALPHA), 3 * fit["alpha_err"])

    def test_a_group_without_records_above_the_mean_says_so(self):
        fit = pdf_fit.fit_group([np.array([0.0, 0.0, 1.0])], n_boot=50)
        self.assertIn("note", fit)
        fit = pdf_fit.fit_group([np.zeros(10)], n_boot=50)
        self.assertIn("no run", fit["note"])


if __name__ == "__main__":
    unittest.main()
