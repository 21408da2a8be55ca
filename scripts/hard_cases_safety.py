#!/usr/bin/python3
"""docs/HARD_CASES_SAFETY.md: the hard cases with another default time.safety.

usage: hard_cases_safety.py --safety V [--work DIR] [--bin DIR] [-o FILE]

The hard-case tests (scripts/hard_cases_doc.py) take the default time.safety of the Scene
they build, and their expectations follow the run's own δt. To see how each case fares
under a new default, this script builds the four hard-case binaries from this repository's
HEAD in a git worktree (DIR, default /tmp/rhizodem-safety-V) whose only change is the
default of `TimeOptions::safety` in include/rhizodem/core/scene.h, runs them and the
binaries of the repository's own build (--bin, default .ws/devel/lib/rhizodem), and writes
one page: each case's outcome, margin and steps under both defaults, and every test that
fails under one of them with its message. Refuses when the binaries' sources (src/,
include/, the C++ tests, the CMake files) have changes that HEAD does not have (the worktree
would not see them).
"""
import argparse
import datetime
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hard_cases_doc as hcd  # noqa: E402
from study import machine  # noqa: E402

REPO = hcd.REPO
HEADER = os.path.join("include", "rhizodem", "core", "scene.h")
BUILT = ("src", "include", "CMakeLists.txt", "test/tests.cmake", "test/*.cpp", "test/*.h")
DEFAULT = re.compile(r"(double safety = )([0-9.eE+-]+)(;)")


def fail(msg):
    sys.exit("[hard_cases_safety] error: " + msg)


def git(*args, cwd=REPO):
    return subprocess.run(["git"] + list(args), cwd=cwd, capture_output=True, text=True)


def repo_default():
    with open(os.path.join(REPO, HEADER)) as f:
        found = DEFAULT.findall(f.read())
    if len(found) != 1:
        fail("%s: expected one 'double safety = <value>;', found %d" % (HEADER, len(found)))
    return float(found[0][1])


def make_worktree(work, safety):
    """A worktree of HEAD at `work` with the default safety patched; returns its commit. An
    existing worktree is moved to HEAD (its build folder kept: the rebuild is incremental)."""
    head = git("rev-parse", "--short", "HEAD").stdout.strip()
    at = git("rev-parse", "--short", "HEAD", cwd=work).stdout.strip() if os.path.isdir(work) else ""
    if at == head and not git("status", "--porcelain", "--", *BUILT, ":(exclude)" + HEADER,
                              cwd=work).stdout.strip():
        pass  # already at HEAD: only the default is (re)patched below
    elif os.path.isdir(work):
        # without --force the patched header stays as it is (and is not rebuilt) unless HEAD
        # changed it; then it is checked out again and patched below
        p = git("checkout", "--quiet", "--detach", head, cwd=work)
        if p.returncode != 0:
            p = git("checkout", "--quiet", "--force", "--detach", head, cwd=work)
        if p.returncode != 0:
            fail("%s exists and is not a worktree of this repository: %s" % (work, p.stderr.strip()))
    else:
        p = git("worktree", "add", "--detach", work, "HEAD")
        if p.returncode != 0:
            fail("git worktree add %s failed: %s" % (work, p.stderr.strip()))
    path = os.path.join(work, HEADER)
    with open(path) as f:
        text = f.read()
    patched = DEFAULT.sub(lambda m: m.group(1) + repr(safety) + m.group(3), text, count=1)
    if patched != text:  # an unchanged file keeps its time stamp: nothing to rebuild
        with open(path, "w") as f:
            f.write(patched)
    return head


def build(work, binaries=None):
    """The hard-case binaries (default: all four) in work/.ws (catkin_make, Release)."""
    binaries = binaries or hcd.BINARIES
    ws = os.path.join(work, ".ws")
    os.makedirs(os.path.join(ws, "src"), exist_ok=True)
    os.makedirs(os.path.join(ws, "devel", "lib", "python3", "dist-packages"), exist_ok=True)
    link = os.path.join(ws, "src", "rhizodem")
    if not os.path.islink(link):
        os.symlink(work, link)
    log = os.path.join(ws, "hard_cases_build.log")
    print("[hard_cases_safety] building %s in %s (log %s) ..." % (", ".join(binaries), ws, log),
          flush=True)
    cmd = ("catkin_make -j2 -DCMAKE_BUILD_TYPE=Release "
           "-DPYTHON_EXECUTABLE=/usr/bin/python3 " + " ".join(binaries))
    env = dict(os.environ, PATH="/usr/bin:" + os.environ.get("PATH", ""))
    with open(log, "w") as f:
        p = subprocess.run(["bash", "-c", cmd], cwd=ws, stdout=f, stderr=subprocess.STDOUT, env=env)
    if p.returncode != 0:
        fail("the build failed (exit %d); see %s" % (p.returncode, log))
    return os.path.join(ws, "devel", "lib", "rhizodem")


