"""The root run against an older build (`run_bench.py --root-vs COMMIT`).

Makes (or reuses) a git worktree of COMMIT at CACHE/old_<sha>, outside the package's
tree (CACHE: $RHIZODEM_BENCH_CACHE, else ~/.cache/rhizodem/bench: a second package.xml and
launch files inside this one would make `roslaunch rhizodem ...` find every launch file
twice and refuse), builds its
rhizodem_cli with catkin_make in Release (the CMake arguments of
`scripts/rhizodem build`, only the rhizodem_cli target), then times a short
default root run with the old and the current build alternately, rep by rep:

    rhizodem_cli grow config/grow_default.yaml --sample config/samples/reference.sample
                 --set root.max_depth=DEPTH --quiet -o DIR

each build with its own commit's config files. From each run's summary.yaml:
cpu_seconds (the growth loop's thread), steps, particles, dt; ns per
particle-step = cpu_seconds / (steps * particles) * 1e9. The ratio is old / new
of the medians. Standard library only.
"""
import os
import shutil
import statistics
import subprocess
import sys
import time

CMAKE_ARGS = ["-DCMAKE_BUILD_TYPE=Release", "-DPYTHON_EXECUTABLE=/usr/bin/python3"]
SCENE = os.path.join("config", "grow_default.yaml")
SAMPLE = os.path.join("config", "samples", "reference.sample")


def git(repo, *args):
    r = subprocess.run(["git", "-C", repo] + list(args), capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"run_bench: git {' '.join(args)} failed: {r.stderr.strip()}")
    return r.stdout.strip()


def cache_dir():
    """Where the old commits' worktrees and builds live (outside the package's tree)."""
    base = os.environ.get("RHIZODEM_BENCH_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "rhizodem", "bench")
    os.makedirs(base, exist_ok=True)
    return base


def worktree(repo, commit, out, say):
    """A detached worktree of commit under out (reused when it is there)."""
    sha = git(repo, "rev-parse", "--verify", commit + "^{commit}")
    path = os.path.join(out, "old_" + sha[:7])
    if os.path.isdir(path):
        head = git(path, "rev-parse", "HEAD")
        if head != sha:
            sys.exit(f"run_bench: {path} is at {head[:7]}, not {sha[:7]}; remove it "
                     f"(git worktree remove --force {path})")
        say(f"root-vs: reusing the worktree {path} ({sha[:7]})")
    else:
        git(repo, "worktree", "add", "--detach", path, sha)
        say(f"root-vs: made the worktree {path} ({sha[:7]})")
    return sha, path


def build(path, env, say, log_path):
    """catkin_make -j2 (Release) of the worktree's rhizodem_cli target in path/.ws."""
    ws = os.path.join(path, ".ws")
    cli = os.path.join(ws, "devel", "lib", "rhizodem", "rhizodem_cli")
    if os.path.isfile(cli):
        say(f"root-vs: reusing the build {cli}")
        return cli
    os.makedirs(os.path.join(ws, "src"), exist_ok=True)
    os.makedirs(os.path.join(ws, "devel", "lib", "python3", "dist-packages"), exist_ok=True)
    link = os.path.join(ws, "src", "rhizodem")
    if not os.path.islink(link):
        os.symlink(path, link)
    say(f"root-vs: building {path} (catkin_make -j2 Release, target rhizodem_cli; "
        f"minutes; log {log_path})")
    t = time.time()
    with open(log_path, "w") as log:
        r = subprocess.run(["catkin_make", "-C", ws, "-j2"] + CMAKE_ARGS + ["rhizodem_cli"],
                           cwd=ws, stdout=log, stderr=subprocess.STDOUT, env=dict(env, PWD=ws))
    if r.returncode != 0 or not os.path.isfile(cli):
        sys.exit(f"run_bench: building {path} failed (rc {r.returncode}); see {log_path}")
    say(f"root-vs: built in {time.time() - t:.0f} s")
    return cli


def own_libraries_first(cli, env):
    """env for running cli with its build's libraries (the folder of the cli's package, devel/lib,
    or the cli's own folder when they lie beside it) ahead of any in the caller's
    LD_LIBRARY_PATH: a sourced workspace of another build there would give the cli that
    build's librhizodem_core.so, whose layout differs (the old build crashed, "double free")."""
    d = os.path.dirname(os.path.abspath(cli))
    lib = d if any(f.startswith("librhizodem") for f in os.listdir(d)) else os.path.dirname(d)
    rest = [p for p in env.get("LD_LIBRARY_PATH", "").split(":") if p and p != lib]
    return dict(env, LD_LIBRARY_PATH=":".join([lib] + rest))


def read_summary(path):
    """The flat 'key: value  # comment' lines of a summary.yaml."""
    out = {}
    for line in open(path):
        key, sep, val = line.split("#", 1)[0].partition(":")
        if sep and val.strip() and not key.startswith(" "):
            try:
                out[key.strip()] = float(val)
            except ValueError:
                out[key.strip()] = val.strip()
    return out


def grow(cli, src, depth, run_dir, env, log_path):
    """One default root run of the build cli with the config files of src."""
    if os.path.isdir(run_dir):
        shutil.rmtree(run_dir)
    cmd = [cli, "grow", os.path.join(src, SCENE), "--sample", os.path.join(src, SAMPLE),
           "--set", f"root.max_depth={depth!r}", "--quiet", "-o", run_dir]
    with open(log_path, "w") as log:
        r = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, env=env)
    if r.returncode != 0:
        sys.exit(f"run_bench: root run failed (rc {r.returncode}); see {log_path}")
    s = read_summary(os.path.join(run_dir, "summary.yaml"))
    res = {k: s.get(k) for k in ("cpu_seconds", "wall_seconds", "steps", "particles", "dt",
                                 "substeps", "depth", "code_version")}
    res["ns_per_particle_step"] = s["cpu_seconds"] / (s["steps"] * s["particles"]) * 1e9
    return res


