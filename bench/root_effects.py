#!/usr/bin/python3
"""The cost of each effect on a root run (issue #10), side by side in one run.

usage: bench/root_effects.py [--reps R] [--steps S] [--depth M] [--report FILE] [--cli PATH]

For every variant of the default run's effect set (elastic, damping, friction, gravity,
root) — one effect added (cohesion f_c = 2 <m>g, root self-contact, root gravity) or taken
away (damping, friction) — `rhizodem_cli bench-run --sample config/samples/reference.sample
--root config/grow_default.yaml --effects ...` plants the default root in the reference
sample's 1500 disks under that effect set, grows it M m deep (untimed), then times S
steps. The variants alternate within each of R reps; the report gives the median CPU ns per
particle-step of each (the timed loop's thread CPU time) with every rep's value, its ratio
to the default set's (the median over the reps of the ratio within a rep, with the range
of those ratios), the soil's and the root's part of it (by the stages' shares of the
timed loop) and the root's sub-step count, which the time-step policy takes from the
effects (without a dashpot the joints' bound is lower). A ratio whose range straddles 1
is reported as within the machine's noise.
The soil kernels and the root's contact kernels are compiled per effect combination
(src/core/force_kernels.cpp, src/core/root_coupling.cpp), so an effect that is off is not
in the code that runs: the default set with root self-contact and root gravity off costs
what the kernel without them costs. Standard library only.
"""
import argparse
import datetime
import json
import os
import statistics
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO, "scripts"))
from study.machine import cpu_model  # noqa: E402
CLI = os.path.join(REPO, ".ws", "devel", "lib", "rhizodem", "rhizodem_cli")
SAMPLE = os.path.join(REPO, "config", "samples", "reference.sample")
GROW = os.path.join(REPO, "config", "grow_default.yaml")
DEFAULT = ["elastic", "damping", "friction", "gravity", "root"]
VARIANTS = [
    ("default", DEFAULT),
    ("- damping", [e for e in DEFAULT if e != "damping"]),
    ("- friction", [e for e in DEFAULT if e != "friction"]),
    ("+ cohesion", DEFAULT + ["cohesion"]),
    ("+ root_self_contact", DEFAULT + ["root_self_contact"]),
    ("+ root_gravity", DEFAULT + ["root_gravity"]),
]


def run(cli, effects, steps, depth):
    cmd = [cli, "bench-run", "--sample", SAMPLE, "--root", GROW, "--effects", ",".join(effects),
           "--depth", str(depth), "--steps", str(steps)]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("[root_effects] error: %s failed (exit %d): %s" % (
            " ".join(cmd), p.returncode, (p.stderr.strip().splitlines() or ["?"])[-1]))
    return json.loads(p.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--steps", type=int, default=40000)
    ap.add_argument("--depth", type=float, default=0.003, help="untimed growth first [m]")
    ap.add_argument("--report", help="write the Markdown table here too")
    ap.add_argument("--cli", default=CLI)
    a = ap.parse_args()
    if a.reps < 1 or a.steps < 1 or not (0 <= a.depth <= 0.03):
        sys.exit("[root_effects] error: --reps and --steps must be >= 1, --depth in [0, 0.03] m")
    if not os.access(a.cli, os.X_OK):
        sys.exit("[root_effects] error: %s is not built (scripts/rhizodem build)" % a.cli)
    results = {name: [] for name, _ in VARIANTS}
    for k in range(a.reps):
        for name, effects in VARIANTS:
            r = run(a.cli, effects, a.steps, a.depth)
            results[name].append(r)
            print("[root_effects] rep %d/%d %-20s %.1f CPU ns/particle-step (root stage %.0f %%)" % (
                k + 1, a.reps, name, r["cpu_ns_per_particle_step"],
                100 * r["root_s"] / r["seconds"]), file=sys.stderr)
    def ns(r):
        return r["cpu_ns_per_particle_step"]

    lines = [
        "| effect set | CPU ns / particle-step: median (each rep) | ratio to default: median "
        "of the reps' (range) | soil / root part [ns] | root contacts | sub-steps |",
        "|---|---|---|---|---|---|",
    ]
    for name, effects in VARIANTS:
        rs = results[name]
        med = statistics.median(ns(r) for r in rs)
        ratios = [ns(r) / ns(d) for r, d in zip(rs, results["default"])]
        share = statistics.median(r["root_s"] / r["seconds"] for r in rs)
        lo, hi = min(ratios), max(ratios)
        ratio = "1" if name == "default" else "%.3f (%.2f–%.2f)%s" % (
            statistics.median(ratios), lo, hi, ", within the noise" if lo < 1 < hi else "")
        lines.append("| %s (%s) | %.1f (%s) | %s | %.1f / %.1f | %d | %d |" % (
            name, "+".join(effects), med, ", ".join("%.1f" % ns(r) for r in rs), ratio,
            med * (1 - share), med * share, rs[-1]["root_contacts"], rs[-1]["substeps"]))
    head = [
        "Effect costs on the default root run: `bench/root_effects.py --reps %d --steps %d "
        "--depth %g` on %s, %s. Each run: the reference sample's %d disks, the default root "
        "grown %.0f mm deep under the effect set (untimed), then %d timed steps of δt = %.3g s; "
        "the variants alternate within each rep; the time is the timed loop's thread CPU time, so that other work on the machine does not count; the root stage share is of the wall time of the stages." % (
            a.reps, a.steps, a.depth, cpu_model(), datetime.date.today().isoformat(),
            results["default"][0]["n"], 1e3 * a.depth, a.steps, results["default"][0]["dt"]),
        "",
    ]
    text = "\n".join(head + lines) + "\n"
    print(text)
    if a.report:
        with open(a.report, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
