#!/usr/bin/python3
"""scripts/analyze.py on a synthetic sweep directory: outputs, known answers, bad runs, bad usage."""
import contextlib
import io
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.environ.get("RHIZODEM_SOURCE_DIR") or os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "scripts"))

from study import kb_fit, pdf_fit  # noqa: E402

ANALYZE = os.path.join(ROOT, "scripts", "analyze.py")
HEADER = "step,time,time_tg,force_mg,axial,fx,fy,contacts,tip_x,tip_y,depth,elements"
ALPHA, BETA = 0.4, float(np.sqrt(0.6 * 1.6))
A, F0_H = 0.03, 0.2                 # the collapse every sample follows
SAMPLES = {"ref": (40.0, 0.19, 3.1e-3), "fine": (28.0, 0.051, 1.6e-3)}  # H [<m>g], <m>g [N], <d> [m]
KBS, SEEDS, RECORDS, ZEROS = (0.03, 0.1, 0.3, 1.0, 3.0, 8.0), (0.2, 0.5, 0.8), 2000, 0.05


def a_prime(sample):
    """a' = a/(H <d>), H in newtons: the sample's <F>(K_b) on the common curve."""
    h, mg, mean_d = SAMPLES[sample]
    return A / (h * mg * mean_d)


def write_run(root, run_id, kind, sample, kb, seed_x, force_mg, status="done"):
    d = os.path.join(root, "runs", run_id)
    os.makedirs(d)
    h, mg, mean_d = SAMPLES[sample]
    group = {"root.gap_ratio": 0.86} if kind == "penetrometer" else {"root.kb": kb, "root.gap_ratio": 0.86}
    meta = {"run_id": run_id, "kind": kind, "sample": sample, "sample_file": "/s/%s.sample" % sample,
            "scene": "/nonexistent.yaml", "overrides": dict(group, **{"root.seed_x": seed_x}),
            "group": group}
    if sample == "ref":
        meta["mean_d"] = mean_d  # the fine runs take it from summary.yaml
    with open(os.path.join(d, "run.yaml"), "w") as f:
        yaml.safe_dump(meta, f)
    with open(os.path.join(d, "status"), "w") as f:
        f.write(status + "\n")
    depth = np.linspace(-2e-3, 0.03, len(force_mg))
    with open(os.path.join(d, "cap_force.csv"), "w") as f:
        f.write(HEADER + "\n")
        for i, (fm, z) in enumerate(zip(force_mg, depth)):
            fm = 1e4 if z <= 0 else fm  # records above the surface must not count
            f.write("%d,%r,%r,%r,%r,0,%r,3,0.06,0.1,%r,4\n" % (10 * i, 1e-5 * i, 1e-4 * i, fm, fm * mg, fm * mg, z))
    with open(os.path.join(d, "summary.yaml"), "w") as f:
        f.write("stop_reason: depth\ndepth: 0.03  # m\ndepth_d: %r  # in <d>\nmg: %r  # <m>g, N\n"
                % (0.03 / mean_d, mg))
    return d, depth > 0


def make_sweep(root):
    """Grow runs of both samples over K_b and seeds, penetrometer runs, one failed run,
    one corrupt CSV and one run without a status. Returns {run_id: force records below the surface}."""
    rng = np.random.default_rng(42)
    kept = {}
    with open(os.path.join(root, "sweep.yaml"), "w") as f:
        f.write("name: synthetic\n")
    for sample, (h, mg, mean_d) in SAMPLES.items():
        for kb in KBS:
            for sx in SEEDS:
                mean = kb_fit.mean_force_model(kb, F0_H * h, h, a_prime(sample))
                mean *= (1 + 0.03 * rng.standard_normal()) / (1 - ZEROS)  # <F> with the zeros
                f = mean * pdf_fit.sample_model(ALPHA, BETA, RECORDS, rng)
                f[rng.random(RECORDS) < ZEROS] = 0.0
                rid = "%s-kb%g-x%g" % (sample, kb, sx)
                _, below = write_run(root, rid, "grow", sample, kb, sx, f)
                kept[rid] = f[below]
        for sx in SEEDS[:2]:
            f = h * (1 + 0.02 * rng.standard_normal()) * pdf_fit.sample_model(ALPHA, BETA, RECORDS, rng)
            rid = "%s-pen-x%g" % (sample, sx)
            _, below = write_run(root, rid, "penetrometer", sample, None, sx, f)
            kept[rid] = f[below]
    write_run(root, "ref-failed", "grow", "ref", 1.0, 0.9, np.ones(10), status="failed 3 unstable: overlap 12 % at step 5")
    d, _ = write_run(root, "ref-corrupt", "grow", "ref", 1.0, 0.95, np.ones(10))
    with open(os.path.join(d, "cap_force.csv"), "a") as f:
        f.write("17,oops\n")
    d, _ = write_run(root, "ref-missing", "grow", "ref", 1.0, 0.99, np.ones(10))
    os.remove(os.path.join(d, "status"))
    return kept


