#!/usr/bin/python3
"""Offline analysis of a rhizodem parameter sweep.

usage: analyze.py DIR [--report FILE] [--figures FIGDIR] [--cutoff C] [--bootstrap N] [--seed S]

DIR is a sweep output directory (DIR/runs/<run_id>/ with run.yaml, status and
cap_force.csv + summary.yaml or run.bag). Writes a markdown report (default
DIR/report.md), PNG figures (default in DIR/figures/) and DIR/results.json: per-run force
statistics, the force pdf fits per group (alpha, beta, beta against
sqrt((1-alpha)(2-alpha))), <F>(K_b) per sample with the fit and the penetrometer's
hardness H, and the scaling collapse <F>/H against K_b/(H<d>).

Runs that failed, are missing or cannot be read are listed in the report and left out.
Exit status: 0 when the report is written, 2 on bad usage, a missing DIR, no runs, or
no usable run (the report is still written then, listing why).
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from study import pdf_fit, plan as plan_mod, runs_io, stats  # noqa: E402
from study.spec import SpecError  # noqa: E402


def fail(msg):
    print("analyze: error: " + msg, file=sys.stderr)
    sys.exit(2)


def planned_ids(sweep_dir):
    """The run ids of the sweep's plan (DIR/plan.json, which runs.tsv lists), or None without one."""
    if not os.path.exists(os.path.join(sweep_dir, "plan.json")):
        return None
    try:
        return [e["run_id"] for e in plan_mod.load_plan(sweep_dir)["runs"]]
    except (SpecError, KeyError, TypeError) as e:
        fail(str(e))


def load_runs(sweep_dir):
    """(usable runs with .series and .stats, [(run_id, status, reason)] left out). With a plan
    (DIR/plan.json), only its runs: one in runs/ that it does not list is left out, named, and
    one it lists that has no folder is missing."""
    runs, bad = runs_io.discover(sweep_dir)
    planned = planned_ids(sweep_dir)
    if planned is not None:
        known = set(planned)
        outside = "in runs/ but not in runs.tsv (the folder's plan): a run of an earlier plan of this folder"
        bad = [b if b[0] in known else (b[0], "not in the plan", outside) for b in bad]
        bad += [(r.run_id, "not in the plan", outside) for r in runs if r.run_id not in known]
        runs = [r for r in runs if r.run_id in known]
        found = {r.run_id for r in runs} | {b[0] for b in bad}
        bad += [(i, "missing", "not run yet (no runs/%s)" % i) for i in planned if i not in found]
    if not runs and not bad:
        fail("no runs in %s" % os.path.join(sweep_dir, "runs"))
    ok = []
    for r in runs:
        status, why = runs_io.read_status(r.dir)
        if status != "done":
            bad.append((r.run_id, status, why))
            continue
        try:
            r.series = runs_io.load_series(r)
        except runs_io.BadRun as e:
            bad.append((r.run_id, "unreadable", str(e)))
            print("analyze: run %s left out: %s" % (r.run_id, e), file=sys.stderr)
            continue
        r.stats = stats.run_stats(r.series.force_mg)
        ok.append(r)
    return ok, bad


def curve_label(key):
    sample, items = key
    return " ".join(["sample=" + sample] + ["%s=%s" % (k, stats.fmt_num(v)) for k, v in items])


