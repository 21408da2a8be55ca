#!/usr/bin/python3
"""docs/CLUMP_LEVELS.md: chosen hard cases under several default time.safety levels.

usage: hard_case_levels.py --levels 0.025,0.05,0.1,0.2,0.3,0.4 [--filter GTEST_FILTER]
                           [--binary test_hard_cases] [--work DIR] [-o FILE]

docs/HARD_CASES_SAFETY*.md compare every hard case under two defaults. Where a case ends
otherwise under a new default, the question is which of the two is nearer the converged
answer: this script builds one hard-case binary from HEAD in a git worktree (DIR, default
/tmp/rhizodem-levels) once per level, with only the default of `TimeOptions::safety` in
include/rhizodem/core/scene.h changed (scripts/hard_cases_safety.py patches it; the rebuild
is incremental), runs the tests the gtest filter names (default: the cohesive clump's
cohesion ladder), and writes one table: each case's outcome, margin and steps per level,
and every test that fails with its message. Refuses, as hard_cases_safety.py does, when the
binary's sources have changes that HEAD does not have.
"""
import argparse
import datetime
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hard_cases_doc as hcd  # noqa: E402
import hard_cases_safety as hcs  # noqa: E402
from study import cli_args, machine  # noqa: E402


def fail(msg):
    sys.exit("[hard_case_levels] error: " + msg)


def parse_levels(text):
    try:
        return cli_args.number_list(text, "--levels", 0, 1, 2, "level")
    except ValueError as e:
        fail(str(e))


def run_level(bin_dir, binary, gfilter):
    msgs = {}
    path = os.path.join(bin_dir, binary)
    cases, results, _ = hcd.run_binary(path, msgs, ["--gtest_filter=" + gfilter])
    if not results:
        fail("%s ran no test for --filter %r" % (path, gfilter))
    bad = [(t, msgs.get(t, "?")) for t, (status, _) in sorted(results.items()) if status != "passed"]
    return {c["name"]: c for c in cases}, bad


def page(args, levels, per_level, head):
    names = []
    for cases, _ in per_level.values():
        names += [n for n in cases if n not in names]
    out = ["# Hard cases at several time.safety levels", "",
           "Made by `scripts/hard_case_levels.py --levels %s --filter '%s' --binary %s` on %s "
           "(%s, build type Release): the binary built from `%s` once per level with only the "
           "default time.safety changed (a git worktree, include/rhizodem/core/scene.h); "
           "nothing typed in." % (args.levels, args.filter, args.binary,
                                  datetime.datetime.now().strftime("%Y-%m-%d %H:%M"),
                                  machine.cpu_model(), head), "",
           "Each cell: the outcome, the margin (as docs/HARD_CASES.md defines it for the case) and "
           "the steps.", "",
           "| case | " + " | ".join("time.safety %g" % lv for lv in levels) + " |",
           "|---|" + "---|" * len(levels)]
    for n in names:
        cells = []
        for lv in levels:
            c = per_level[lv][0].get(n)
            cells.append("–" if c is None else "**%s** %s (%s steps)" % (
                c["outcome"].replace("_", " "), c["margin"], "{:,}".format(c["steps"])))
        out.append("| `%s` | %s |" % (n, " | ".join(cells)))
    whats = sorted({c["what"] for cases, _ in per_level.values() for c in cases.values()})
    out += ["", "Margins: " + "; ".join(whats) + ".", ""]
    for lv in levels:
        bad = per_level[lv][1]
        out.append("Tests that fail at time.safety %g: %s" % (lv, "none." if not bad else ""))
        out += ["- %s: %s" % b for b in bad]
    out.append("")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--levels", required=True, help="default time.safety levels, a comma list")
    ap.add_argument("--filter", default="CohesionMg/CohesiveClump.*", help="a gtest filter")
    ap.add_argument("--binary", default="test_hard_cases", choices=hcd.BINARIES)
    ap.add_argument("--work", default="/tmp/rhizodem-levels", help="the worktree")
    ap.add_argument("-o", "--output", default=os.path.join(hcd.REPO, "docs", "CLUMP_LEVELS.md"))
    args = ap.parse_args()
    levels = parse_levels(args.levels)
    dirty = hcs.git("status", "--porcelain", "--", *hcs.BUILT).stdout.strip()
    if dirty:
        fail("the sources of the test binaries differ from HEAD (commit first; the worktree "
             "builds HEAD):\n" + dirty)
    per_level, head = {}, None
    for lv in levels:
        head = hcs.make_worktree(args.work, lv)
        bin_dir = hcs.build(args.work, [args.binary])
        print("[hard_case_levels] time.safety %g: running %s ..." % (lv, args.binary), flush=True)
        per_level[lv] = run_level(bin_dir, args.binary, args.filter)
    with open(args.output, "w") as f:
        f.write(page(args, levels, per_level, head))
    print("[hard_case_levels] wrote %s" % args.output)


if __name__ == "__main__":
    main()
