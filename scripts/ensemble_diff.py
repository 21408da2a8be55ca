#!/usr/bin/python3
"""Two builds, one sweep: do their ensembles agree?

usage: ensemble_diff.py BEFORE_DIR AFTER_DIR [--doc FILE] [--title TEXT] [--why TEXT]

BEFORE_DIR and AFTER_DIR are outputs of the same sweep file run with two builds of
rhizodem_cli (RHIZODEM_CLI names the build). A change that moves results in their last
bits makes each chaotic run another sample of the same process, so runs are not compared
bit by bit but as ensembles: per run ⟨F⟩ (records with the tip below the surface, in
⟨m⟩g), then the ensembles' means with 95 % intervals, their difference by Welch's t and
paired by run (the same seed and sample in both: they start from the same state and part
later), and the verdict: agree when 0 lies in the paired interval. Writes Markdown to FILE
(else stdout). Runs that are not done in both are listed and left out.
"""
import argparse
import datetime
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study import machine, runs_io  # noqa: E402
from study.intervals import ci95, welch_ci95  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def done_runs(sweep_dir):
    """run_id -> {mean, std, steps, cpu, version} of the done runs of a sweep directory."""
    if not os.path.isdir(os.path.join(sweep_dir, "runs")):
        sys.exit("[ensemble_diff] error: %s has no runs/ directory (not a sweep output)" % sweep_dir)
    runs, problems = runs_io.discover(sweep_dir)
    for name, status, why in problems:
        print("[ensemble_diff] skipped %s (%s): %s" % (name, status, why), file=sys.stderr)
    out = {}
    for r in runs:
        status, why = runs_io.read_status(r.dir)
        if status != "done":
            print("[ensemble_diff] %s: %s %s" % (r.run_id, status, why), file=sys.stderr)
            continue
        try:
            f = np.asarray(runs_io.load_series(r).force_mg, dtype=float)
        except runs_io.BadRun as e:
            print("[ensemble_diff] skipped %s: %s" % (r.run_id, e), file=sys.stderr)
            continue
        with open(os.path.join(r.dir, "summary.yaml")) as fh:
            text = fh.read()
        s = runs_io.summary_values(text)
        version = next((line.split(":", 1)[1].split("#")[0].strip() for line in text.splitlines()
                        if line.startswith("code_version:")), "?")
        out[r.run_id] = {"mean": float(f.mean()), "std": float(f.std(ddof=1)),
                         "steps": int(s.get("steps", 0)), "cpu": s.get("cpu_seconds", float("nan")),
                         "depth": s.get("depth", float("nan")), "version": version}
    return out


def compare(before, after):
    """The report's numbers: common run ids, per-run pairs, ensemble means, differences."""
    ids = sorted(set(before) & set(after))
    if len(ids) < 2:
        sys.exit("[ensemble_diff] error: %d run(s) done in both directories, need at least 2"
                 % len(ids))
    a = [before[i]["mean"] for i in ids]
    b = [after[i]["mean"] for i in ids]
    d = [y - x for x, y in zip(a, b)]
    return {"ids": ids, "a": ci95(a), "b": ci95(b), "welch": welch_ci95(a, b), "paired": ci95(d),
            "identical": sum(1 for x, y in zip(a, b) if x == y),
            "only": sorted(set(before) ^ set(after))}


def report(args, before, after, c):
    versions = lambda runs: ", ".join(sorted({r["version"] for r in runs.values()}))  # noqa: E731
    pm, ph, n = c["paired"]
    agree = abs(pm) <= ph
    lines = [
        "# %s" % args.title, "",
        "Made by `scripts/ensemble_diff.py %s %s` on %s (%s) from real runs; nothing typed in." % (
            os.path.relpath(args.before, REPO), os.path.relpath(args.after, REPO),
            datetime.date.today().isoformat(), machine.cpu_model()), ""]
    if args.why:
        lines += [args.why, ""]
    depth = np.median([after[i]["depth"] for i in c["ids"]])
    lines += [
        "Size: %d runs in each ensemble (the same sweep file, the same seeds), tip %.3g mm below "
        "the surface; builds `%s` (before) and `%s` (after). ⟨F⟩ is in ⟨m⟩g over the records with "
        "the tip below the surface; ± are 95 %% intervals (Student's t)." % (
            len(c["ids"]), 1e3 * depth, versions(before), versions(after)), "",
        "| run | ⟨F⟩ before | ⟨F⟩ after | after − before | steps before / after |",
        "|---|---|---|---|---|"]
    for i in c["ids"]:
        x, y = before[i], after[i]
        lines.append("| %s | %.4f | %.4f | %+.4f | %d / %d |" % (
            i, x["mean"], y["mean"], y["mean"] - x["mean"], x["steps"], y["steps"]))
    (ma, ha, _), (mb, hb, _) = c["a"], c["b"]
    wd, wh = c["welch"]
    lines += [
        "", "| | before | after |", "|---|---|---|",
        "| ensemble ⟨F⟩ | %.2f ± %.2f | %.2f ± %.2f |" % (ma, ha, mb, hb), "",
        "- after − before: %+.2f ± %.2f ⟨m⟩g (Welch), %+.2f ± %.2f ⟨m⟩g (paired, %d runs); "
        "%d of %d runs gave the same ⟨F⟩ to the last bit." % (wd, wh, pm, ph, n, c["identical"],
                                                           len(c["ids"])),
        "- verdict: %s" % ("the ensembles agree (0 lies in the paired 95 % interval)" if agree else
                           "the ensembles DIFFER (0 lies outside the paired 95 % interval)")]
    if c["only"]:
        lines += ["- left out (done in one directory only): %s" % ", ".join(c["only"])]
    return "\n".join(lines) + "\n", agree


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("before")
    p.add_argument("after")
    p.add_argument("--doc", help="write the Markdown report here (default: stdout)")
    p.add_argument("--title", default="Two builds, one ensemble")
    p.add_argument("--why", default="", help="a paragraph saying what changed between the builds")
    args = p.parse_args()
    before, after = done_runs(args.before), done_runs(args.after)
    text, agree = report(args, before, after, compare(before, after))
    if args.doc:
        with open(args.doc, "w") as f:
            f.write(text)
        print("[ensemble_diff] wrote %s (%s)" % (args.doc, "agree" if agree else "DIFFER"))
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
