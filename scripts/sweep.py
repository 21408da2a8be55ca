#!/usr/bin/python3
"""Parameter sweeps of root runs (scripts/rhizodem sweep).

usage: sweep.py SPEC.yaml -o DIR [--engine slurm|parallel|local] [--jobs N] [--dry-run]
                [--graph] [--throttle K] [--sbatch=OPTION ...] [--wait] [--checkpoint-every S]
       sweep.py run-one DIR INDEX        (one run of a planned sweep; what the engines call)
       sweep.py prepare-one DIR K        (the plan's sample K, a Slurm task)

The spec (scripts/study/spec.py) gives a base scene, samples, fixed overrides and axes;
the run list is the product of the axes per sample (plus penetrometer runs). Each run is
one `rhizodem_cli grow ... --quiet` (or, with --graph, one experiment.launch on its own
loopback master) into DIR/runs/<run_id>/ with run.yaml, log.txt and status. Samples to
prepare are prepared once, into DIR/samples/ (scripts/study/prepare.py): here, before or
beside the runs, or with the slurm engine one task each, which their runs wait for. Runs
whose status is `done` are skipped, so the same command resumes a sweep; one sweep at a
time works in DIR (scripts/study/guard.py). Engines: local (a pool of N processes),
parallel (GNU parallel, the default when installed), slurm (job arrays of sbatch: the
preparations, the runs, the analysis job afterany; returns after submitting unless --wait).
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
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study import engines, estimate, guard, plan as plan_mod, prepare, progress, run_one, spec_check  # noqa: E402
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
                    help="slurm: an option for sbatch, for every job it submits (repeat "
                    "it; write it with '='): --sbatch=--partition=short --sbatch=--time=00:30:00")
    ap.add_argument("--wait", action="store_true",
                    help="slurm: wait for the array and the analysis job, showing progress")
    ap.add_argument("--checkpoint-every", type=non_negative_float, default=plan_mod.CHECKPOINT_EVERY,
                    metavar="S", help="batch runs: a checkpoint every S wall seconds (0: only when "
                    "stopped by a signal; default %(default)s)")
    return ap.parse_args(argv)


def dry_run(spec, plan, out_dir, cli, engine):
    """The run list and the estimate (and for Slurm a task time limit); runs nothing."""
    print("[sweep] %s: dry run, engine %s, output %s" % (spec.name, engine, out_dir))
    rows = estimate.print_dry_run(plan, out_dir, timing=os.access(cli, os.X_OK))
    hint = estimate.time_limit_hint(rows) if engine == "slurm" else None
    if hint:
        print("[sweep] slurm: the longest run to run, %s, is estimated at %.0f s of this machine's CPU; "
              "a task's time limit with room for a slower CPU (3x) and the checkpoint's warning "
              "(120 s): --sbatch=--time=%s (a task that reaches its limit checkpoints and requeues "
              "itself, so a short one costs requeues, not work)" % (hint[1], hint[2], hint[0]))
    return 0


def main(argv):
    if argv and argv[0] == "run-one":
        if len(argv) != 3 or not argv[2].isdigit():
            print("usage: sweep.py run-one DIR INDEX", file=sys.stderr)
            return 2
        return run_one.run_one(argv[1], int(argv[2]))
    if argv and argv[0] == "prepare-one":
        if len(argv) != 3 or not argv[2].isdigit():
            print("usage: sweep.py prepare-one DIR K", file=sys.stderr)
            return 2
        return prepare.prepare_one(argv[1], int(argv[2]))
    a = parse_args(argv)
    engine = a.engine or ("parallel" if shutil.which("parallel") else "local")
    if a.sbatch and engine != "slurm":
        raise SpecError("--sbatch %s: only with --engine slurm (the engine here: %s)"
                        % (" ".join(a.sbatch), engine))
    if engine != "slurm" and (a.throttle or a.wait):
        raise SpecError("%s: only with --engine slurm (the engine here: %s, which runs --jobs at a "
                        "time and waits for them)" % ("--throttle" if a.throttle else "--wait", engine))
    engines.check_sbatch_args(a.sbatch)
    if engine == "slurm" and not a.dry_run:
        engines.slurm_env()  # a cluster to submit to, before anything is written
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
        spec_check.check(cli, spec)
    out_dir = os.path.abspath(a.out)
    plan_mod.check_same_sweep(spec, out_dir)
    plan = plan_mod.make_plan(spec, out_dir, cli, a.graph, a.checkpoint_every)
    if a.dry_run:
        return dry_run(spec, plan, out_dir, cli, engine)
    guard.lock(out_dir)
    guard.check_no_jobs_queued(out_dir, engines.in_queue, engines.query_env())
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
    if engine == "slurm":
        # The preparations are Slurm tasks too; the runs of their samples wait for them.
        if pending and not engines.run_slurm(plan, out_dir, pending, a.throttle, a.wait, a.sbatch,
                                             prepare=waiting):
            return 0  # submitted; not waiting
        return 1 if progress.report(plan, out_dir) else 0
    if waiting and ready and a.jobs > 1:
        # The runs of the samples at hand do not wait for the others' preparation: they
        # share the jobs with it, and the prepared samples' runs follow.
        prep_jobs = min(len(waiting), a.jobs // 2)
        print("[sweep] %d runs start while %d sample(s) are prepared (%d of the %d jobs)" % (
            len(ready), len(waiting), prep_jobs, a.jobs), flush=True)
        with concurrent.futures.ThreadPoolExecutor(max_workers=1) as bg:
            prepared = bg.submit(prepare.prepare_here, plan, out_dir, prep_jobs)
            run_engine(engine, plan, out_dir, ready, a.jobs - prep_jobs, a)
            unprepared = prepared.result()
        rest = [i for i in pending if plan["runs"][i]["sample"] in waiting - unprepared]
    else:
        unprepared = prepare.prepare_here(plan, out_dir, a.jobs)
        rest = [i for i in pending if plan["runs"][i]["sample"] not in unprepared]
    run_engine(engine, plan, out_dir, rest, a.jobs, a)
    return 1 if progress.report(plan, out_dir) else 0


def run_engine(engine, plan, out_dir, indices, jobs, a):
    """Run these runs through the local or parallel engine."""
    if not indices:
        return
    if engine == "local":
        engines.run_local(plan, out_dir, indices, jobs)
    else:
        engines.run_parallel(plan, out_dir, indices, jobs)


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except SpecError as e:
        print("sweep: error: %s" % e, file=sys.stderr)
        sys.exit(2)
    except KeyboardInterrupt:
        print("sweep: interrupted; rerun the same command to go on", file=sys.stderr)
        sys.exit(130)
