#!/usr/bin/python3
"""docs/TIMESTEP_SOILS.md: a knob's coarser levels against its finest, soil by soil.

usage: timestep_soils_doc.py SWEEP_DIR [SWEEP_DIR ...] [--knob time.safety] [--reference V]
                             [--pool SOIL=SAMPLE,SAMPLE ...] [--doc FILE] [--figure PNG]

Each SWEEP_DIR is the output of a sweep whose axes are the knob and root.seed_x, over several
samples (config/study/time_safety_soils.yaml: time.safety 0.1 and 0.3 in six soils, 25 seed
positions each); several directories are read as one (config/study/time_safety_more.yaml:
more seeds for two of the soils; each run of a sample, level and seed in one of them only).
--pool SOIL=A,B reads samples A and B (the same soil prepared from other particle seeds,
config/study/time_safety_samples.yaml) as one soil SOIL: a run is paired with the reference
run of its own sample and seed position, and the pairs of all its samples make one ensemble.
Per soil, the runs of each level are paired with the reference level's
(--reference, default the knob's smallest value in the sweep) by seed position, and the
cap force's ⟨F⟩ and std per run (records with the tip below the surface, in ⟨m⟩g) are
compared as docs/ACCURACY.md compares a knob's levels (scripts/study/accuracy_metrics.py: the
paired difference with its 95 % CI, widened where neighbouring seeds' differences correlate;
'ok' when both whole CIs lie within ±10 % of the reference's value, 'bad' when one is
significant and not within, else 'open' with the seeds that would tell). Also each level's
CPU seconds per run (the growth loop's thread), its steps, its stop reasons, and every run
that failed, with its diagnosis. Nothing is typed in: rerun the sweep and this script.
"""
import argparse
import datetime
import math
import os
import sys
from collections import Counter

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study import accuracy_metrics as am  # noqa: E402
from study import accuracy_report as ar  # noqa: E402
from study import machine, runs_io, stats  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def fail(msg):
    sys.exit("[timestep_soils_doc] error: " + msg)


def parse_pools(items):
    """--pool SOIL=A,B ... -> sample -> soil; a sample in two pools is refused."""
    soil_of = {}
    for item in items or []:
        soil, _, names = item.partition("=")
        samples = [n for n in names.split(",") if n]
        if not soil or not samples:
            fail("--pool %r: allowed: SOIL=SAMPLE,SAMPLE (the samples read as one soil)" % item)
        for n in samples:
            if n in soil_of:
                fail("--pool: sample %s is in two pools (%s and %s)" % (n, soil_of[n], soil))
            soil_of[n] = soil
    return soil_of


def read_runs(sweep_dirs, knob, soil_of=None):
    """soil -> level -> (sample, seed) -> run record; and the failed runs as (run_id, level,
    why). A soil is a sample, or the samples soil_of pools under its name. A run of the same
    sample, level and seed in two directories is refused (which one counts?)."""
    soil_of = soil_of or {}
    table, failed, versions, where = {}, [], set(), {}
    for sweep_dir in sweep_dirs:
        if not os.path.isdir(os.path.join(sweep_dir, "runs")):
            fail("%s has no runs/ directory (not a sweep output)" % sweep_dir)
        runs, problems = runs_io.discover(sweep_dir)
        failed += [(name, None, "%s: %s" % (status, why)) for name, status, why in problems]
        for r in runs:
            if knob not in r.overrides or "root.seed_x" not in r.overrides:
                fail("run %s does not set %s and root.seed_x (the sweep's axes must be both)"
                     % (r.run_id, knob))
            level, seed = float(r.overrides[knob]), float(r.overrides["root.seed_x"])
            key = (r.sample, level, seed)
            if key in where:
                fail("sample %s, %s = %g, root.seed_x = %g is run twice: %s and %s; allowed: each "
                     "run in one directory" % (r.sample, knob, level, seed, where[key], r.dir))
            where[key] = r.dir
            status, why = runs_io.read_status(r.dir)
            if status != "done":
                failed.append((r.run_id, level, "%s: %s" % (status, why)))
                continue
            try:
                series = runs_io.load_series(r)
            except runs_io.BadRun as e:
                failed.append((r.run_id, level, "unreadable: %s" % e))
                continue
            with open(os.path.join(r.dir, "summary.yaml")) as f:
                summ = yaml.safe_load(f) or {}
            versions.add(str(summ.get("code_version", "?")))
            st = stats.run_stats(series.force_mg)
            soil = soil_of.get(r.sample, r.sample)
            table.setdefault(soil, {}).setdefault(level, {})[(r.sample, seed)] = {
                "F": st["mean_mg"], "std": st["std_mg"], "cpu": float(summ.get("cpu_seconds") or 0),
                "steps": int(summ.get("steps") or 0), "stop": str(summ.get("stop_reason", "?")),
                "dt": float(summ.get("dt") or 0), "particles": int(summ.get("particles") or 0)}
    if not table:
        fail("no finished run in %s" % ", ".join(sweep_dirs))
    missing = sorted(set(soil_of) - {s for lv in table.values() for runs in lv.values()
                                     for s, _ in runs})
    if missing:
        fail("--pool names sample(s) %s with no finished run in %s" % (", ".join(missing),
                                                                     ", ".join(sweep_dirs)))
    return table, failed, versions


