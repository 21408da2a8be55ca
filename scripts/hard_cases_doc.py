#!/usr/bin/python3
"""Make docs/HARD_CASES.md from the tests that check the hard cases.

usage: hard_cases_doc.py [--bin DIR] [-o docs/HARD_CASES.md] [--only NAME ...]

Runs the hard-case gtest binaries (test_hard_cases, test_step_stability,
test_root_stability, test_growth_limits; built by `scripts/rhizodem build`
plus `cd .ws && catkin_make tests`, or by `scripts/rhizodem test`), reads
each case's HARDCASE line from their output and each test's result and time
from --gtest_output=xml, and writes the page: every case, what it is, what
is expected, the outcome measured, the margin, its size and the test that
checks it, with the build type, the CPU and the date. Exits 1 if a test
failed (the page is written anyway and says so).
"""
import argparse
import datetime
import os
import re
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study import machine  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
BINARIES = ["test_hard_cases", "test_step_stability", "test_root_stability", "test_growth_limits"]

# What each case is and what is expected of it, by the HARDCASE name (a
# regular expression, first match wins).
CASES = [
    (r"initial_overlap_0\.2Rmin", "the 200-disk settled bed with every radius grown so that its largest overlap is 0.2 R_min",
     "stable: disks thrown up, back at rest (mean speed < 0.05 sqrt(g<d>)), overlaps under the guard"),
    (r"fired_particle_mature", "a 3 mm disk fired sideways at 10 sqrt(g<d>) at a mature element of a 4-element root",
     "stable: the disk bounces back, the root overlap stays under the guard"),
    (r"fired_particle_meristem", "the same disk fired at the meristem just after it was born (the lightest root body)",
     "stable: the disk bounces back, the root overlap stays under the guard"),
    (r"cohesive_clump_0mg", "a root growing into an 18-disk hexagonal clump on the floor, no cohesion (the control)",
     "stable: the root goes through to its depth"),
    (r"cohesive_clump_(\d+)mg", "a root growing into the same clump bonded by an adhesion of {0} <m>g",
     "penetrated (tip > 0.5 <d> into the clump), then to its depth or a clean stop naming the root body and the overlap"),
    (r"size_ratio_10_default_root", "the default root (d = 1 mm) in a bed with R_max/R_min = 10 (R_min = 0.2 mm)",
     "refused: root.gap_ratio, d_gap/2 not less than the smallest particle radius"),
    (r"size_ratio_10_root", "a 0.5 mm root growing 4 mm in a 60-disk bed with R_max/R_min = 10 (every third disk at R_min)",
     "stable: reaches its depth, overlaps under the guard"),
    (r"kn_1e4_deep_bed", "the 200-disk bed (20 rows) re-equilibrated at K_n = 1e4 N/m",
     "clean stop: a disk on the floor above the overlap guard, 'K_n too soft for the load'"),
    (r"kn_1e(\d)", "an 80-disk bed at K_n = 1e{0} N/m with its automatic dt, then a root growing 2 mm",
     "stable; dt * sqrt(K_n) the same for every K_n (soil alone and with the root)"),
    (r"root_at_side_wall", "a root whose seed touches the left wall, growing 5 mm down along it in the 200-disk bed",
     "stable: reaches its depth, stays in the box"),
    (r"root_seeded_in_side_wall", "root.seed_x = 0: the seed's centre on the left wall",
     "refused before the first step: root.seed_x with its allowed range [R_r/W, 1 − R_r/W]"),
    (r"zero_gravity_scene_file", "gravity: 0 in a scene file", "refused: gravity out of range (0, 1000]"),
    (r"zero_gravity_tau_over_tg", "core API, scene.gravity = 0, growth rate from root.tau_over_tg (t_g infinite)",
     "refused: root.growth_rate must be given when gravity is 0"),
    (r"zero_gravity_settle", "core API, scene.gravity = 0, settling a sample", "refused: settling needs gravity > 0"),
    (r"zero_gravity_root", "core API, scene.gravity = 0, root.growth_rate = 0.05 m/s through a weightless 60-disk cloud",
     "stable: reaches 5 mm, summary without inf/nan"),
    (r"weightless_no_gravity_effect", "a scene without the gravity effect (weightless soil, t_g from the nominal g), root through a 60-disk cloud",
     "stable: reaches 5 mm"),
    (r"soil_contact_(un)?damped_0\.8x_bound", "a disk squeezed between two fixed disks at 0.8 x the soil-contact bound",
     "stable: the oscillation keeps its amplitude"),
    (r"soil_contact_(un)?damped_1\.5x_bound", "the same at 1.5 x the bound",
     "clean stop within a few steps naming particle 1 and the overlap"),
    (r"joint_spring_0\.8x_bound", "a 5-element root in empty space, one joint sub-step at 0.8 x the joint bound, one element spun",
     "stable"),
    (r"joint_spring_1\.5x_bound", "the same at 1.5 x the joint bound", "clean stop naming the root bodies of the stretched joint"),
    (r"root_contact_soil_step_0\.8x_bound", "a meristem squeezed between two fixed disks at 0.8 x the root-contact bound, the root on the soil's step (time.root_respa 0)", "stable"),
    (r"root_contact_soil_step_1\.5x_bound", "the same at 1.5 x the bound", "clean stop naming root body 1, the particle and the overlap"),
    (r"root_contact_substepped_0\.8x_bound", "the same meristem with the root contacts on the sub-step level (time.root_respa 1), one sub-step at 0.8 x the root-contact bound", "stable"),
    (r"root_contact_substepped_1\.5x_bound", "the same at 1.5 x the bound", "clean stop naming root body 1, the particle and the overlap"),
    (r"settled_bed_safe_fraction", "the 200-disk settled bed at the safe fraction of its bound",
     "stays at rest (kinetic energy < 2 x the one at 0.1 x the bound)"),
    (r"settled_bed_0\.8x_bound", "the same bed at 0.8 x its bound (time.unsafe)",
     "heats up silently (> 100 x), the reason a user-given dt is held to the safe fraction"),
    (r"root_kb_([0-9.e-]+)_in_soil", "a root with K_b = {0} N m growing in the 200-disk bed", "stable: depth (or max_time if very soft)"),
    (r"root_kb_ratio_1e4", "old joints 1e4 x stiffer than the meristem's, in the 200-disk bed", "stable, sub-stepped joints"),
    (r"soft_root_on_the_floor", "a soft root (K_b = 0.01) grown against the floor", "stable: buckles sideways"),
    (r"stiff_root_on_the_floor", "a stiff root (K_b = 1) grown against the floor", "clean stop: 'overlaps the floor'"),
    (r"root_squeezed_along_a_wall", "a root in a 1.05 mm channel between the wall and a fixed disk", "stable: gets through"),
    (r"jammed_root", "a root with no room between the wall and a fixed disk", "clean stop naming the root body, particle 0 and max_overlap"),
    (r"grain_trapped_between_root_and_wall", "a free grain against the wall, half in the root's path", "stable, the grain stays in the box"),
    (r"element_length_1e-9", "root.element_length: 1e-9 in the bundled sample, as a new user would try",
     "refused with the bound root.element_length >= 100 growth steps"),
    (r"growth_rate_10_m_per_s", "u_g = 10 m/s in empty space, the automatic δt",
     "stable: δt capped where the tip advances 0.01 min(R_min, R_r) per step"),
    (r"growth_rate_10_m_per_s_given_dt", "u_g = 10 m/s with time.dt given (the default rate's automatic δt)",
     "refused: the tip may advance at most 0.01 min(R_min, R_r) per step"),
    (r"fast_root_([0-9.]+)_m_per_s", "a root pushed through the 200-disk bed at {0} m/s, the automatic δt",
     "δt capped by the growth; stable, or a clean stop on the root's overlap guard"),
    (r"record_interval_past_the_run", "root.record_interval one step longer than the run", "refused with the run's step count"),
]

