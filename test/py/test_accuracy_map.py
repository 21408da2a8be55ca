"""The accuracy map (scripts/accuracy.py, scripts/study/accuracy_*.py): the metrics on synthetic
inputs with known answers (the CI of a difference of ensemble means, paired and Welch; the
tip-path RMS; the default rule), the knob table, and one tiny real run of one knob (2 levels x
2 seeds, 0.8 mm deep) with its report, figure and rerun, and a rerun with one seed that counts
only its own runs; an unknown knob is refused."""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np
import yaml

from study import accuracy_knobs as ak
from study import accuracy_metrics as am
from study import accuracy_report as ar
from study import accuracy_runs as arun

REPO = os.environ.get("RHIZODEM_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(REPO, "scripts", "accuracy.py")
CLI = os.environ.get("RHIZODEM_CLI") or os.path.join(REPO, ".ws/devel/lib/rhizodem/rhizodem_cli")


def read(path):
    with open(path) as f:
        return f.read()


class DifferenceOfMeans(unittest.TestCase):
    def test_welch_by_hand(self):
        # a: mean 2, var 1; b: mean 4, var 4; se^2 = 1/3 + 4/3; dof = (5/3)^2 / ((1/3)^2/2 + (4/3)^2/2)
        diff, ci, dof = am.welch([1, 2, 3], [2, 4, 6])
        self.assertAlmostEqual(diff, -2.0, places=12)
        self.assertAlmostEqual(dof, 50 / 17, places=12)
        self.assertAlmostEqual(ci, 4.155399503183471, places=9)  # t_0.975(50/17) sqrt(5/3)

    def test_paired_by_hand(self):
        # d = 1, 2, 3: mean 2, sd 1; t_0.975(2) = 4.302653 -> 4.302653 / sqrt(3)
        diff, ci, dof = am.paired([2, 4, 6], [1, 2, 3])
        self.assertAlmostEqual(diff, 2.0, places=12)
        self.assertEqual(dof, 2)
        self.assertAlmostEqual(ci, 2.484137711843753, places=9)

    def test_difference_pairs_by_seed_and_judges_significance(self):
        ref = {0.3: 10.0, 0.5: 20.0, 0.7: 30.0}
        shifted = {0.3: 11.0, 0.5: 21.1, 0.7: 30.9}  # d = 1, 1.1, 0.9: paired CI small
        e = am.difference(shifted, ref)
        self.assertEqual(e["method"], "paired")
        self.assertAlmostEqual(e["diff"], 1.0, places=12)
        self.assertAlmostEqual(e["ci"], 4.302652729 * 0.1 / math.sqrt(3), places=6)
        self.assertTrue(e["significant"])
        # the same values unpaired (a seed missing): Welch's CI is as wide as the seeds' spread
        partial = {0.3: 11.0, 0.5: 21.1}
        w = am.difference(partial, ref)
        self.assertEqual(w["method"], "welch")
        self.assertFalse(w["significant"])
        same = am.difference(dict(ref), ref)
        self.assertEqual((same["diff"], same["ci"], same["significant"]), (0.0, 0.0, False))
        none = am.difference({}, ref)
        self.assertIsNone(none["significant"])

    def test_neighbouring_seeds_that_correlate_widen_the_paired_ci(self):
        seeds = [0.1 + 0.05 * k for k in range(10)]
        ref = {x: 10.0 * k for k, x in enumerate(seeds)}
        # d = 1 (five seeds), then 3 (five): each difference is its neighbour's, r = 7/10
        blocky = {x: ref[x] + (1.0 if k < 5 else 3.0) for k, x in enumerate(seeds)}
        e = am.difference(blocky, ref)
        _, ci0, _ = am.paired([blocky[x] for x in seeds], [ref[x] for x in seeds])
        self.assertAlmostEqual(e["neighbour_r"], 0.7, places=12)
        self.assertAlmostEqual(e["ci"], ci0 * math.sqrt(1.7 / 0.3), places=12)
        # the same differences alternating: r = -9/10, the CI is the independent members' one
        alternating = {x: ref[x] + (1.0 if k % 2 else 3.0) for k, x in enumerate(seeds)}
        a = am.difference(alternating, ref)
        self.assertAlmostEqual(a["neighbour_r"], -0.9, places=12)
        self.assertAlmostEqual(a["ci"], ci0, places=12)
        # fewer members than MIN_NEIGHBOUR_PAIRS: not estimated, the CI unchanged
        few = {x: blocky[x] for x in seeds[:5]}
        f = am.difference(few, {x: ref[x] for x in seeds[:5]})
        self.assertIsNone(f["neighbour_r"])

    def test_seeds_needed_from_the_paired_spread(self):
        seeds = [0.1 * k for k in range(1, 6)]
        ref = {x: 10.0 for x in seeds}
        # d = 0, 0, 0, 2, -2 at the F scale 10: |diff| = 0, sd = sqrt(8 / 4) = 1.414; tolerance 1
        lv = {x: 10.0 + dk for x, dk in zip(seeds, (0.0, 0.0, 0.0, 2.0, -2.0))}
        e = am.difference(lv, ref)
        self.assertAlmostEqual(e["sd"], math.sqrt(2.0), places=12)
        row = {"errors": {"F": e, "std": dict(e)}}
        ref_row = {"values": {"mean": (10.0, 0.0, 5), "std": (10.0, 0.0, 5)}}
        self.assertEqual(am.seeds_needed(row, ref_row), math.ceil((1.96 * math.sqrt(2.0)) ** 2))
        # a difference at the tolerance: no number of seeds shows it within
        far = {"errors": {"F": dict(e, diff=1.0), "std": e}}
        self.assertEqual(am.seeds_needed(far, ref_row), math.inf)
        # unpaired (no spread of paired differences): not estimated
        self.assertIsNone(am.seeds_needed({"errors": {"F": dict(e, sd=float("nan")), "std": e}},
                                          ref_row))

    def test_mean_ci(self):
        m, ci, n = am.mean_ci([1.0, 2.0, 3.0])
        self.assertEqual((m, n), (2.0, 3))
        self.assertAlmostEqual(ci, 2.484137711843753, places=9)
        self.assertTrue(math.isnan(am.mean_ci([5.0])[1]))


class TipPath(unittest.TestCase):
    def test_constant_offset(self):
        s = np.linspace(0, 2, 50)
        a = np.c_[np.zeros_like(s), -s]
        b = np.c_[np.full_like(s, 0.3), -s]
        self.assertAlmostEqual(am.tip_rms(s, a, s, b, 1.0), 0.3, places=12)

    def test_growing_offset_on_different_records(self):
        # offset dx = s over [0, 1]: RMS = sqrt(mean s^2) -> 1/sqrt(3); b recorded at other s
        sa = np.linspace(0, 1.5, 301)
        sb = np.linspace(0, 1.5, 77)
        a = np.c_[np.zeros_like(sa), -sa]
        b = np.c_[sb, -sb]
        self.assertAlmostEqual(am.tip_rms(sa, a, sb, b, 1.0, points=20001), 1 / math.sqrt(3), places=3)
        self.assertEqual(am.tip_rms(sa, a, sa, a, 1.0), 0.0)

    def test_short_path_is_nan(self):
        s = np.linspace(0, 0.5, 10)
        a = np.c_[s, s]
        self.assertTrue(math.isnan(am.tip_rms(s, a, s, a, 1.0)))


def level(value, cost, diff=0.0, ci=1.0, reference=False, default=False):
    sig = abs(diff) > ci
    return {"value": value, "cost": cost, "reference": reference, "default": default,
            "errors": {"F": {"diff": diff, "ci": ci, "significant": sig},
                       "phi": {"diff": diff, "ci": ci, "significant": sig}}}


class DefaultRule(unittest.TestCase):
    def test_cheapest_within_ci(self):
        rows = [level(0.025, 40.0, reference=True), level(0.1, 10.0, 0.2, 0.5, default=True),
                level(0.2, 5.0, 0.3, 0.5), level(0.3, 3.0, 2.0, 0.5)]  # 0.3 is cheapest but wrong
        best, why = am.choose(rows)
        self.assertEqual((best["value"], why), (0.2, "within"))
        text = ar.sentence(ak.BY_NAME["time.safety"], rows, best, why)
        self.assertIn("default 0.2", text)
        self.assertIn("today's default 0.1", text)
        self.assertIn("the cheapest level with ⟨F⟩ and std errors not significant that saves ≥ 10 % of "
                      "the default's cost (⟨F⟩ +0.3 ± 0.5, 5 CPU s/run)", text)
        # a level whose std moved significantly does not qualify, however close its <F>
        rows[2]["errors"]["std"] = {"diff": 2.0, "ci": 0.5, "significant": True}
        best, why = am.choose(rows)
        self.assertEqual(best["value"], 0.1)
        rows[1]["errors"]["std"] = rows[2]["errors"]["std"]
        best, why = am.choose(rows)
        self.assertEqual((best["value"], why), (0.025, "reference-only"))
        self.assertIn("an error significant beyond the tolerance (0.1: ⟨F⟩ +0.2 ± 0.5, std +2 ± 0.5 *; "
                      "0.2: ⟨F⟩ +0.3 ± 0.5, std +2 ± 0.5 *; 0.3: ⟨F⟩ +2 ± 0.5 *)", ar.sentence(ak.BY_NAME["time.safety"], rows, best, why))

    def test_default_kept(self):
        rows = [level(200, 40.0, reference=True), level(50, 10.0, 0.2, 0.5, default=True),
                level(25, 12.0, 0.1, 0.5)]
        best, why = am.choose(rows)
        self.assertEqual(best["value"], 50)
        self.assertIn("default 50 kept", ar.sentence(ak.BY_NAME["root.tau_over_tg"], rows, best, why))

    def test_a_saving_within_the_costs_noise_keeps_the_default(self):
        rows = [level(0.025, 40.0, reference=True), level(0.1, 10.0, 0.2, 0.5, default=True),
                level(0.2, 9.5, 0.1, 0.5)]  # within its CI, but only 5 % cheaper
        best, why = am.choose(rows)
        self.assertEqual(best["value"], 0.1)
        rows[2]["cost"] = 8.9  # 11 % cheaper
        self.assertEqual(am.choose(rows)[0]["value"], 0.2)

    def test_a_ci_too_wide_to_resolve_keeps_the_default(self):
        # <F> of the finest level 10 <m>g: an error of 0.5 ± 3 <m>g (up to 35 %) cannot move the
        # default, one of 0.1 ± 0.5 <m>g (up to 6 %) can.
        wide = [level(0.025, 40.0, reference=True), level(0.1, 10.0, 0.2, 0.5, default=True),
                level(0.3, 3.0, 0.5, 3.0)]
        narrow = [level(0.025, 40.0, reference=True), level(0.1, 10.0, 0.2, 0.5, default=True),
                  level(0.3, 3.0, 0.1, 0.5)]
        for rows in (wide, narrow):
            rows[0]["values"] = {"mean": (10.0, 1.0)}
        best, why = am.choose(wide)
        self.assertEqual((best["value"], why), (0.1, "unresolved"))
        text = ar.sentence(ak.BY_NAME["time.safety"], wide, best, why)
        self.assertIn("default 0.1 kept", text)
        self.assertIn("the cheaper levels 0.3: ⟨F⟩ +0.5 ± 3 are not shown within ±10 % of the finest "
                      "level's ⟨F⟩ and std", text)
        best, why = am.choose(narrow)
        self.assertEqual((best["value"], why), (0.3, "within"))
        # Not significant, and a CI of 6 %, but the error itself is -5.9 %: its CI reaches -11.9 %,
        # so it is not shown to be within 10 %; the default stays.
        narrow[2]["errors"]["F"] = {"diff": -0.59, "ci": 0.6, "significant": False}
        best, why = am.choose(narrow)
        self.assertEqual((best["value"], why), (0.1, "unresolved"))
        narrow[2]["errors"]["F"] = {"diff": -0.39, "ci": 0.6, "significant": False}  # to -9.9 %
        self.assertEqual(am.choose(narrow)[0]["value"], 0.3)

    def test_a_significant_error_far_within_the_tolerance_is_no_error(self):
        # root.record_interval in the full map: the same dynamics, sampled differently; the std
        # differs by 1e-4 <m>g with a narrower CI still. The default stays, and a level that
        # costs more (another period on a shared machine) is not chosen for it.
        rows = [level(1, 86.2, reference=True), level(10, 65.7, -5.8e-6, 1.2e-4, default=True),
                level(1000, 71.5, 0.0018, 0.027)]
        rows[0]["values"] = {"mean": (6.39, 3.6, 5), "std": (11.2, 4.8, 5)}
        rows[1]["errors"]["std"] = {"diff": 9e-5, "ci": 5e-5, "significant": True}
        rows[2]["errors"]["std"] = {"diff": 0.004, "ci": 0.05, "significant": False}
        best, why = am.choose(rows)
        self.assertEqual((best["value"], why), (10, "within"))
        self.assertEqual([r["rule"] for r in rows], ["ok", "ok", "ok"])
        text = ar.sentence(ak.BY_NAME["root.record_interval"], rows, best, why)
        self.assertIn("root.record_interval: default 10 kept (⟨F⟩ -5.8e-06 ± 0.00012, std +9e-05 ± 5e-05 *, "
                      "65.7 CPU s/run): no other level saves ≥ 10 % of its cost with errors shown within "
                      "±10 % of the finest level's ⟨F⟩ and std", text)
        # A default whose error is significant and beyond the tolerance is replaced, and the
        # sentence says why.
        rows[1]["errors"]["std"] = {"diff": 2.0, "ci": 0.5, "significant": True}
        best, why = am.choose(rows)
        self.assertEqual((best["value"], rows[1]["rule"]), (1000, "bad"))
        self.assertIn("today's default 10 has an error significant beyond the tolerance",
                      ar.sentence(ak.BY_NAME["root.record_interval"], rows, best, why))

    def test_only_reference_and_unfinished(self):
        rows = [level(1, 40.0, reference=True), level(10, 10.0, 3.0, 0.5, default=True),
                level(100, None, 0.0, 0.5)]  # no run of 100 finished: not a candidate
        best, why = am.choose(rows)
        self.assertEqual((best["value"], why), (1, "reference-only"))
        self.assertIn("every cheaper level that finished has an error significant beyond the tolerance",
                      ar.sentence(ak.BY_NAME["root.mass_scale"], rows, best, why))
        self.assertEqual(am.choose([level(1, None, reference=True)]), (None, "none"))

    def test_prep_rule_needs_both(self):
        rows = [level(1e-5, 2.0, reference=True), level(1e-4, 1.0, default=True),
                level(1e-2, 0.5, 0.0, 1.0)]
        rows[2]["errors"]["z"] = {"diff": 0.5, "ci": 0.1, "significant": True}
        for r in rows[:2]:
            r["errors"]["z"] = {"diff": 0.0, "ci": 0.1, "significant": False}
        best, _ = am.choose_prep(rows)
        self.assertEqual(best["value"], 1e-4)


class Knobs(unittest.TestCase):
    def test_unknown_knob_names_it_and_lists_allowed(self):
        with self.assertRaises(ak.KnobError) as c:
            ak.select("time.safety,root.nothing")
        self.assertIn("'root.nothing'", str(c.exception))
        self.assertIn("time.safety, time.root_respa, root.substeps", str(c.exception))
        self.assertEqual([k.name for k in ak.select("neighbor.skin,time.safety")],
                         ["time.safety", "neighbor.skin"])

    def test_substeps_multiples_and_default_added(self):
        k = ak.BY_NAME["root.substeps"]
        levels, finest, default = ak.resolve_levels(k, True, 0, auto_substeps=12)
        self.assertEqual((levels, finest), ([48, 0, 10], 48))
        with self.assertRaises(ak.KnobError):
            ak.resolve_levels(k, True, 0, auto_substeps=None)
        levels, _, _ = ak.resolve_levels(ak.BY_NAME["time.safety"], True, 0.15)
        self.assertEqual(levels, [0.025, 0.4, 0.5, 0.15])


class EndToEnd(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not os.access(CLI, os.X_OK):
            raise AssertionError("rhizodem_cli not built at %s (set RHIZODEM_CLI)" % CLI)
        cls.tmp = tempfile.mkdtemp(prefix="test_accuracy_map-")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def tool(self, *args):
        env = dict(os.environ, RHIZODEM_CLI=CLI, RHIZODEM_SOURCE_DIR=REPO)
        return subprocess.run([sys.executable, TOOL] + list(args), env=env, capture_output=True,
                              text=True, timeout=240)

    def test_unknown_knob_exit_2(self):
        p = self.tool("--quick", "--knobs", "time.safety,no.such", "-o", os.path.join(self.tmp, "bad"))
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("unknown knob 'no.such'", p.stderr)
        self.assertIn("allowed: time.safety", p.stderr)

    def test_an_output_folder_that_cannot_be_made_exit_2(self):
        a_file = os.path.join(self.tmp, "a_file")
        with open(a_file, "w") as f:
            f.write("x\n")
        p = self.tool("--quick", "--knobs", "neighbor.skin", "-o", os.path.join(a_file, "out"))
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("accuracy: error: -o %s: cannot make the output folder (Not a directory)"
                      % os.path.join(a_file, "out"), p.stderr)
        self.assertNotIn("Traceback", p.stderr)

    def test_one_level_is_refused(self):
        p = self.tool("--quick", "--levels", "1", "--dry-run", "-o", os.path.join(self.tmp, "bad"))
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("--levels 1: allowed: 2 or more", p.stderr)
        # Where the report and the figures go is checked before the runs, not after them.
        p = self.tool("--quick", "--dry-run", "--report", self.tmp, "-o", os.path.join(self.tmp, "bad"))
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("--report %s: a directory" % self.tmp, p.stderr)
        a_file = os.path.join(self.tmp, "a_file_figs")
        with open(a_file, "w") as f:
            f.write("x\n")
        p = self.tool("--quick", "--dry-run", "--figures", a_file, "-o", os.path.join(self.tmp, "bad"))
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("--figures %s: not a directory" % a_file, p.stderr)

    def test_seed_range_and_its_refusal(self):
        sys.path.insert(0, os.path.join(REPO, "scripts"))
        import accuracy
        self.assertEqual(accuracy.parse_seeds("0.14:0.86:25"),
                         [float("%.2f" % (0.14 + 0.03 * k)) for k in range(25)])
        self.assertEqual(accuracy.parse_seeds("0.3,0.5"), [0.3, 0.5])
        for bad in ("0.1:0.9:1", "0.1:0.9", "0.1:x:3"):
            with self.assertRaises(ValueError):
                accuracy.parse_seeds(bad)
        p = self.tool("--quick", "--seeds", "0.1:0.9:1", "--dry-run", "-o", os.path.join(self.tmp, "bad"))
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("--seeds 0.1:0.9:1", p.stderr)
        self.assertIn("FIRST:LAST:COUNT", p.stderr)
        p = self.tool("--quick", "--seeds", "0.05:1.2:3", "--dry-run", "-o", os.path.join(self.tmp, "bad"))
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("distinct numbers in (0, 1)", p.stderr)

    def test_key_refusal_detected(self):
        scene = os.path.join(REPO, "config", "grow_default.yaml")
        self.assertIsNone(arun.key_refusal(CLI, scene, "time.safety", 0.1))
        msg = arun.key_refusal(CLI, scene, "time.no_such_key", 1)
        self.assertIn("time.no_such_key", msg)

    def test_member_keys_of_samples_prepared_per_particle_seed(self):
        self.assertEqual(arun.sample_seed("kn1e07__p12"), 12)
        self.assertIsNone(arun.sample_seed("kn1e07"))
        self.assertIsNone(arun.sample_seed("reference"))
        self.assertEqual(arun.member_key("kn3e05__p2", 0.4), (2, 0.4))
        self.assertEqual(arun.member_key("kn3e05", 0.4), 0.4)

    def test_a_run_whose_sample_could_not_be_prepared_is_a_member_that_did_not_finish(self):
        kdir = os.path.join(self.tmp, "kn_prep_failed")
        run_id = "kn1e05__p9__x0.2"
        os.makedirs(os.path.join(kdir, "runs", run_id))
        with open(os.path.join(kdir, "plan.json"), "w") as f:
            json.dump({"runs": [{"run_id": run_id, "sample": "kn1e05__p9",
                                 "overrides": {"root.seed_x": 0.2}}]}, f)
        with open(os.path.join(kdir, "runs", run_id, "status"), "w") as f:
            f.write("failed 3 sample kn1e05__p9 could not be prepared: the overlap guard\n")
        data = arun.collect(kdir, ak.BY_NAME["contact.kn"], {"kn1e05__p9": 1e5}, 1.0)
        rec = data[1e5][(9, 0.2)]
        self.assertIn("could not be prepared: the overlap guard", rec["failed"])

    def test_runs_that_failed_for_one_reason_are_listed_once(self):
        why = "sample kn1e05__p13 could not be prepared: the overlap guard"
        failed = {(13, 0.2): why, (13, 0.5): why, (13, 0.8): why, (2, 0.5): "exit 3: NaN"}
        groups = ar.failure_groups(failed)
        self.assertEqual(groups, [([(2, 0.5)], "exit 3: NaN"),
                                  ([(13, 0.2), (13, 0.5), (13, 0.8)], why)])
        self.assertEqual(ar.members_text(groups[1][0]),
                         "particles.seed 13, seed x = 0.2, 0.5, 0.8 (3 runs)")
        self.assertEqual(ar.members_text([(1, 0.2), (2, 0.2)]),
                         "particles.seed 1, seed x = 0.2; particles.seed 2, seed x = 0.2 (2 runs)")
        self.assertEqual(ar.members_text([0.2, 0.4]), "seed x = 0.2, 0.4 (2 runs)")
        self.assertEqual(ar.members_text([0.2]), "seed x = 0.2")

    def test_samples_per_level_only_for_sample_knobs(self):
        p = self.tool("--quick", "--knobs", "time.safety", "--samples-per-level", "3", "--dry-run",
                      "-o", os.path.join(self.tmp, "bad"))
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("--samples-per-level 3: only for the knobs prepared per level (contact.kn)",
                      p.stderr)

    def test_a_sample_knob_with_two_samples_per_level_pairs_by_sample_and_seed(self):
        out = os.path.join(self.tmp, "acc_kn")
        p = self.tool("--quick", "--knobs", "contact.kn", "--levels", "2", "--seeds", "0.4,0.6",
                      "--depth", "0.0008", "--samples-per-level", "2", "-o", out, "--jobs", "1")
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("accuracy-contact-kn: 8 runs, 0 done already, 8 to run", p.stdout)
        for name in ("kn1e07__p1", "kn1e07__p2", "kn1e06__p1", "kn1e06__p2"):
            scene = read(os.path.join(out, "contact-kn", "scenes", name + ".yaml"))
            self.assertIn("seed: %s" % name[-1], scene)
        report = read(os.path.join(out, "ACCURACY.md"))
        self.assertIn("# Accuracy against cost: contact.kn at 2 seed positions in 2 samples per level",
                      report)
        self.assertIn("2 samples per level, prepared from particles.seed = 1, 2, every seed position "
                      "grown in each: 4 members per level", report)
        self.assertIn("| 10000000 (finest) | 4/4 |", report)
        self.assertIn("| 1000000 (default) | 4/4 |", report)
        res = json.loads(read(os.path.join(out, "accuracy.json")))
        rows = {r["value"]: r for r in res["knobs"][0]["rows"]}
        e = rows[1000000]["errors"]["F"]
        self.assertEqual((e["method"], e["n"]), ("paired", [4, 4]))
        self.assertEqual(sorted(rows[1000000]["per_seed"]),
                         ["(1, 0.4)", "(1, 0.6)", "(2, 0.4)", "(2, 0.6)"])
        # the two samples of a level are two packings: their runs differ
        f = rows[10000000]["per_seed"]
        self.assertNotEqual(f["(1, 0.4)"], f["(2, 0.4)"])

    def test_two_knobs_two_levels_two_seeds_share_the_defaults(self):
        out = os.path.join(self.tmp, "acc")
        args = ["--quick", "--knobs", "root.record_interval,root.mass_scale", "--levels", "2",
                "--seeds", "0.4,0.6", "--depth", "0.0008", "-o", out, "--jobs", "1"]
        p = self.tool(*args)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        # The defaults' two runs once for both knobs; each knob runs its other level.
        self.assertIn("accuracy-default: 2 runs, 0 done already, 2 to run", p.stdout)
        self.assertIn("accuracy-root-record_interval: 2 runs, 0 done already, 2 to run", p.stdout)
        self.assertIn("accuracy-root-mass_scale: 2 runs, 0 done already, 2 to run", p.stdout)
        # then the defaults again, for the cost's drift: the same runs give the same <F>
        self.assertIn("accuracy-default-again: 2 runs, 0 done already, 2 to run", p.stdout)
        report = read(os.path.join(out, "ACCURACY.md"))
        self.assertIn("| 1 (finest) | 2/2 |", report)
        self.assertIn("| 10 (default) | 2/2 |", report)
        self.assertIn("energy balance: every run keeps the soil's energy budget", report)
        self.assertIn("the cost's drift: the defaults' ensemble, run again after every knob (the same 2 "
                      "runs, the same ⟨F⟩ bit for bit), took ", report)
        self.assertIn("energy residual / root work", report)
        self.assertIn("root.seed_x = 0.4, 0.6", report)
        self.assertTrue(os.path.getsize(os.path.join(out, "figures", "pareto_root-record_interval.png")) > 5000)
        self.assertIn("6 grow runs and 0 sample preparations in all", report)
        self.assertIn("| 100 | 2/2 |", report)  # root.mass_scale: its other level (quick)
        res = json.loads(read(os.path.join(out, "accuracy.json")))
        knob = res["knobs"][0]
        dflt = {r["value"]: r for r in res["knobs"][1]["rows"]}[1]  # mass_scale 1, the defaults
        self.assertEqual(dflt["values"]["mean"], {r["value"]: r for r in knob["rows"]}[10]["values"]["mean"])
        self.assertEqual((knob["knob"], knob["finest"], knob["default"]), ("root.record_interval", 1, 10))
        rows = {r["value"]: r for r in knob["rows"]}
        # record_interval changes only what is recorded: the dynamics, so the steps, are the same
        self.assertEqual(rows[1]["steps"], rows[10]["steps"])
        e = rows[10]["errors"]["F"]
        self.assertEqual(e["method"], "paired")
        self.assertLess(abs(e["diff"]), 0.05 * rows[1]["values"]["mean"][0] + 1e-9)
        self.assertEqual(rows[10]["errors"]["tip"]["n"], 2)
        self.assertLess(rows[10]["errors"]["tip"]["diff"], 1e-3)  # same dynamics: same tip
        # and the same energy budget, kept every step whatever is recorded
        self.assertGreaterEqual(rows[1]["values"]["energy"][2], 1)  # runs where the root did work
        # It closes to 5 % of the energy that flowed (root work and dissipation): over 0.8 mm the
        # root does little work at some seeds (1e-5 J/m at 0.4, while the settling sample gives up
        # 1e-4), so residual / root work alone reads 0.2 there at time.safety 0.4 (0.01 at 0.6).
        for seed in ("0.4", "0.6"):
            e = yaml.safe_load(read(os.path.join(out, "root-record_interval", "runs",
                                                 "small__record_interval1__x%s" % seed, "summary.yaml")))
            flowed = abs(e["energy_root_work"]) + e["energy_damping"] + e["energy_tangential"]
            self.assertLess(abs(e["energy_residual"]), 0.05 * flowed, (seed, e))
        self.assertEqual(rows[10]["errors"]["energy"]["diff"], 0.0)
        self.assertIn(knob["chosen"], (1, 10))
        self.assertTrue(knob["sentence"].startswith("root.record_interval: default "))
        again = self.tool(*args)  # done runs are reused
        self.assertEqual(again.returncode, 0, again.stdout + again.stderr)
        self.assertIn("accuracy-default: 2 runs, 2 done already, 0 to run", again.stdout)
        self.assertIn("accuracy-root-mass_scale: 2 runs, 2 done already, 0 to run", again.stdout)
        # A smaller map in the same folder: the other seed's runs are not its levels' runs.
        one = self.tool(*[("0.4" if x == "0.4,0.6" else x) for x in args])
        self.assertEqual(one.returncode, 0, one.stdout + one.stderr)
        self.assertIn("1 run folder(s) not in this map's plan ignored", one.stdout)
        report = read(os.path.join(out, "ACCURACY.md"))
        self.assertIn("| 10 (default) | 1/1 |", report)
        self.assertNotIn("2/2", report)
        self.assertIn("Made by `scripts/rhizodem accuracy --quick --knobs root.record_interval,root.mass_scale "
                      "--levels 2 --seeds 0.4 --depth 0.0008 -o %s --jobs 1` on " % out, report)
        self.assertIn("- base point: each knob is varied with every other knob at this build's "
                      "default: time.safety 0.4,", report)
        # Runs made about other defaults are refused, not compared across two base points.
        path = os.path.join(out, "base_point.yaml")
        with open(path) as f:
            text = f.read()
        self.assertIn("root.mass_scale: 1.0", text)
        with open(path, "w") as f:
            f.write(text.replace("root.mass_scale: 1.0", "root.mass_scale: 10.0"))
        moved = self.tool(*args)
        self.assertEqual(moved.returncode, 2, moved.stdout + moved.stderr)
        self.assertIn("holds runs made about other defaults: root.mass_scale 10.0 (runs) -> 1.0 "
                      "(this build)", moved.stderr)
        self.assertNotIn("accuracy-default:", moved.stdout)


if __name__ == "__main__":
    unittest.main()
