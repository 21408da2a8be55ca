#!/usr/bin/python3
"""docs/FAST_ROOT_BEDS.md: the hard case of a root pushed fast through a small bed, in many beds.

usage: fast_root_beds.py [--levels 0.3,0.4] [--seeds 1:16] [--rates 2,10]
                         [-o runs/fast_root_beds] [--doc FILE]

docs/HARD_CASES_SAFETY_04.md found the roots pushed at 2 and 10 m/s through the 200-disk bed of
the hard-case tests (test/test_hard_cases.cpp, FastRoot) stable with the default time.safety
0.3 and stopped on the root's overlap guard with 0.4. Their δt is the growth's cap (the tip
advances at most 0.01 min(R_min, R_r) per step), the same under both levels; what the level
changes is the bed, which the test prepares at the default. This script separates the two:
for each particles.seed it prepares the bed (config/reference_sample.yaml with 200 disks in
10 columns, as test::smallSample) at each level, grows the test's root (root.growth_rate U,
root.element_length 0.1 m, 2 mm deep) in it at every level, and counts per preparation level
how the runs end: at the depth, or stopped cleanly on the overlap guard (the CLI's exit 3 and
"above diagnostics.max_overlap"), anything else being a failure. Runs in the same bed at two
levels are compared bit for bit (cap_force.csv and root_final.csv).
"""
import argparse
import datetime
import math
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study import cli_args, machine, plan as plan_mod  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BED = "config/reference_sample.yaml"
GROW = "config/grow_default.yaml"
BED_SET = "particles.count=200,particles.columns=10"
GUARD = re.compile(r"overlaps particle \d+ by ([0-9.e+-]+) min\(R_min, R_r\), above "
                   r"diagnostics.max_overlap = ([0-9.e+-]+)")


def fail(msg):
    sys.exit("[fast_root_beds] error: " + msg)


def number_list(text, key, lo, hi, noun):
    try:
        return cli_args.number_list(text, key, lo, hi, 1, noun)
    except ValueError as e:
        fail(str(e))


def parse_seeds(text):
    try:
        return cli_args.seed_list(text, "--seeds", 1)
    except ValueError as e:
        fail(str(e))


def wilson(k, n, z=1.96):
    """95 % Wilson interval of a fraction k / n."""
    if n == 0:
        return float("nan"), float("nan")
    p, d = k / n, 1 + z * z / n
    mid, half = (p + z * z / (2 * n)) / d, z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return max(0.0, mid - half), min(1.0, mid + half)


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True)


def prepare(cli, out, seed, level):
    """The bed, prepared anew by this build (a tenth of a second: nothing is reused)."""
    path = os.path.join(out, "bed_s%d_safety%g.sample" % (seed, level))
    r = run([cli, "prepare", os.path.join(REPO, BED), "-o", path, "--quiet", "--overwrite", "--set",
             "%s,particles.seed=%d,time.safety=%g" % (BED_SET, seed, level)])
    if r.returncode != 0:
        fail("preparing %s failed (exit %d): %s" % (path, r.returncode, r.stderr.strip()[-400:]))
    return path


def grow(cli, bed, out_dir, rate, level):
    """('depth' | 'guard' | 'failed', overlap / guard or None, steps or None, message); the
    run's folder is emptied first, so that no earlier run's summary is read as this one's."""
    shutil.rmtree(out_dir, ignore_errors=True)
    r = run([cli, "grow", os.path.join(REPO, GROW), "--sample", bed, "-o", out_dir, "--quiet",
             "--set", "root.growth_rate=%g,root.element_length=0.1,root.max_depth=0.002,"
             "time.safety=%g" % (rate, level)])
    m = GUARD.search(r.stderr)
    steps = re.search(r"at step (\d+)", r.stderr)
    if r.returncode == 0:
        with open(os.path.join(out_dir, "summary.yaml")) as f:
            n = re.search(r"^steps: (\d+)", f.read(), re.M)
        return "depth", None, int(n.group(1)) if n else None, ""
    if r.returncode == 3 and m:
        return "guard", float(m.group(1)) / float(m.group(2)), int(steps.group(1)), ""
    return "failed", None, None, "exit %d: %s" % (r.returncode, r.stderr.strip()[-300:])


def substeps(res, seeds, levels, rate, level):
    """'joint, contacts' sub-step counts of the first finished run at this rate and level."""
    for s in seeds:
        for p in levels:
            try:
                with open(os.path.join(res[(s, p, rate, level)][4], "summary.yaml")) as f:
                    text = f.read()
            except OSError:
                continue
            j = re.search(r"^substeps: (\d+)", text, re.M)
            c = re.search(r"^contact_substeps: (\d+)", text, re.M)
            if j and c:
                return "%s, %s" % (j.group(1), c.group(1))
    return "?"