LINE = re.compile(r'^HARDCASE name=(\S+) outcome=(\S+) margin=(\S+) what="([^"]*)" particles=(\d+) steps=(\d+)')
RUN = re.compile(r"^\[ RUN      \] (\S+)")


def describe(name):
    for pattern, what, expected in CASES:
        m = re.fullmatch(pattern, name)
        if m:
            return what.format(*m.groups()), expected
    return "(not described in scripts/hard_cases_doc.py)", "stable or a clean stop"


def run_binary(path, messages=None, extra_args=()):
    """(cases, results, seconds): HARDCASE lines with their test, per-test (status, time).
    A dict given as `messages` gets each failed test's failure message (its first 600 characters);
    extra_args go to the binary (e.g. a --gtest_filter)."""
    with tempfile.TemporaryDirectory() as tmp:
        xml_path = os.path.join(tmp, "out.xml")
        t0 = time.time()
        proc = subprocess.run([path, "--gtest_output=xml:" + xml_path] + list(extra_args),
                              stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, universal_newlines=True)
        seconds = time.time() - t0
        results = {}
        if os.path.exists(xml_path):
            for tc in ET.parse(xml_path).getroot().iter("testcase"):
                full = tc.get("classname") + "." + tc.get("name")
                failure = tc.find("failure")
                results[full] = ("FAILED" if failure is not None else "passed", float(tc.get("time", 0)))
                if failure is not None and messages is not None:
                    messages[full] = " ".join((failure.get("message") or "").split())[:600]
    cases, current = [], None
    for line in proc.stdout.splitlines():
        m = RUN.match(line)
        if m:
            current = m.group(1)
            continue
        m = LINE.match(line)
        if m:
            name, outcome, margin, what, particles, steps = m.groups()
            cases.append(dict(name=name, outcome=outcome, margin=margin, what=what,
                              particles=int(particles), steps=int(steps), test=current))
    if proc.returncode != 0 and not results:
        sys.exit("%s failed to run (exit %d):\n%s" % (path, proc.returncode, proc.stdout[-3000:]))
    return cases, results, seconds


