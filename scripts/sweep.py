#!/usr/bin/python3
"""Parameter sweeps of root runs (scripts/rhizodem sweep).

usage: sweep.py SPEC.yaml -o DIR [--engine slurm|parallel|local] [--jobs N] [--dry-run]
                [--graph] [--throttle K] [--wait] [--checkpoint-every S]
       sweep.py run-one DIR INDEX        (one run of a planned sweep; what the engines call)

The spec (scripts/study/spec.py) gives a base scene, samples, fixed overrides and axes;
the run list is the product of the axes per sample (plus penetrometer runs). Each run is
one `rhizodem_cli grow ... --quiet` (or, with --graph, one experiment.launch on its own
loopback master) into DIR/runs/<run_id>/ with run.yaml, log.txt and status. Samples to
prepare are prepared first, once, into DIR/samples/. Runs whose status is `done` are
skipped, so the same command resumes a sweep. Engines: local (a pool of N processes),
parallel (GNU parallel, the default when installed), slurm (a job array of sbatch, then
the analysis job afterany; returns after submitting unless --wait).
Batch runs checkpoint every S wall seconds (default 300) and when they are stopped by
SIGTERM or SIGUSR1, and start with --resume: a run that was stopped (Ctrl-C, scancel, a
requeued Slurm task) goes on from its checkpoint when it runs again. Slurm tasks are
submitted with --requeue --signal=B:USR1@120: before a time limit the task checkpoints and
requeues itself.
Exit status: 0 all runs done (slurm without --wait: submitted), 1 a run failed,
2 a bad spec or option.
"""
import argparse
import concurrent.futures
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study import engines, estimate, plan as plan_mod, progress, run_one, sample_origin  # noqa: E402
from study.cli_args import non_negative_float, positive_int  # noqa: E402
from study.spec import Spec, SpecError  # noqa: E402


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="sweep", description="a parameter sweep of root runs")
    ap.add_argument("spec", help="the sweep spec (YAML)")
    ap.add_argument("-o", "--out", required=True, help="output directory of the sweep")
    ap.add_argument("--engine", choices=("slurm", "parallel", "local"),
                    help="default: parallel if GNU parallel is installed, else local")
    ap.add_argument("--jobs", type=positive_int, default=len(os.sched_getaffinity(0)),
                    help="runs at a time, local and parallel engines (default: the CPUs, %(default)s)")
    ap.add_argument("--dry-run", action="store_true",
                    help="print the run list and the estimated core-hours; run nothing")
    ap.add_argument("--graph", action="store_true",
                    help="each run through the ROS node graph (experiment.launch), checked by bag_report.py")
    ap.add_argument("--throttle", type=positive_int,
                    help="slurm: at most K array tasks at a time (default: no limit)")
    ap.add_argument("--sbatch", action="append", default=[], metavar="OPTION",
                    help="slurm: an option for sbatch, for the array and the analysis job (repeat "
                    "it; write it with '='): --sbatch=--partition=short --sbatch=--time=00:30:00")
    ap.add_argument("--wait", action="store_true",
                    help="slurm: wait for the array and the analysis job, showing progress")
    ap.add_argument("--checkpoint-every", type=non_negative_float, default=plan_mod.CHECKPOINT_EVERY,
                    metavar="S", help="batch runs: a checkpoint every S wall seconds (0: only when "
                    "stopped by a signal; default %(default)s)")
    return ap.parse_args(argv)


def check_keys(cli, spec):
    """Override keys the scene does not know, found with one quick CLI call per scene: the
    scene and its overrides are read before the sample, so a missing sample shows that the
    keys were accepted. (Values are checked per run: a bad point fails only its run.)"""
    by_scene = {}
    for r in spec.runs:
        by_scene.setdefault(r.scene, {}).update(r.overrides)
    for scene, over in by_scene.items():
        if not over:
            continue
        with tempfile.TemporaryDirectory(prefix="rhizodem-keys-") as tmp:
            cmd = [cli, "grow", scene, "--sample", os.path.join(tmp, "none.sample"), "-o",
                   os.path.join(tmp, "out"), "--quiet", "--set", ",".join("%s=1" % k for k in over)]
            p = subprocess.run(cmd, capture_output=True, text=True)
        marker = "override of unknown key '"
        if marker in p.stderr:
            key = p.stderr.split(marker, 1)[1].split("'", 1)[0]
            raise SpecError("%s: key '%s' is not a key of the scene %s (%s: %s); allowed: the scene "
                            "keys of README.md, 'Scene files' (root.*, time.*, neighbor.*, diagnostics.*)"
                            % (spec.path, key, scene, os.path.basename(cli), p.stderr.strip().splitlines()[-1]))


