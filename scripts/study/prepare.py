"""The samples a sweep prepares (`prepare:` in its spec) into DIR/samples/: here, in a pool of
threads before the runs (local and parallel engines), or one Slurm task each
(`sweep.py prepare-one DIR K`, K the sample's place in the plan), which the runs of that
sample wait for. A sample that cannot be prepared gives every run of it a `failed` status
with the preparation's diagnosis; its runs are not started."""
import concurrent.futures
import os
import subprocess
import sys
import time

from study import plan as plan_mod
from study import run_one
from study import sample_origin


def missing(plan):
    """The samples to prepare whose file is not there yet."""
    return [s for s in plan["samples"] if s["prepare"] and not os.path.exists(s["file"])]


def prepare(plan, out_dir, s):
    """Prepare sample s (its log: FILE.log, appended to); True when its file is there."""
    os.makedirs(os.path.join(out_dir, "samples"), exist_ok=True)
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
    if rc == 0 and os.path.exists(s["file"]):
        sample_origin.record(s["file"], s["prepare"], over)
        return True
    why = "sample %s could not be prepared (exit %d, log %s): %s" % (
        s["name"], rc, log, run_one.diagnosis(log, start))
    print("[sweep] " + why, file=sys.stderr, flush=True)
    for e in plan["runs"]:
        if e["sample"] == s["name"]:
            rdir = plan_mod.run_dir(out_dir, e)
            os.makedirs(rdir, exist_ok=True)
            plan_mod.atomic_write(os.path.join(rdir, "status"), "failed %d %s\n" % (rc or 1, why))
    return False


def prepare_here(plan, out_dir, jobs):
    """Prepare the missing samples, `jobs` at a time; the names of those that failed."""
    wanted = missing(plan)
    if not wanted:
        return set()
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        done = list(pool.map(lambda s: prepare(plan, out_dir, s), wanted))
    return {s["name"] for s, ok in zip(wanted, done) if not ok}


def prepare_one(out_dir, k):
    """`sweep.py prepare-one DIR K`: one Slurm task's sample. Exit status 0 when it is there."""
    plan = plan_mod.load_plan(out_dir)
    if not 0 <= k < len(plan["samples"]) or not plan["samples"][k]["prepare"]:
        print("prepare-one: %d is not a sample to prepare: the sweep prepares samples %s" % (
            k, [i for i, s in enumerate(plan["samples"]) if s["prepare"]]), file=sys.stderr)
        return 2
    s = plan["samples"][k]
    if os.path.exists(s["file"]):
        print("[sweep] sample %s: prepared already (%s)" % (s["name"], s["file"]), flush=True)
        return 0
    return 0 if prepare(plan, out_dir, s) else 1