def same_bits(a, b):
    for name in ("cap_force.csv", "root_final.csv"):
        try:
            with open(os.path.join(a, name), "rb") as fa, open(os.path.join(b, name), "rb") as fb:
                if fa.read() != fb.read():
                    return False
        except OSError:
            return False
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--levels", default="0.3,0.4", help="time.safety levels, a comma list")
    ap.add_argument("--seeds", default="1:16", help="particles.seed values: FIRST:LAST or a list")
    ap.add_argument("--rates", default="2,10", help="root.growth_rate values [m/s], a comma list")
    ap.add_argument("-o", "--out", default=os.path.join(REPO, "runs", "fast_root_beds"))
    ap.add_argument("--doc", help="write the Markdown here (default: stdout)")
    args = ap.parse_args()
    levels = number_list(args.levels, "--levels", 0, 1, "level")
    rates = number_list(args.rates, "--rates", 0, 10, "rate")
    seeds = parse_seeds(args.seeds)
    cli = plan_mod.default_cli()
    if not os.access(cli, os.X_OK):
        fail("rhizodem_cli not found at %s (set RHIZODEM_CLI, or `scripts/rhizodem build`)" % cli)
    os.makedirs(args.out, exist_ok=True)
    res, failures = {}, []
    for seed in seeds:
        for prep in levels:
            bed = prepare(cli, args.out, seed, prep)
            for rate in rates:
                for lv in levels:
                    d = os.path.join(args.out, "s%d_bed%g_u%g_safety%g" % (seed, prep, rate, lv))
                    res[(seed, prep, rate, lv)] = out = grow(cli, bed, d, rate, lv) + (d,)
                    if out[0] == "failed":
                        failures.append((d, out[3]))
        print("[fast_root_beds] seed %d done" % seed, flush=True)
    lines = ["# A fast root in many beds", "",
             "Made by `scripts/fast_root_beds.py --levels %s --seeds %s --rates %s` on %s (%s) from "
             "real runs (%s); nothing typed in." % (
                 args.levels, args.seeds, args.rates, datetime.date.today().isoformat(),
                 machine.cpu_model(), code_versions(res)), "",
             "The bed: `%s` with `%s`, particles.seed 1 … as listed, prepared at each time.safety "
             "level; the root: `%s` with root.growth_rate U, root.element_length 0.1 m, 2 mm deep "
             "(the hard-case test FastRoot). %d beds × %d preparation levels × %d rates × %d run "
             "levels = %d runs. A run ends at the depth or stopped cleanly on the root's overlap "
             "guard (its overlap / the guard in brackets); nothing else is allowed." % (
                 BED, BED_SET, GROW, len(seeds), len(levels), len(rates), len(levels), len(res)), "",
             "## How the runs end, by the level the bed was prepared at", "",
             "| U [m/s] | bed prepared at | root run at | at the depth | stopped on the guard | "
             "fraction stopped (95 % Wilson interval) | failed |", "|---|---|---|---|---|---|---|"]
    for rate in rates:
        for prep in levels:
            for lv in levels:
                outs = [res[(s, prep, rate, lv)] for s in seeds]
                guard = [o[1] for o in outs if o[0] == "guard"]
                lo, hi = wilson(len(guard), len(outs))
                lines.append("| %g | %g | %g | %d | %d%s | %.2f (%.2f … %.2f) | %d |" % (
                    rate, prep, lv, sum(o[0] == "depth" for o in outs), len(guard),
                    " (%.3f … %.3f)" % (min(guard), max(guard)) if guard else "",
                    len(guard) / len(outs), lo, hi, sum(o[0] == "failed" for o in outs)))
    beds = [(s, p, r) for s in seeds for p in levels for r in rates]
    lines += ["", "## The same bed at two levels", "",
              "Each bed (seed, preparation level, U) grown at two time.safety levels: in how many "
              "the two runs give the same bits (cap force and final root) and end the same way. "
              "Where U caps δt, time.safety enters a run only through its sub-step counts (the "
              "joint's and the root contacts', each the fewest whose sub-step is at most the level "
              "× its bound; `substeps`, `contact_substeps` in summary.yaml).", "",
              "| levels | beds | same bits | same ending | sub-steps (joint, root contacts) |",
              "|---|---|---|---|---|"]
    for i, a in enumerate(levels):
        for b in levels[i + 1:]:
            bits = sum(same_bits(res[(s, p, r, a)][4], res[(s, p, r, b)][4]) for s, p, r in beds)
            ending = sum(res[(s, p, r, a)][0] == res[(s, p, r, b)][0] for s, p, r in beds)
            lines.append("| %g, %g | %d | %d | %d | %s |" % (
                a, b, len(beds), bits, ending, "; ".join(
                    "U %g: %s" % (r, ", ".join("%s at %g" % (substeps(res, seeds, levels, r, lv), lv)
                                               for lv in (a, b))) for r in rates)))
    lines += ["", "## Bed by bed", "",
              "The root grown at time.safety %g in each bed (the other levels end the same way "
              "where the table above says so)." % levels[0], "",
              "| particles.seed | U [m/s] | " + " | ".join("bed at %g" % p for p in levels) + " |",
              "|---|---|" + "---|" * len(levels)]
    for s in seeds:
        for rate in rates:
            cells = []
            for p in levels:
                o = res[(s, p, rate, levels[0])]
                cells.append("depth (%d steps)" % o[2] if o[0] == "depth" else
                             "guard %.3f (step %d)" % (o[1], o[2]) if o[0] == "guard" else "failed")
            lines.append("| %d | %g | %s |" % (s, rate, " | ".join(cells)))
    if failures:
        lines += ["", "## Failures", ""] + ["- %s: %s" % f for f in failures]
    lines.append("")
    text = "\n".join(lines)
    if args.doc:
        with open(args.doc, "w") as f:
            f.write(text)
        print("[fast_root_beds] wrote %s" % args.doc)
    else:
        print(text)
    if failures:
        sys.exit(1)


def code_versions(res):
    """The code versions the finished runs' summaries name."""
    found = set()
    for o in res.values():
        try:
            with open(os.path.join(o[4], "summary.yaml")) as f:
                m = re.search(r"^code_version: (\S+)", f.read(), re.M)
        except OSError:
            continue
        if m:
            found.add(m.group(1))
    return "code " + ", ".join(sorted(found)) if found else "no run finished"


if __name__ == "__main__":
    main()