def prepare_samples(plan, out_dir, jobs):
    """Prepare the samples that are missing; the runs of a sample that fails get its diagnosis."""
    unprepared = [s for s in plan["samples"] if s["prepare"] and not os.path.exists(s["file"])]
    if not unprepared:
        return set()
    os.makedirs(os.path.join(out_dir, "samples"), exist_ok=True)

    def prep(s):
        log = s["file"][:-len(".sample")] + ".log"
        over = s.get("prepare_set", "")
        what = sample_origin.described(s["prepare"], over)
        print("[sweep] preparing sample %s from %s (log %s)" % (s["name"], what, log), flush=True)
        # --resume: a removal scene goes on from its last relaxation's checkpoint (FILE.ckpt);
        # the log of an earlier attempt is kept above this one's, and the diagnosis is this
        # attempt's. Not --quiet: a long preparation's log shows its progress lines.
        with open(log, "a") as f:
            start = f.tell()
            f.write("[sweep] %s: prepare %s\n" % (time.strftime("%Y-%m-%d %H:%M:%S"), what))
            f.flush()
            cmd = [plan["cli"], "prepare", s["prepare"], "-o", s["file"], "--resume"]
            rc = subprocess.call(cmd + (["--set", over] if over else []),
                                 stdout=f, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        return s, rc, log, start

    failed = set()
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        for s, rc, log, start in pool.map(prep, unprepared):
            if rc == 0 and os.path.exists(s["file"]):
                sample_origin.record(s["file"], s["prepare"], s.get("prepare_set", ""))
                continue
            why = "sample %s could not be prepared (exit %d, log %s): %s" % (
                s["name"], rc, log, run_one.diagnosis(log, start))
            print("[sweep] " + why, file=sys.stderr)
            failed.add(s["name"])
            for e in plan["runs"]:
                if e["sample"] == s["name"]:
                    rdir = plan_mod.run_dir(out_dir, e)
                    os.makedirs(rdir, exist_ok=True)
                    plan_mod.atomic_write(os.path.join(rdir, "status"), "failed %d %s\n" % (rc or 1, why))
    return failed


def main(argv):
    if argv and argv[0] == "run-one":
        if len(argv) != 3 or not argv[2].isdigit():
            print("usage: sweep.py run-one DIR INDEX", file=sys.stderr)
            return 2
        return run_one.run_one(argv[1], int(argv[2]))
    a = parse_args(argv)
    engine = a.engine or ("parallel" if shutil.which("parallel") else "local")
    if a.sbatch and engine != "slurm":
        raise SpecError("--sbatch %s: only with --engine slurm (the engine here: %s)"
                        % (" ".join(a.sbatch), engine))
    engines.check_sbatch_args(a.sbatch)
    spec = Spec(a.spec)
    if a.graph:
        bad = plan_mod.graph_refusals(spec)
        if bad:
            raise SpecError("%s: --graph: key %s cannot be swept through the node graph; allowed: the "
                            "keys experiment.launch exposes: %s" % (a.spec, ", ".join(bad),
                                                                     ", ".join(plan_mod.GRAPH_ARGS)))
    cli = plan_mod.default_cli()
    if not os.access(cli, os.X_OK):
        if not a.dry_run:
            raise SpecError("rhizodem_cli not found at %s (set RHIZODEM_CLI, or build with "
                            "`scripts/rhizodem build`)" % cli)
    else:
        check_keys(cli, spec)
    out_dir = os.path.abspath(a.out)
    plan = plan_mod.make_plan(spec, out_dir, cli, a.graph, a.checkpoint_every)
    if a.dry_run:
        print("[sweep] %s: dry run, engine %s, output %s" % (spec.name, engine, out_dir))
        estimate.print_dry_run(plan, out_dir, timing=os.access(cli, os.X_OK))
        return 0
    plan_mod.write_plan(spec, plan, out_dir)
    waiting = {s["name"] for s in plan["samples"] if s["prepare"] and not os.path.exists(s["file"])}
    n = len(plan["runs"])
    pending = plan_mod.pending(plan, out_dir)
    print("[sweep] %s: %d runs, %d done already, %d to run (engine %s%s)" % (
        spec.name, n, n - len(pending), len(pending), engine,
        ", %d jobs" % a.jobs if engine != "slurm" else ""), flush=True)
    for i in pending:  # a failed run's old status would count in the progress line
        stale = os.path.join(plan_mod.run_dir(out_dir, plan["runs"][i]), "status")
        if os.path.exists(stale):
            os.remove(stale)
    ready = [i for i in pending if plan["runs"][i]["sample"] not in waiting]
    if waiting and ready and engine != "slurm" and a.jobs > 1:
        # The runs of the samples at hand do not wait for the others' preparation: they
        # share the jobs with it, and the prepared samples' runs follow.
        prep_jobs = min(len(waiting), a.jobs // 2)
        print("[sweep] %d runs start while %d sample(s) are prepared (%d of the %d jobs)" % (
            len(ready), len(waiting), prep_jobs, a.jobs), flush=True)
        with concurrent.futures.ThreadPoolExecutor(max_workers=1) as bg:
            prepared = bg.submit(prepare_samples, plan, out_dir, prep_jobs)
            run_engine(engine, plan, out_dir, ready, a.jobs - prep_jobs, a)
            unprepared = prepared.result()
        rest = [i for i in pending if plan["runs"][i]["sample"] in waiting - unprepared]
    else:
        unprepared = prepare_samples(plan, out_dir, a.jobs)
        rest = [i for i in pending if plan["runs"][i]["sample"] not in unprepared]
    if rest and not run_engine(engine, plan, out_dir, rest, a.jobs, a):
        return 0
    return 1 if progress.report(plan, out_dir) else 0


def run_engine(engine, plan, out_dir, indices, jobs, a):
    """Run these runs through the engine; False when Slurm took them without --wait."""
    if not indices:
        return True
    if engine == "local":
        engines.run_local(plan, out_dir, indices, jobs)
    elif engine == "parallel":
        engines.run_parallel(plan, out_dir, indices, jobs)
    else:
        return engines.run_slurm(plan, out_dir, indices, a.throttle, a.wait, a.sbatch)
    return True


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except SpecError as e:
        print("sweep: error: %s" % e, file=sys.stderr)
        sys.exit(2)
    except KeyboardInterrupt:
        print("sweep: interrupted; rerun the same command to go on", file=sys.stderr)
        sys.exit(130)