def analyze(*args):
    env = dict(os.environ, PATH="/usr/bin:" + os.environ.get("PATH", ""))
    return subprocess.run(["/usr/bin/python3", ANALYZE] + list(args), capture_output=True, text=True,
                          env=env, timeout=120)


class EndToEndTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        cls.kept = make_sweep(cls.tmp)
        cls.proc = analyze(cls.tmp, "--bootstrap", "200")
        with open(os.path.join(cls.tmp, "results.json")) as f:
            cls.res = json.load(f)
        with open(os.path.join(cls.tmp, "report.md")) as f:
            cls.report = f.read()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_exit_status_and_outputs(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        for name in ("pdf_loglog.png", "pdf_loglin.png", "mean_force_kb.png", "collapse.png"):
            with open(os.path.join(self.tmp, "figures", name), "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n", name)
            self.assertIn("(figures/%s)" % name, self.report)

    def test_bad_runs_are_named_and_the_others_used(self):
        bad = {b["run_id"]: b for b in self.res["bad_runs"]}
        self.assertEqual(sorted(bad), ["ref-corrupt", "ref-failed", "ref-missing"])
        self.assertEqual(bad["ref-failed"]["status"], "failed")
        self.assertIn("cap_force.csv", bad["ref-corrupt"]["reason"])
        self.assertIn("line", bad["ref-corrupt"]["reason"])
        self.assertEqual(bad["ref-missing"]["status"], "missing")
        for rid in bad:
            self.assertIn("| %s |" % rid, self.report)
        self.assertIn("ref-corrupt", self.proc.stderr)
        self.assertEqual(len(self.res["runs"]), len(self.kept))

    def test_per_run_statistics(self):
        for r in self.res["runs"]:
            f = self.kept[r["run_id"]]
            self.assertEqual(r["records"], len(f))
            self.assertAlmostEqual(r["mean_mg"], np.mean(f), places=9)
            self.assertAlmostEqual(r["std_mg"], np.std(f, ddof=1), places=9)
            self.assertAlmostEqual(r["max_mg"], np.max(f), places=9)
            self.assertAlmostEqual(r["zero_fraction"], np.mean(f == 0), places=12)
        fine = [r for r in self.res["runs"] if r["sample"] == "fine"][0]
        self.assertAlmostEqual(fine["mean_d"], 1.6e-3, places=12)  # from summary.yaml

    def test_pdf_fits_per_group(self):
        pdfs = self.res["pdf"]
        self.assertEqual(len(pdfs), len(SAMPLES) * len(KBS))
        # three runs a group: each error bar is uncertain (Student's t, 2 dof), so each
        # group is checked loosely and the mean over the groups tightly
        for p in pdfs:
            self.assertEqual(p["runs"], len(SEEDS))
            self.assertLess(abs(p["alpha"] - ALPHA), 0.1, p["group"])
            self.assertAlmostEqual(p["zero_fraction"], ZEROS, delta=0.015)
        self.assertLess(abs(np.mean([p["alpha"] for p in pdfs]) - ALPHA), 0.02)
        self.assertIn("β_pred", self.report)

    def test_kb_fit_and_measured_hardness(self):
        for c in self.res["kb"]:
            h = SAMPLES[c["sample"]][0]
            fit = c["fit"]
            self.assertEqual([p["n"] for p in c["points"]], [len(SEEDS)] * len(KBS))
            self.assertLess(abs(fit["H"] - h), 3 * fit["H_err"], c["curve"])
            self.assertLess(abs(fit["F0"] - F0_H * h), 3 * fit["F0_err"], c["curve"])
            self.assertLess(abs(fit["a_prime"] - a_prime(c["sample"])), 3 * fit["a_prime_err"], c["curve"])
            self.assertEqual(c["H_measured"]["n"], 2)
            self.assertAlmostEqual(c["H_measured"]["H_mg"], h, delta=0.1 * h)

    def test_collapse(self):
        col = self.res["collapse"]
        self.assertEqual(sorted(r["sample"] for r in col["residuals"]),
                         sorted("sample=%s root.gap_ratio=0.86" % s for s in SAMPLES))
        # H is the penetrometer's, measured with a 2 % scatter over two runs: allow for it
        self.assertLess(abs(col["a"] - A), 3 * col["a_err"] + 0.05 * A)
        self.assertLess(abs(col["F0_over_H"] - F0_H), 3 * col["F0_over_H_err"] + 0.03)
        for r in col["residuals"]:
            self.assertLess(r["rms_residual"], 0.05, r["sample"])
        self.assertIn("Scaling collapse", self.report)
        # the fit that carries each sample's H error (std of its 2 penetrometer runs / sqrt 2)
        w = col["with_H"]
        self.assertLess(abs(w["a"] - A), 3 * w["a_err"] + 0.05 * A)
        self.assertEqual(w["dof"], col["dof"])
        self.assertTrue(0.0 <= w["p"] <= 1.0)
        for r in col["residuals"]:
            self.assertGreater(r["H_rel_err"], 0.0)
        self.assertIn("χ² with H's error", self.report)
        self.assertIn("the points are", self.report)


class PlannedRunsTest(unittest.TestCase):
    """With a plan (DIR/plan.json), only its runs are analysed: one in runs/ that it does not
    list (a run of an earlier plan of the folder) is left out by name, and one it lists that
    has no folder is missing."""

    def test_only_the_plans_runs(self):
        tmp = tempfile.mkdtemp()
        try:
            rng = np.random.default_rng(3)
            for rid, kb in (("a", 1.0), ("b", 2.0), ("old", 9.0)):
                write_run(tmp, rid, "grow", "ref", kb, 0.5, rng.exponential(2.0, 3000))
            with open(os.path.join(tmp, "plan.json"), "w") as f:
                json.dump({"runs": [{"index": k, "run_id": i} for k, i in enumerate(("a", "b", "new"))]}, f)
            proc = analyze(tmp, "--bootstrap", "50")
            self.assertEqual(proc.returncode, 0, proc.stderr)
            with open(os.path.join(tmp, "results.json")) as f:
                res = json.load(f)
            self.assertEqual(sorted(r["run_id"] for r in res["runs"]), ["a", "b"])
            bad = {b["run_id"]: b for b in res["bad_runs"]}
            self.assertEqual(bad["old"]["status"], "not in the plan")
            self.assertIn("not in runs.tsv", bad["old"]["reason"])
            self.assertEqual(bad["new"]["status"], "missing")
            self.assertIn("2 run(s) used, 2 left out", proc.stdout)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


class BadUsageTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def in_process(self, *args):
        """(exit status, stderr) of analyze.main(args), without a new interpreter."""
        import analyze as analyze_mod
        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            try:
                code = analyze_mod.main(list(args))
            except SystemExit as e:
                code = e.code
        return code, err.getvalue()

    def test_exit_2_with_a_message(self):
        self.assertEqual(analyze("--bootstrap", "5").returncode, 2)  # the script itself
        for args, words in (([], "usage"), ([os.path.join(self.tmp, "nope")], "no such directory"),
                            ([self.tmp], "no runs/"), ([self.tmp, "--cutoff", "2"], "--cutoff"),
                            ([self.tmp, "--report", "/nonexistent/r.md"], "--report")):
            code, err = self.in_process(*args)
            self.assertEqual(code, 2, args)
            self.assertIn(words, err, args)
        os.makedirs(os.path.join(self.tmp, "runs"))
        code, err = self.in_process(self.tmp)
        self.assertEqual(code, 2)
        self.assertIn("no runs in", err)
        a_file = os.path.join(self.tmp, "a_file")
        with open(a_file, "w") as f:
            f.write("x\n")
        for args, words in (([self.tmp, "--report", self.tmp], "a directory; allowed: the report's file name"),
                            ([self.tmp, "--figures", os.path.join(a_file, "f")],
                             "--figures %s: cannot make the folder (Not a directory)" % os.path.join(a_file, "f"))):
            code, err = self.in_process(*args)
            self.assertEqual(code, 2, args)
            self.assertIn(words, err, args)

    def test_only_failed_runs_write_the_report_and_exit_2(self):
        write_run(self.tmp, "x", "grow", "ref", 1.0, 0.5, np.ones(5), status="failed 3 diverged")
        proc = analyze(self.tmp)
        self.assertEqual(proc.returncode, 2)
        self.assertIn("no usable run", proc.stderr)
        with open(os.path.join(self.tmp, "report.md")) as f:
            self.assertIn("| x | failed | 3 diverged |", f.read())

    def test_too_few_points_are_said_in_the_report(self):
        rng = np.random.default_rng(1)
        for kb in (0.1, 1.0):
            write_run(self.tmp, "r%g" % kb, "grow", "ref", kb, 0.5, 20 * pdf_fit.sample_model(ALPHA, BETA, 500, rng))
        os.makedirs(os.path.join(self.tmp, "elsewhere"))
        out = os.path.join(self.tmp, "elsewhere", "r.md")
        proc = analyze(self.tmp, "--bootstrap", "50", "--report", out)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "report.md")))
        with open(out) as f:
            text = f.read()
        self.assertIn("](../figures/pdf_loglog.png)", text)  # links relative to the report
        self.assertIn("too few K_b values", text)
        self.assertIn("no penetrometer run", text)


if __name__ == "__main__":
    unittest.main()