def compare(levels, ref_level):
    """Per level: values, errors against the reference (paired on the seeds both have), verdict."""
    ref_runs = levels[ref_level]
    out = {}
    for level, runs in sorted(levels.items()):
        seeds = sorted(set(runs) & set(ref_runs)) if level != ref_level else sorted(runs)
        vals = {k: am.mean_ci([runs[s][k] for s in seeds]) for k in ("F", "std")}
        row = {"seeds": seeds, "values": {"mean": vals["F"], "std": vals["std"]},
               "cpu": am.median([runs[s]["cpu"] for s in runs]),
               "steps": am.median([runs[s]["steps"] for s in runs]),
               "dt": am.median([runs[s]["dt"] for s in runs]),
               "stops": Counter(runs[s]["stop"] for s in runs), "n_done": len(runs)}
        if level != ref_level:
            ref = {s: ref_runs[s] for s in seeds}
            row["errors"] = {k: am.difference({s: runs[s][k] for s in seeds},
                                              {s: ref[s][k] for s in seeds}) for k in ("F", "std")}
            row["within"] = am.seeds_within({s: runs[s]["F"] for s in seeds},
                                            {s: ref[s]["F"] for s in seeds})
        out[level] = row
    ref_row = dict(out[ref_level])
    for level, row in out.items():
        if level == ref_level:
            continue
        # the reference's values over the same seeds, the scale of the ±10 % tolerance
        ref_vals = {k: am.mean_ci([ref_runs[s][k] for s in row["seeds"]]) for k in ("F", "std")}
        scale = {"values": {"mean": ref_vals["F"], "std": ref_vals["std"]}}
        row["ref_values"] = scale["values"]
        row["verdict"] = am.verdict(row, scale, ("F", "std"))
        row["need"] = am.seeds_needed(row, scale) if row["verdict"] == "open" else None
        row["cost"] = row["cpu"] / ref_row["cpu"] if ref_row["cpu"] else float("nan")
    return out


def pm(v, ci, fmt="%.3g"):
    if v is None or not math.isfinite(v):
        return "–"
    return (fmt % v) + (" ± " + "%.2g" % ci if ci is not None and math.isfinite(ci) else "")


def relative(e, scale):
    """An error's whole CI as a fraction of the scale: the largest |diff ± ci| / |scale|."""
    if not scale or not math.isfinite(e["diff"]) or not math.isfinite(e["ci"]):
        return float("nan")
    return (abs(e["diff"]) + e["ci"]) / abs(scale)