def run_all(bin_dir):
    """(case name -> case, failed tests as (binary, test, message))."""
    cases, failed = {}, []
    for b in hcd.BINARIES:
        path = os.path.join(bin_dir, b)
        if not os.access(path, os.X_OK):
            fail("%s not built (scripts/rhizodem build, then cd .ws && catkin_make tests)" % path)
        print("[hard_cases_safety] running %s ..." % path, flush=True)
        msgs = {}
        found, results, _ = hcd.run_binary(path, msgs)
        for c in found:
            cases[c["name"]] = dict(c, binary=b, status=results.get(c["test"], ("?", 0))[0])
        bad = [t for t, (status, _) in results.items() if status != "passed"]
        failed += [(b, t, msgs.get(t, "?")) for t in sorted(bad)]
    return cases, failed


def cell(c):
    if c is None:
        return "– (no HARDCASE line: its test stopped before it)", "–", "–"
    steps = "{:,}".format(c["steps"]) if c["steps"] else "before the first step"
    return "**%s**" % c["outcome"].replace("_", " "), "%s (%s)" % (c["margin"], c["what"]), steps


def page(args, old, new, head, base):
    (cases_a, failed_a), (cases_b, failed_b) = old, new
    names = list(cases_a) + [n for n in cases_b if n not in cases_a]
    changed = sum(1 for n in names if (cases_a.get(n) or {}).get("outcome")
                  != (cases_b.get(n) or {}).get("outcome"))
    out = [
        "# Hard cases at time.safety %g" % args.safety, "",
        "Made by `scripts/hard_cases_safety.py --safety %g` on %s (%s, build type Release): the "
        "hard-case tests of docs/HARD_CASES.md as the repository's build has them (default "
        "time.safety %g) and built from `%s` with only that default changed to %g (a git "
        "worktree, include/rhizodem/core/scene.h); nothing typed in." % (
            args.safety, datetime.datetime.now().strftime("%Y-%m-%d %H:%M"), machine.cpu_model(),
            base, head, args.safety), "",
        "%d cases; %d end%s otherwise at %g than at %g; failed tests: %d at %g, %d at %g." % (
            len(names), changed, "s" if changed == 1 else "", args.safety, base, len(failed_b),
            args.safety, len(failed_a), base), "",
        "| case | outcome at %g | margin at %g | steps at %g | outcome at %g | margin at %g | "
        "steps at %g |" % ((base,) * 3 + (args.safety,) * 3),
        "|---|---|---|---|---|---|---|"]
    for n in names:
        a, b = cell(cases_a.get(n)), cell(cases_b.get(n))
        out.append("| `%s` | %s | %s | %s | %s | %s | %s |" % ((n,) + a + b))
    out += ["", "Margins as in docs/HARD_CASES.md: for a stable run the largest overlap over its "
            "guard unless the column says otherwise, for a clean stop at a fraction of a bound the "
            "steps from the kick to the stop, for a refusal the value over the bound it breaks.", ""]
    for label, failed in ((base, failed_a), (args.safety, failed_b)):
        out.append("Tests that fail at time.safety %g: %s" % (label, "none." if not failed else ""))
        if failed:
            out.append("")
            out += ["- `%s` %s: %s" % (b, t, m) for b, t, m in failed]
        out.append("")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--safety", type=float, required=True, help="the default to try, in (0, 1]")
    ap.add_argument("--work", help="the worktree (default /tmp/rhizodem-safety-V)")
    ap.add_argument("--bin", default=os.path.join(REPO, ".ws", "devel", "lib", "rhizodem"),
                    help="the repository's own build of the test binaries")
    ap.add_argument("-o", "--output", default=os.path.join(REPO, "docs", "HARD_CASES_SAFETY.md"))
    args = ap.parse_args()
    if not 0 < args.safety <= 1:
        fail("--safety %g is out of range (0, 1]" % args.safety)
    dirty = git("status", "--porcelain", "--", *BUILT).stdout.strip()
    if dirty:
        fail("the sources of the test binaries differ from HEAD (commit first; the worktree "
             "builds HEAD):\n" + dirty)
    base = repo_default()
    if base == args.safety:
        fail("--safety %g is already the default" % args.safety)
    work = args.work or os.path.join(tempfile.gettempdir(), "rhizodem-safety-%g" % args.safety)
    head = make_worktree(work, args.safety)
    new_bin = build(work)
    text = page(args, run_all(args.bin), run_all(new_bin), head, base)
    with open(args.output, "w") as f:
        f.write(text)
    print("[hard_cases_safety] wrote %s" % args.output)


if __name__ == "__main__":
    main()
