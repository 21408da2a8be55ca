"""A sweep's output directory: the fixed run list (plan) and the runs' status files.

DIR/sweep.yaml   a copy of the spec
DIR/runs.tsv     index, run_id, kind, sample, overrides: array task i <-> run i
DIR/plan.json    the same runs with absolute paths, for `sweep.py run-one DIR i`
DIR/runs/<run_id>/{run.yaml, log.txt, status, ...}
DIR/defaults.yaml  every scene key at the defaults of the build that began the sweep
                 (`rhizodem_cli defaults`): a build whose defaults differ is refused there
A status file holds one line: `done`, `failed <exit code> <diagnosis>`, or
`interrupted 75 <where>` (the run was stopped by a signal after it wrote its checkpoint,
DIR/runs/<run_id>/checkpoint.bin: running it again continues it).
"""
import json
import os
import subprocess

import yaml

from study import sample_origin
from study import spec as spec_mod

GRAPH_ARGS = {"root.kb": "kb", "root.gap_ratio": "s", "root.seed_x": "x", "root.max_depth": "max_depth"}


def default_cli():
    return os.environ.get("RHIZODEM_CLI") or os.path.join(
        spec_mod.repo_root(), ".ws", "devel", "lib", "rhizodem", "rhizodem_cli")


def code_version(repo):
    try:
        # No optional index refresh: other people commit in this worktree.
        env = dict(os.environ, GIT_OPTIONAL_LOCKS="0")
        out = subprocess.run(["git", "-C", repo, "describe", "--always", "--dirty"], env=env,
                             capture_output=True, text=True, timeout=30)
        return out.stdout.strip() or "unknown"
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"


def sample_mean_d(path):
    """<d> from the sample's FILE.summary.yaml (written by `prepare`), or None."""
    try:
        with open(path + ".summary.yaml") as f:
            v = (yaml.safe_load(f) or {}).get("mean_diameter")
        return float(v) if v is not None else None
    except (OSError, yaml.YAMLError, ValueError, TypeError, AttributeError):
        return None


def graph_refusals(spec):
    """The override keys the node graph cannot take (experiment.launch exposes only a few)."""
    bad = []
    for r in spec.runs:
        bad += [k for k in r.overrides if k not in GRAPH_ARGS and k not in bad]
    return bad


def run_entry(r, out_dir):
    return {"index": r.index, "run_id": r.run_id, "kind": r.kind, "sample": r.sample.name,
            "sample_file": r.sample.path(out_dir), "scene": r.scene,
            "overrides": dict(r.overrides), "group": dict(r.group), "set_arg": r.set_arg()}


# Wall seconds between a batch run's checkpoints (sweep.py --checkpoint-every).
CHECKPOINT_EVERY = 300.0


def make_plan(spec, out_dir, cli, graph, checkpoint_every=CHECKPOINT_EVERY):
    out_dir = os.path.abspath(out_dir)
    plan = {"sweep": spec.name, "repo": spec_mod.repo_root(), "cli": os.path.abspath(cli),
            "graph": bool(graph), "code_version": code_version(spec_mod.repo_root()),
            "checkpoint_every": float(checkpoint_every),
            "samples": [{"name": s.name, "file": s.path(out_dir), "prepare": s.prepare,
                         "prepare_set": s.prepare_arg()} for s in spec.samples],
            "runs": [run_entry(r, out_dir) for r in spec.runs]}
    check_done_runs(plan, out_dir)
    plan["defaults"] = build_defaults(cli)
    check_defaults(out_dir, plan["defaults"])
    for smp in plan["samples"]:
        why = smp["prepare"] and sample_origin.mismatch(smp["file"], smp["prepare"],
                                                        smp["prepare_set"])
        if why:
            raise spec_mod.SpecError("sample %s: %s" % (smp["name"], why))
    return plan


def write_plan(spec, plan, out_dir):
    os.makedirs(os.path.join(out_dir, "runs"), exist_ok=True)
    atomic_write(os.path.join(out_dir, "sweep.yaml"), spec.text)
    rows = ["index\trun_id\tkind\tsample\toverrides"]
    rows += ["%d\t%s\t%s\t%s\t%s" % (e["index"], e["run_id"], e["kind"], e["sample"], e["set_arg"])
             for e in plan["runs"]]
    atomic_write(os.path.join(out_dir, "runs.tsv"), "\n".join(rows) + "\n")
    atomic_write(os.path.join(out_dir, "plan.json"), json.dumps(plan, indent=1) + "\n")
    path = os.path.join(out_dir, DEFAULTS_FILE)
    if plan.get("defaults") and not os.path.exists(path):
        if len(pending(plan, out_dir)) == len(plan["runs"]):
            atomic_write(path, plan["defaults"])
        else:
            print("[sweep] %s: runs done before the folder recorded its build's defaults (%s); "
                  "the scene.yaml of each holds the scene it ran" % (out_dir, DEFAULTS_FILE),
                  flush=True)