def write_figure(results, knob, ref_level, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    names = list(results)
    fig, ax = plt.subplots(figsize=(7.5, 3.8))
    ax.axhspan(-10, 10, color="0.9", label="±10 %% of %s = %g" % (knob, ref_level))
    ax.axhline(0, color="0.5", lw=0.8)
    marks = {"F": ("o", "⟨F⟩"), "std": ("s", "std of F")}
    others = sorted({lv for name in names for lv in results[name] if lv != ref_level})
    for j, key in enumerate(("F", "std")):
        for lv_i, level in enumerate(others):
            xs, ys, es = [], [], []
            for i, name in enumerate(names):
                r = results[name].get(level)
                if not r or "errors" not in r:
                    continue
                scale = r["ref_values"]["mean" if key == "F" else "std"][0]
                e = r["errors"][key]
                xs.append(i + (j - 0.5) * 0.25 + lv_i * 0.08)
                ys.append(100 * e["diff"] / scale)
                es.append(100 * e["ci"] / scale)
            ax.errorbar(xs, ys, yerr=es, fmt=marks[key][0], capsize=3,
                        label="%s at %s = %g" % (marks[key][1], knob, level))
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels(["%s\n%s seeds" % (n, "/".join(
        "%d" % len(results[n][lv]["seeds"]) for lv in others if lv in results[n]))
        for n in names], fontsize=8)
    ax.set_xlabel("seeds paired with the reference, level by level (%s)"
                  % ", ".join("%g" % lv for lv in others), fontsize=8)
    ax.set_ylabel("difference from %s = %g [%%]" % (knob, ref_level))
    ax.set_title("paired by seed position, 95 % CIs", fontsize=9)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def report(args, table, failed, versions, results):
    knob, ref = args.knob, args.ref_level
    n_runs = sum(len(s) for lv in table.values() for s in lv.values())
    cpu_h = sum(r["cpu"] for lv in table.values() for s in lv.values() for r in s.values()) / 3600
    keys = {k for lv in table.values() for runs in lv.values() for k in runs}
    seeds = sorted({x for _, x in keys})
    samples = sorted({name for name, _ in keys})
    counts = sorted({sum(1 for name, _ in keys if name == s) for s in samples})
    per_sample = "%d" % counts[0] if len(counts) == 1 else "%d–%d" % (counts[0], counts[-1])
    pooled = {soil: sorted({name for runs in lv.values() for name, _ in runs})
              for soil, lv in table.items()}
    pooled = {soil: names for soil, names in pooled.items() if names != [soil]}
    lines = [
        "# %s across soils" % knob, "",
        "Made by `scripts/timestep_soils_doc.py %s` on %s (%s) from real runs (code %s); nothing "
        "typed in." % (" ".join(args.sweep_dirs + ["--pool " + p for p in args.pool or []]),
                       datetime.date.today().isoformat(), machine.cpu_model(),
                       ", ".join(sorted(versions))), "",
        "Size of the runs: %d finished runs in %d samples, %s seed positions per sample "
        "(root.seed_x %g … %g), %.2f CPU-hours of growth loops; %d run%s did not finish (listed "
        "below)." % (n_runs, len(samples), per_sample, seeds[0], seeds[-1], cpu_h, len(failed),
                     "" if len(failed) == 1 else "s"), ""]
    if pooled:
        lines += ["Soils read as one from several samples (the same soil prepared from other "
                  "particle seeds; each run paired with its own sample's reference run): " +
                  "; ".join("%s: %s" % (soil, ", ".join(names)) for soil, names in
                            sorted(pooled.items())) + ".", ""]
    lines += [
        "Each sample's runs at %s = %g are the reference; every other level is paired with them "
        "by seed position (the same sample, the same root start). An error is the mean paired "
        "difference with its 95 %% CI (widened where neighbouring seeds' differences correlate, "
        "r > 0; '(r …)' gives that correlation); `*` marks a significant one. Verdict as in "
        "docs/ACCURACY.md: **ok** when the "
        "whole CIs of the ⟨F⟩ and std errors lie within ±10 %% of the reference's values, "
        "**bad** when one is significant and not within, **open** otherwise (the seeds that "
        "would tell, if the differences kept these seeds' mean and spread). ⟨F⟩ and std per "
        "run: the cap force with the tip below the surface, in ⟨m⟩g. Cost: median CPU seconds "
        "of a run's growth loop." % (knob, ref), "",
        "| soil | disks | %s | runs done | stop reasons | δt [s] | CPU s/run | cost / %g | "
        "⟨F⟩ [⟨m⟩g] | ⟨F⟩ error | std [⟨m⟩g] | std error | (error + CI) / value, the larger | "
        "seeds within ±10 %% | verdict |" % (knob, ref),
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, levels in results.items():
        for level in sorted(levels, key=lambda lv: (lv != ref, lv)):
            r = levels[level]
            disks = next(iter(table[name][level].values()))["particles"]
            stops = ", ".join("%s %d" % kv for kv in sorted(r["stops"].items()))
            head = "| %s | %d | %s | %d | %s | %.3g | %.3g | " % (
                name, disks, "%g (reference)" % level if level == ref else "%g" % level,
                r["n_done"], stops, r["dt"], r["cpu"])
            if level == ref:
                lines.append(head + "1.00 | %s | 0 | %s | 0 | – | – | – |" % (
                    pm(*r["values"]["mean"][:2]), pm(*r["values"]["std"][:2])))
                continue
            eF, es = r["errors"]["F"], r["errors"]["std"]
            worst = max(relative(eF, r["ref_values"]["mean"][0]),
                        relative(es, r["ref_values"]["std"][0]))
            verdict = r["verdict"]
            if verdict == "open" and r["need"] is not None:
                verdict += " (%s seeds would tell)" % ("no number of" if r["need"] == math.inf
                                                       else r["need"])
            lines.append(head + "%.2f | %s | %s | %s | %s | %.1f %% | %d/%d | **%s** |" % (
                r["cost"], pm(*r["values"]["mean"][:2]), ar.err_text(eF),
                pm(*r["values"]["std"][:2]), ar.err_text(es), 100 * worst,
                r["within"][0], r["within"][1], verdict))
    verdicts = Counter(r["verdict"] for lv in results.values() for k, r in lv.items() if k != ref)
    lines += ["", "Verdicts: " + ", ".join("%s %d" % kv for kv in sorted(verdicts.items())) +
              " of %d soil–level pairs." % sum(verdicts.values()), ""]
    if args.figure:
        rel = os.path.relpath(os.path.abspath(args.figure), os.path.dirname(os.path.abspath(args.doc))) \
            if args.doc else args.figure
        lines += ["![%s across soils](%s)" % (knob, rel), ""]
    lines += ["## Runs that did not finish", ""]
    if failed:
        lines += ["| run | %s | diagnosis |" % knob, "|---|---|---|"]
        lines += ["| %s | %s | %s |" % (rid, "–" if lv is None else "%g" % lv, why.replace("|", "/"))
                  for rid, lv, why in sorted(failed)]
    else:
        lines.append("None: every run finished.")
    lines.append("")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep_dirs", nargs="+", metavar="SWEEP_DIR")
    ap.add_argument("--knob", default="time.safety")
    ap.add_argument("--reference", type=float, help="the reference level (default: the smallest)")
    ap.add_argument("--pool", action="append", metavar="SOIL=SAMPLE,SAMPLE",
                    help="read these samples as one soil (repeatable)")
    ap.add_argument("--doc", help="write the Markdown here (default: stdout)")
    ap.add_argument("--figure", help="the figure of the errors (PNG)")
    args = ap.parse_args()
    table, failed, versions = read_runs(args.sweep_dirs, args.knob, parse_pools(args.pool))
    all_levels = sorted({lv for s in table.values() for lv in s})
    args.ref_level = args.reference if args.reference is not None else all_levels[0]
    results = {}
    for name, levels in table.items():
        if args.ref_level not in levels or len(levels) < 2:
            fail("sample %s has no finished run at %s = %g and another level to compare (levels: %s)"
                 % (name, args.knob, args.ref_level, ", ".join("%g" % v for v in sorted(levels))))
        results[name] = compare(levels, args.ref_level)
    if args.figure:
        write_figure(results, args.knob, args.ref_level, args.figure)
    text = report(args, table, failed, versions, results)
    if args.doc:
        with open(args.doc, "w") as f:
            f.write(text)
        print("[timestep_soils_doc] wrote %s" % args.doc)
    else:
        print(text)


if __name__ == "__main__":
    main()