def build_type(bin_dir):
    cache = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(bin_dir))), "build",
                         "CMakeCache.txt")
    try:
        with open(cache) as f:
            for line in f:
                if line.startswith("CMAKE_BUILD_TYPE:"):
                    return line.split("=", 1)[1].strip() or "(none)"
    except OSError:
        pass
    return "unknown"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default=os.path.join(REPO, ".ws", "devel", "lib", "rhizodem"),
                    help="folder of the built test binaries")
    ap.add_argument("-o", "--output", default=os.path.join(REPO, "docs", "HARD_CASES.md"))
    ap.add_argument("--only", nargs="*", default=BINARIES, help="binaries to run")
    args = ap.parse_args()

    rows, failed, timing = [], [], []
    for b in args.only:
        path = os.path.join(args.bin, b)
        if not os.access(path, os.X_OK):
            sys.exit("%s not built: run `scripts/rhizodem build` then `cd .ws && catkin_make tests`" % path)
        print("[hard_cases_doc] running %s ..." % b, flush=True)
        cases, results, seconds = run_binary(path)
        timing.append((b, seconds, len(results)))
        failed += ["%s: %s" % (b, t) for t, (status, _) in sorted(results.items()) if status != "passed"]
        for c in cases:
            status, t = results.get(c["test"], ("not in the XML", 0.0))
            rows.append(dict(c, binary=b, status=status, time=t))

    now = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    out = []
    out.append("# Hard cases\n")
    out.append("Made by `scripts/hard_cases_doc.py` (run it after `scripts/rhizodem build` and "
               "`cd .ws && catkin_make tests`, or after `scripts/rhizodem test`) from the tests that "
               "check each case; do not edit by hand.\n")
    out.append("Every case ends **stable** (finite state, overlaps under their guard "
               "`diagnostics.max_overlap`, sensible physics), with a **clean stop** (a "
               "`SimulationError` \"unstable run: ...\" naming the body and the quantity, the state "
               "still finite) or **refused** before the first step (a `ConfigError` naming the key "
               "and the bound it breaks); none ends with NaN. The tests derive their expectations from "
               "the run's own δt (`sim.dt()`, `sim.stableStep()`), so they hold under a new time-step "
               "policy.\n")
    out.append("Measured %s on %s, build type %s, one core per test binary.\n"
               % (now, machine.cpu_model(), build_type(args.bin)))
    out.append("| case | what it is | expected | outcome | margin | size | checked by |")
    out.append("|---|---|---|---|---|---|---|")
    for r in rows:
        what, expected = describe(r["name"])
        steps = "{:,} steps".format(r["steps"]) if r["steps"] else "before the first step"
        size = "%d particles, %s" % (r["particles"], steps)
        test = "`%s` %s (%s, %.2f s)" % (r["binary"], r["test"], r["status"], r["time"])
        out.append("| `%s` | %s | %s | **%s** | %s (%s) | %s | %s |"
                   % (r["name"], what, expected, r["outcome"].replace("_", " "), r["margin"],
                      r["what"], size, test))
    out.append("")
    out.append("Margins: for a stable run, the largest overlap met over its guard (under 1: the guard "
               "never fired) unless the column says otherwise; for a clean stop at a fraction of a "
               "bound, the steps it took from the kick to the stop; for a refusal, the value over the "
               "bound it breaks.\n")
    out.append("| binary | tests | wall time [s] |")
    out.append("|---|---|---|")
    for b, s, n in timing:
        out.append("| `%s` | %d | %.1f |" % (b, n, s))
    out.append("")
    if failed:
        out.append("**Failed tests:** " + ", ".join(failed) + "\n")
    with open(args.output, "w") as f:
        f.write("\n".join(out))
    print("[hard_cases_doc] wrote %s: %d cases, %d failed tests" % (args.output, len(rows), len(failed)))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