def compare(repo, commit, new_cli, tree_dir, out, reps, depth, env, old_env, say):
    """Alternating old/new root runs; the summary dict for results.json. The
    worktree and its build live in tree_dir (cache_dir(), whatever --out is)."""
    sha, path = worktree(repo, commit, tree_dir, say)
    logs = os.path.join(out, "logs")
    old_cli = build(path, old_env, say, os.path.join(logs, f"build_old_{sha[:7]}.log"))
    builds = {"old": (old_cli, path, own_libraries_first(old_cli, old_env)),
              "new": (new_cli, repo, own_libraries_first(new_cli, env))}
    runs = {"old": [], "new": []}
    for k in range(1, reps + 1):
        for which in (("old", "new") if k % 2 else ("new", "old")):
            cli, src, e = builds[which]
            say(f"root-vs  {which} ({sha[:7] if which == 'old' else 'current'}) rep {k}/{reps}: "
                f"grow, root.max_depth = {depth} m ...")
            r = grow(cli, src, depth, os.path.join(out, "root_vs", f"{which}_rep{k}"), e,
                     os.path.join(logs, f"root_vs_{which}_rep{k}.log"))
            runs[which].append(r)
            say(f"root-vs  {which} rep {k}/{reps}: {r['cpu_seconds']:.2f} CPU s, "
                f"{r['steps']:.0f} steps, dt {r['dt']:.4g} s, "
                f"{r['ns_per_particle_step']:.1f} ns/particle-step")
    med = {w: statistics.median([r["ns_per_particle_step"] for r in runs[w]]) for w in runs}
    return {"commit": sha, "short": sha[:7], "worktree": path, "old_cli": old_cli,
            "new_cli": new_cli, "depth": depth, "reps": reps, "runs": runs,
            "old_ns": med["old"], "new_ns": med["new"], "speedup": med["old"] / med["new"],
            "old_steps": [r["steps"] for r in runs["old"]],
            "new_steps": [r["steps"] for r in runs["new"]]}


def main():
    import argparse
    import json
    here = os.path.dirname(os.path.abspath(__file__))
    repo = os.path.dirname(here)
    ap = argparse.ArgumentParser(
        description="The default root run (full depth unless --depth) of the current build "
                    "against a build of an older commit, alternately; prints "
                    "root_run_speedup_vs_<commit> <ratio> (old/new of the median ns per "
                    "particle-step).")
    ap.add_argument("--commit", default="97f585b", help="the old commit (default 97f585b, "
                    "the start of issue #11)")
    ap.add_argument("--depth", type=float, default=0.03,
                    help="root.max_depth [m] (default 0.03: the default run's own)")
    ap.add_argument("--reps", type=int, default=3, help="reps of each build (default 3)")
    ap.add_argument("--cli", default=os.path.join(repo, ".ws", "devel", "lib", "rhizodem",
                                                   "rhizodem_cli"),
                    help="the current build's rhizodem_cli (default: the package's build)")
    ap.add_argument("-o", "--out", default=os.path.join(here, "out", "root_full"),
                    help="output directory (runs, logs, root_vs_old.json)")
    a = ap.parse_args()
    if a.reps < 1 or not a.depth > 0:
        ap.error("--reps must be >= 1 and --depth > 0")
    if not os.path.isfile(a.cli):
        sys.exit(f"root_vs_old: no rhizodem_cli at {a.cli} (scripts/rhizodem build)")
    os.makedirs(os.path.join(a.out, "logs"), exist_ok=True)
    env = dict(os.environ)
    env["PATH"] = "/usr/bin:" + env.get("PATH", "")

    def say(msg):
        print(f"[root_vs_old] {msg}", file=sys.stderr, flush=True)

    r = compare(repo, a.commit, a.cli, cache_dir(), a.out, a.reps, a.depth, env, env, say)
    with open(os.path.join(a.out, "root_vs_old.json"), "w") as f:
        json.dump(r, f, indent=1)
    say(f"median ns/particle-step (CPU): {r['short']} {r['old_ns']:.2f}, current "
        f"{r['new_ns']:.2f}; steps {r['old_steps']} vs {r['new_steps']}")
    print(f"root_run_speedup_vs_{r['short']} {r['speedup']:.3f}")


if __name__ == "__main__":
    main()