def analyse(a):
    from study import collapse, figures, kb_fit, report  # matplotlib: only once the usage is checked
    runs, bad = load_runs(a.dir)
    fig_dir = a.figures or os.path.join(a.dir, "figures")
    grow = [r for r in runs if r.kind == "grow"]
    pen = [r for r in runs if r.kind == "penetrometer"]

    pdfs, pooled = [], []
    for key, members in stats.group_runs(grow).items():
        forces = [r.series.force_mg for r in members]
        fit = pdf_fit.fit_group(forces, cutoff=a.cutoff, n_boot=a.bootstrap, seed=a.seed)
        fit.update(group=stats.group_label(key), run_ids=[r.run_id for r in members])
        pdfs.append(fit)
        xs = pdf_fit.normalized(forces)
        if xs:
            pooled.append((fit["group"], np.concatenate(xs), fit))

    curves = kb_fit.kb_study(grow, pen)
    samples, left_out = collapse.collapse_study(curves, curve_label)
    col = collapse.fit_collapse(samples)
    col["left_out"] = left_out

    figs = {}
    if pooled:
        figs["pdf"] = figures.pdf_figures(pooled, fig_dir)
    if curves:
        figs["kb"] = [figures.kb_figure(curves, curve_label, fig_dir)]
    if samples:
        figs["collapse"] = [figures.collapse_figure(samples, col, fig_dir)]

    kbs = [{"curve": curve_label(k), "sample": k[0], "group": dict(k[1]), **c} for k, c in curves.items()]
    report_path = a.report or os.path.join(a.dir, "report.md")
    report.write_report(report_path, a.dir, runs, bad, pdfs, kbs, col, figs)
    results = {
        "dir": os.path.abspath(a.dir),
        "runs": [{"run_id": r.run_id, "kind": r.kind, "sample": r.sample, "group": r.group,
                  "overrides": r.overrides, "source": r.series.source, "mg": r.series.mg,
                  "mean_d": r.series.mean_d, **r.stats} for r in runs],
        "bad_runs": [{"run_id": i, "status": s, "reason": w} for i, s, w in bad],
        "pdf": pdfs, "kb": kbs,
        "collapse": col,
        "collapse_points": [{k: s[k] for k in ("name", "x", "y", "sigma", "H_mg", "H_source")}
                            for s in samples],
        "figures": sorted(p for v in figs.values() for p in v),
        "settings": {"cutoff": a.cutoff, "bootstrap": a.bootstrap, "seed": a.seed},
    }
    results_path = os.path.join(a.dir, "results.json")
    report.write_results(results_path, results)
    print("analyze: %d run(s) used, %d left out%s" % (
        len(runs), len(bad), (": " + ", ".join(b[0] for b in bad)) if bad else ""))
    print("analyze: wrote %s, %s and %d figure(s) in %s" % (
        report_path, results_path, len(results["figures"]), fig_dir))
    if not runs:
        fail("no usable run in %s (the report lists why)" % a.dir)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="rhizodem analyze",
                                 description="Offline analysis of a parameter sweep directory.")
    ap.add_argument("dir", metavar="DIR", help="sweep output directory (holds runs/)")
    ap.add_argument("--report", metavar="FILE", help="markdown report (default DIR/report.md)")
    ap.add_argument("--figures", metavar="FIGDIR", help="folder for the PNG figures (default DIR/figures)")
    ap.add_argument("--cutoff", type=float, default=pdf_fit.DEFAULT_CUTOFF,
                    help="lower end c of the power-law fit, in F/<F> (default %(default)s)")
    ap.add_argument("--bootstrap", type=int, default=400, metavar="N",
                    help="bootstrap replicates for the pdf fit errors (default %(default)s)")
    ap.add_argument("--seed", type=int, default=1, help="bootstrap random seed (default %(default)s)")
    a = ap.parse_args(argv)
    if not 0 < a.cutoff < 1:
        fail("--cutoff %g: must lie in (0, 1)" % a.cutoff)
    if a.bootstrap < 20:
        fail("--bootstrap %d: at least 20 replicates" % a.bootstrap)
    if a.report and not os.path.isdir(os.path.dirname(os.path.abspath(a.report))):
        fail("--report %s: its directory does not exist" % a.report)
    if a.report and os.path.isdir(a.report):
        fail("--report %s: a directory; allowed: the report's file name (e.g. report.md)" % a.report)
    if not os.path.isdir(a.dir):
        fail("%s: no such directory" % a.dir)
    if not os.path.isdir(os.path.join(a.dir, "runs")):
        fail("%s: not a sweep output directory (no runs/ in it)" % a.dir)
    if a.figures:
        try:
            os.makedirs(a.figures, exist_ok=True)
        except OSError as e:
            fail("--figures %s: cannot make the folder (%s)" % (a.figures, e.strerror))
    analyse(a)
    return 0


if __name__ == "__main__":
    sys.exit(main())
