#!/usr/bin/python3
"""docs/TIMESTEP_PREPARATIONS.md: sample preparations at two or more time.safety levels.

usage: prep_safety_doc.py [--scenes A.yaml,B.yaml] [--levels 0.1,0.3] [--seeds 1:12]
                          [-o runs/prep_safety] [--jobs 2] [--doc FILE]

Prepares each sample scene (`rhizodem_cli prepare`) at each time.safety level for each
particles.seed (the radii draw), reusing samples already prepared from the same scene in
OUT, and compares the levels seed by seed as docs/ACCURACY.md compares the preparation
criterion (scripts/study/accuracy_runs.run_prep, accuracy_metrics.evaluate): Φ and Z, the
paired difference from the smallest level with its 95 % CI, the steps and wall seconds of a
preparation. A level's change is **within the spread** when the whole CI of its Φ error and
of its Z error lies within one standard deviation of the reference level's Φ (Z) between
samples (the change is shown smaller than how much two samples of the soil differ), **differs**
when one is significant beyond it, and **open** otherwise.
"""
import argparse
import datetime
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study import accuracy_metrics as am  # noqa: E402
from study import accuracy_report as ar  # noqa: E402
from study import accuracy_runs as arun  # noqa: E402
from study import cli_args, machine, plan as plan_mod  # noqa: E402
from study.accuracy_knobs import Knob  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = ["config/reference_sample.yaml", "config/study/samples/d42.yaml",
          "config/study/samples/cohesion2.yaml", "config/study/samples/cohesion25.yaml",
          "config/study/samples/d16.yaml"]


def fail(msg):
    sys.exit("[prep_safety_doc] error: " + msg)


def parse_levels(text):
    try:
        return cli_args.number_list(text, "--levels", 0, 1, 2, "level")
    except ValueError as e:
        fail(str(e))


def parse_seeds(text):
    try:
        return cli_args.seed_list(text, "--seeds", 2)
    except ValueError as e:
        fail(str(e))


def verdict(row, ref):
    out = "within the spread"
    for f in ("phi", "z"):
        e, sd = row["errors"][f], spread(ref["values"][f])
        if not (math.isfinite(sd) and math.isfinite(e["ci"])):
            return "open"
        if abs(e["diff"]) + e["ci"] <= sd:
            continue
        if e.get("significant"):
            return "differs"
        out = "open"
    return out


def spread(vals):
    """The standard deviation between samples, from mean_ci's (mean, half-width, n)."""
    m, ci, n = vals
    return ci * math.sqrt(n) / am.t_quantile(n - 1) if n > 1 and math.isfinite(ci) else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", default=",".join(SCENES))
    ap.add_argument("--levels", default="0.1,0.3")
    ap.add_argument("--seeds", default="1:12", help="particles.seed values: FIRST:LAST or a list")
    ap.add_argument("-o", "--out", default=os.path.join(REPO, "runs", "prep_safety"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--doc", help="write the Markdown here (default: stdout)")
    args = ap.parse_args()
    levels, seeds = parse_levels(args.levels), parse_seeds(args.seeds)
    if args.jobs < 1:
        fail("--jobs %d: must be >= 1" % args.jobs)
    cli = plan_mod.default_cli()
    if not os.access(cli, os.X_OK):
        fail("rhizodem_cli not found at %s (set RHIZODEM_CLI, or `scripts/rhizodem build`)" % cli)
    scenes = [s.strip() for s in args.scenes.split(",") if s.strip()]
    for s in scenes:
        if not os.path.isfile(os.path.join(REPO, s) if not os.path.isabs(s) else s):
            fail("--scenes: %s does not exist" % s)
    knob = Knob("time.safety", "prep", levels, levels[0], levels,
                "δt of the preparation as a fraction of the stable bound")
    lines, totals = [], {"samples": 0, "wall": 0.0}
    for s in scenes:
        path = s if os.path.isabs(s) else os.path.join(REPO, s)
        name = os.path.basename(path)[:-len(".yaml")]
        cfg = {"cli": cli, "sample_scene": path}
        print("[prep_safety_doc] %s: %d levels x %d seeds" % (name, len(levels), len(seeds)), flush=True)
        data = arun.run_prep(knob, levels, seeds, cfg, os.path.join(args.out, name), args.jobs)
        default = arun.scene_value(arun.read_yaml(path), "time.safety")
        rows = am.evaluate(levels, levels[0], default, data, kind="prep")
        for recs in data.values():
            for r in recs.values():
                if "failed" not in r:
                    totals["samples"] += 1
                    totals["wall"] += r.get("wall") or 0.0
        ref = rows[0]
        lines += ["## %s" % name, "", "`%s`, particles.seed %s; time.safety in the scene file: %s."
                  % (os.path.relpath(path, REPO), args.seeds,
                     default if default is not None else "not set (the code's default)"), ""]
        lines += ar.prep_table(knob, rows)
        lines += ["", "| time.safety | steps (median) | Φ between samples (sd) | Z between samples (sd) "
                  "| verdict against the spread |", "|---|---|---|---|---|"]
        for r in rows:
            steps = am.median([x.get("steps") for x in data.get(r["value"], {}).values()
                               if "failed" not in x])
            lines.append("| %g%s | %s | %.2g | %.2g | %s |" % (
                r["value"], " (reference)" if r["reference"] else "",
                "%.3g" % steps if steps else "–", spread(r["values"]["phi"]),
                spread(r["values"]["z"]), "–" if r["reference"] else "**%s**" % verdict(r, ref)))
        lines.append("")
    head = [
        "# time.safety in the preparations", "",
        "Made by `scripts/prep_safety_doc.py --levels %s --seeds %s` on %s (%s) from real "
        "preparations; nothing typed in." % (args.levels, args.seeds, datetime.date.today().isoformat(),
                                           machine.cpu_model()), "",
        "Size: %d samples prepared, %d scenes × %d levels × %d particle seeds, %.2f hours of "
        "preparation wall time (%d at a time: each preparation's wall clock includes its "
        "neighbour's share of the machine)." % (totals["samples"], len(scenes), len(levels),
                                                len(seeds), totals["wall"] / 3600, args.jobs), "",
        "Each sample is prepared from the lattice to the equilibrium criterion of its scene "
        "(settle.*) with δt = time.safety × the stable bound. Errors are paired by particle seed "
        "(the same radii and the same lattice; the sedimentation is chaotic, so the packings "
        "part), against the smallest level, with 95 % CIs (`*`: significant). The verdict "
        "compares each error's whole CI with the standard deviation of Φ (Z) between the "
        "reference level's samples: **within the spread** when both lie within it.", ""]
    text = "\n".join(head + lines)
    if args.doc:
        with open(args.doc, "w") as f:
            f.write(text)
        print("[prep_safety_doc] wrote %s" % args.doc)
    else:
        print(text)


if __name__ == "__main__":
    main()