DEFAULTS_FILE = "defaults.yaml"


def build_defaults(cli):
    """`rhizodem_cli defaults` of the sweep's build: every scene key at its default, or None
    when there is no built CLI (a plan made only to check a spec)."""
    if not os.access(cli, os.X_OK):
        return None
    r = subprocess.run([cli, "defaults"], capture_output=True, text=True)
    if r.returncode != 0:
        raise spec_mod.SpecError("%s defaults failed (exit %d): %s" % (cli, r.returncode,
                                                                     r.stderr.strip()))
    return r.stdout


def flat_keys(text):
    """{section.key: value} of a scene's YAML."""
    out = {}
    for k, v in (yaml.safe_load(text) or {}).items():
        for kk, vv in (v.items() if isinstance(v, dict) else [(None, v)]):
            out[k if kk is None else "%s.%s" % (k, kk)] = vv
    return out


def check_defaults(out_dir, defaults):
    """Runs and samples made with other defaults are not resumed beside this build's: refuse,
    naming each key whose default moved (keys one of the builds lacks are not compared)."""
    path = os.path.join(out_dir, DEFAULTS_FILE)
    if defaults is None or not os.path.exists(path):
        return
    with open(path) as f:
        old = flat_keys(f.read())
    new = flat_keys(defaults)
    moved = ["%s %s (the folder's) -> %s (this build)" % (k, old[k], new[k])
             for k in sorted(old) if k in new and old[k] != new[k]]
    if moved:
        raise spec_mod.SpecError(
            "%s holds runs and samples made with other defaults: %s; allowed: the same defaults "
            "(%s). Use a new output directory (-o), or move %s away"
            % (out_dir, "; ".join(moved), path, out_dir))


def load_plan(out_dir):
    path = os.path.join(out_dir, "plan.json")
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise spec_mod.SpecError("%s: no readable sweep plan (%s); start the sweep with "
                                 "`sweep.py SPEC.yaml -o %s`" % (path, e, out_dir))


def check_same_sweep(spec, out_dir):
    """A folder holds one sweep: a spec of another name would put its runs beside that one's
    (and `analyze DIR` would read both). Its axes may grow: the name stays."""
    path = os.path.join(out_dir, "sweep.yaml")
    try:
        with open(path) as f:
            old = (yaml.safe_load(f) or {}).get("sweep")
    except (OSError, yaml.YAMLError, AttributeError):
        return
    if old is not None and old != spec.name:
        raise spec_mod.SpecError(
            "%s holds the sweep '%s' (%s), this spec is the sweep '%s'; allowed: the same sweep "
            "(its axes may grow), or another output directory; nothing was run"
            % (out_dir, old, path, spec.name))


def check_done_runs(plan, out_dir):
    """A finished run that the new plan describes differently would be skipped wrongly: refuse."""
    for e in plan["runs"]:
        d = os.path.join(out_dir, "runs", e["run_id"])
        if read_status(d) != "done":
            continue
        try:
            with open(os.path.join(d, "run.yaml")) as f:
                old = yaml.safe_load(f) or {}
        except (OSError, yaml.YAMLError):
            continue
        for k in ("kind", "sample_file", "scene", "overrides"):
            if old.get(k) != e[k]:
                raise spec_mod.SpecError(
                    "%s: run '%s' is done with %s = %r, the spec now gives %r; allowed: the same "
                    "run (or use a new output directory, or delete that run's folder)"
                    % (out_dir, e["run_id"], k, old.get(k), e[k]))


def atomic_write(path, text):
    tmp = "%s.tmp%d" % (path, os.getpid())
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def run_dir(out_dir, entry):
    return os.path.join(os.path.abspath(out_dir), "runs", entry["run_id"])


def read_status(rdir):
    """'done', 'failed ...', 'interrupted ...', or None (not run, or running)."""
    try:
        with open(os.path.join(rdir, "status")) as f:
            return f.readline().strip() or None
    except OSError:
        return None


def pending(plan, out_dir):
    return [e["index"] for e in plan["runs"] if read_status(run_dir(out_dir, e)) != "done"]
