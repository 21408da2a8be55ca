#!/usr/bin/python3
"""Scaling collapse (scripts/study/collapse.py): samples of different H and <d> made from one curve."""
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))

from study import collapse  # noqa: E402

A, F0_H = 0.02, 0.18
KB = np.array([0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 4.0, 8.0])
# (name, H in <m>g, <m>g in N, <d> in m): <m>g of 2600 kg/m3 disks per unit thickness;
# H <d> spans a factor of ~40, so a X covers the rise and the plateau
SAMPLES = [("fine", 30.0, 0.051, 1.6e-3), ("reference", 45.0, 0.19, 3.1e-3),
           ("coarse", 60.0, 0.35, 4.2e-3)]
REL_NOISE = 0.02


def make(seed, a=A, f0=F0_H, samples=SAMPLES):
    rng = np.random.default_rng(seed)
    out = []
    for name, h_mg, mg, d in samples:
        x = KB / (h_mg * mg * d)
        sem = REL_NOISE * h_mg * np.ones(len(KB))
        mean = h_mg * collapse.collapse_model(x, a, f0) + sem * rng.standard_normal(len(KB))
        out.append(collapse.sample_points(name, KB, mean, sem, h_mg, mg, d, "test"))
    return out


class CollapseTest(unittest.TestCase):
    def test_coordinates(self):
        s = make(1)[1]
        self.assertAlmostEqual(s["x"][4], 1.0 / (45.0 * 0.19 * 3.1e-3))
        self.assertAlmostEqual(np.max(np.abs(s["sigma"] - REL_NOISE)), 0.0)

    def test_recovers_a_and_f0_over_h_from_three_samples(self):
        fit = collapse.fit_collapse(make(2))
        self.assertEqual(fit["points"], 3 * len(KB))
        self.assertEqual(fit["dof"], 3 * len(KB) - 2)
        self.assertLess(abs(fit["a"] - A), 3 * fit["a_err"])
        self.assertLess(abs(fit["F0_over_H"] - F0_H), 3 * fit["F0_over_H_err"])
        self.assertLess(fit["a_err"], 0.1 * A)
        self.assertLess(fit["chi2"] / fit["dof"], 2.0)
        self.assertEqual([r["sample"] for r in fit["residuals"]], ["fine", "reference", "coarse"])
        for r in fit["residuals"]:
            self.assertLess(r["rms_residual"], 3 * REL_NOISE)
            self.assertLess(r["chi2"], 25)

    def test_a_sample_off_the_curve_shows_in_its_residual(self):
        good = make(3)
        off = make(4, a=A / 4, samples=[("off", 50.0, 0.19, 3.1e-3)])
        fit = collapse.fit_collapse(good + off)
        res = {r["sample"]: r for r in fit["residuals"]}
        # the slow sample lies below the common curve and dominates the misfit
        self.assertLess(res["off"]["mean_residual"], -5 * REL_NOISE)
        for n in ("fine", "reference", "coarse"):
            self.assertGreater(res["off"]["rms_residual"], 2 * res[n]["rms_residual"])
            self.assertGreater(res["off"]["chi2"], 5 * res[n]["chi2"])
        self.assertGreater(fit["chi2"] / fit["dof"], 5.0)

    def test_the_error_of_h_is_carried_by_the_second_fit(self):
        """Each sample's points scaled together by an error of its H (8 % here, known): the fit
        without it sees far more than its errors allow; with it, chi2/dof near 1 and the claim of
        one curve holds (p >= 0.05). A sample on another curve fails it either way."""
        rng = np.random.default_rng(11)
        rel_h = 0.08
        samples = []
        for s in make(6) + make(7, samples=[("extra1", 35.0, 0.1, 2.2e-3), ("extra2", 55.0, 0.3, 3.8e-3)]):
            e = rel_h * rng.standard_normal()
            s["y"] = s["y"] / (1.0 + e)  # the H used was off by e
            s["H_rel_err"] = rel_h
            samples.append(s)
        fit = collapse.fit_collapse(samples)
        self.assertGreater(fit["chi2"] / fit["dof"], 3.0)
        self.assertLess(fit["p"], 1e-6)
        w = fit["with_H"]
        self.assertTrue(w["consistent"], w)
        self.assertGreater(w["p"], collapse.P_CONSISTENT)
        self.assertLess(abs(w["a"] - A), 3 * w["a_err"])
        self.assertLess(abs(w["F0_over_H"] - F0_H), 3 * w["F0_over_H_err"])
        self.assertAlmostEqual(sum(r["chi2_with_H"] for r in fit["residuals"]), w["chi2"], places=6)
        self.assertIn("consistent with one curve", collapse.verdict(fit))
        off = make(8, a=A / 4, samples=[("off", 50.0, 0.19, 3.1e-3)])
        off[0]["H_rel_err"] = rel_h
        bad = collapse.fit_collapse(samples + off)
        self.assertFalse(bad["with_H"]["consistent"])
        self.assertLess(bad["with_H"]["p"], 1e-3)
        self.assertIn("not one curve", collapse.verdict(bad))
        self.assertIn("off ", collapse.verdict(bad))  # the largest part of chi2

    def test_without_every_h_error_the_second_fit_is_not_made(self):
        fit = collapse.fit_collapse(make(9))  # sample_points without h_err_mg
        self.assertNotIn("with_H", fit)
        self.assertIsNone(collapse.verdict(fit))

    def test_too_few_points_say_so(self):
        s = make(5)[0]
        for k in ("x", "y", "sigma"):
            s[k] = s[k][:2]
        self.assertIn("too few", collapse.fit_collapse([s])["note"])
        self.assertIn("no sample", collapse.fit_collapse([])["note"])

    def test_study_takes_the_penetrometer_h_else_the_plateau(self):
        pts = [{"kb": kb, "mean_mg": 20 + kb, "std_mg": 1.0, "n": 4, "sigma_mg": 0.5} for kb in (0.1, 1.0, 3.0)]
        curves = {("a", ()): {"points": pts, "fit": {"note": "too few"}, "mg": 2e-4, "mean_d": 3e-3,
                              "H_measured": {"H_mg": 40.0, "H_std_mg": 1.0, "n": 3}},
                  ("b", ()): {"points": pts, "fit": {"H": 25.0}, "mg": 2e-4, "mean_d": 3e-3,
                              "H_measured": None},
                  ("c", ()): {"points": pts, "fit": {"note": "too few"}, "mg": 2e-4, "mean_d": 3e-3,
                              "H_measured": None}}
        samples, notes = collapse.collapse_study(curves, lambda k: k[0])
        self.assertEqual([(s["name"], s["H_mg"]) for s in samples], [("a", 40.0), ("b", 25.0)])
        self.assertIn("penetrometer", samples[0]["H_source"])
        self.assertIn("plateau", samples[1]["H_source"])
        self.assertEqual(len(notes), 1)
        self.assertIn("c:", notes[0])
        self.assertAlmostEqual(samples[0]["sigma"][0], 0.5 / 40.0)
        self.assertAlmostEqual(samples[0]["H_rel_err"], 1.0 / np.sqrt(3) / 40.0)  # std / sqrt(n) / H
        self.assertIsNone(samples[1]["H_rel_err"])  # the plateau's fit gave no error here


if __name__ == "__main__":
    unittest.main()
