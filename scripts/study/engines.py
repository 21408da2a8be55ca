"""Engines that run a sweep's runs, each `sweep.py run-one DIR i` (existing tools only):
local (a process pool), parallel (GNU parallel) and slurm (an sbatch job array)."""
import concurrent.futures
import os
import shutil
import subprocess
import sys
import threading
import time

from study import guard
from study.progress import Progress
from study.spec import SpecError

SWEEP = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "sweep.py")
PY = "/usr/bin/python3"
STATE_DIR = os.environ.get("RHIZODEM_SLURM_DIR", "/tmp/rhizodem-slurm")
# Slurm warns a task this many seconds before its time limit (SIGUSR1 to the batch shell,
# which is run-one): it checkpoints and requeues itself (study/run_one.py).
SIGNAL_LEAD = 120


# sbatch options the sweep sets itself, which --sbatch may not change: the array, its
# logs, the requeue on a signal and the analysis job that depends on it rest on them.
OWN_SBATCH = {"--array": "-a", "--job-name": "-J", "--output": "-o", "--parsable": None,
              "--dependency": "-d", "--chdir": "-D", "--requeue": None, "--no-requeue": None,
              "--signal": None, "--open-mode": None, "--cpus-per-task": "-c", "--wrap": None}


def check_sbatch_args(args):
    """--sbatch values: sbatch options, one option (and its value) each, none of those the
    sweep sets itself (sbatch takes a unique prefix of a long option, so a prefix of one of
    them is refused too)."""
    for a in args:
        if not a.startswith("-") or a in ("-", "--"):
            raise SpecError("--sbatch=%s: not an sbatch option; allowed: one option each, e.g. "
                            "--sbatch=--partition=short --sbatch=--time=00:30:00 "
                            "--sbatch=--account=NAME" % a)
        name = a.split("=", 1)[0]
        for long, short in OWN_SBATCH.items():
            mine = (name.startswith("--") and len(name) > 2 and long.startswith(name)) or \
                   (short is not None and not name.startswith("--") and name[:2] == short)
            if mine:
                raise SpecError("--sbatch=%s: %s is set by the sweep itself (its array, logs, requeue "
                                "and analysis job need it); allowed: any other sbatch option, e.g. "
                                "--partition, --time, --account, --qos, --mem" % (a, long))


def common_args(plan, extra):
    return ["--chdir", plan["repo"], "--cpus-per-task", "1"] + list(extra)


def array_job(plan, sdir, script, array, extra, after=None):
    """sbatch arguments of an array of runs (`after`: a job they wait for, afterany)."""
    # Requeueable tasks (preemption, node failure, scontrol requeue, or their own requeue
    # at SIGUSR1 before a time limit) go on from their checkpoint; the requeued task's
    # output is appended to its log.
    return (common_args(plan, extra) + ["--job-name", "sweep-" + plan["sweep"], "--array", array,
                                        "--requeue", "--signal", "B:USR1@%d" % SIGNAL_LEAD,
                                        "--open-mode", "append"]
            + (["--dependency", "afterany:" + after] if after else [])
            + ["--output", os.path.join(sdir, "task-%a.out"), script])


def prepare_job(plan, sdir, script, samples, extra):
    """sbatch arguments of the preparations: one task per sample, K its place in the plan
    (a requeued one goes on with `prepare --resume`)."""
    return common_args(plan, extra) + [
        "--job-name", "sweep-%s-prepare" % plan["sweep"], "--array", ",".join(str(k) for k in samples),
        "--requeue", "--open-mode", "append", "--output", os.path.join(sdir, "prepare-%a.out"), script]


def analysis_job(plan, sdir, script, extra, after):
    """sbatch arguments of the analysis, after every array (afterany)."""
    return common_args(plan, extra) + [
        "--job-name", "sweep-%s-analyze" % plan["sweep"], "--dependency", "afterany:" + ":".join(after),
        "--output", os.path.join(sdir, "analyze.out"), script]


def run_one_cmd(out_dir, index):
    return [PY, SWEEP, "run-one", os.path.abspath(out_dir), str(index)]


def watch(progress, stop, period):
    while not stop.wait(period):
        progress.poll()


def run_local(plan, out_dir, indices, jobs, poll=2.0):
    prog = Progress(plan, out_dir, indices, jobs=jobs)
    prog.poll()
    stop = threading.Event()
    t = threading.Thread(target=watch, args=(prog, stop, poll), daemon=True)
    t.start()
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        list(pool.map(lambda i: subprocess.call(run_one_cmd(out_dir, i), stdin=subprocess.DEVNULL),
                      indices))
    stop.set()
    t.join()
    prog.poll()


def run_parallel(plan, out_dir, indices, jobs, poll=2.0):
    if not shutil.which("parallel"):
        raise SpecError("--engine parallel: GNU parallel is not installed (Debian package 'parallel'); "
                        "allowed engines here: local")
    joblog = os.path.join(os.path.abspath(out_dir), "parallel.joblog")
    cmd = ["parallel", "-j", str(jobs), "--joblog", joblog, "--line-buffer"]
    cmd += run_one_cmd(out_dir, "{}") + [":::"] + [str(i) for i in indices]
    print("[sweep] %s" % " ".join(cmd[:8] + ["..."]), flush=True)
    prog = Progress(plan, out_dir, indices, jobs=jobs)
    prog.poll()
    proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL)
    while proc.poll() is None:
        time.sleep(poll)
        prog.poll()
    prog.poll()
    if proc.returncode not in range(0, 101):  # parallel exits with the number of failed jobs
        print("[sweep] GNU parallel ended with status %d (joblog %s)" % (proc.returncode, joblog),
              file=sys.stderr)


# -- slurm ----------------------------------------------------------------------------
def query_env():
    """The environment Slurm's commands need: SLURM_CONF from the environment, else our
    one-node cluster's config when it is up (else unset: Slurm's own default)."""
    env = dict(os.environ, PATH="/usr/bin:" + os.environ.get("PATH", ""))
    ours = os.path.join(STATE_DIR, "slurm.conf")
    if not env.get("SLURM_CONF") and os.path.exists(ours) and cluster_up():
        env["SLURM_CONF"] = ours
    return env


def slurm_env():
    """query_env, refused where there is no sbatch or no cluster to submit to."""
    env = query_env()
    if not shutil.which("sbatch", path=env["PATH"]):
        raise SpecError("--engine slurm: sbatch not found (Debian package 'slurm-wlm'); allowed "
                        "engines here: local, parallel")
    if not env.get("SLURM_CONF") and not os.path.exists("/etc/slurm/slurm.conf"):
        raise SpecError("--engine slurm: SLURM_CONF is not set, there is no /etc/slurm/slurm.conf and "
                        "the one-node cluster is down: start it with `scripts/rhizodem cluster up`")
    return env


def cluster_up():
    try:
        with open(os.path.join(STATE_DIR, "slurmctld.pid")) as f:
            os.kill(int(f.read().strip()), 0)
        return True
    except (OSError, ValueError):
        return False


def write_scripts(plan, out_dir):
    sdir = os.path.join(os.path.abspath(out_dir), "slurm")
    os.makedirs(sdir, exist_ok=True)
    head = "#!/bin/bash\n# written by sweep.py for sweep %s\nexport PATH=/usr/bin:$PATH\n" % plan["sweep"]
    run = os.path.join(sdir, "run.sbatch")
    with open(run, "w") as f:
        f.write(head + 'exec %s %s run-one "%s" "$SLURM_ARRAY_TASK_ID"\n'
                % (PY, SWEEP, os.path.abspath(out_dir)))
    prep = os.path.join(sdir, "prepare.sbatch")
    with open(prep, "w") as f:
        f.write(head + 'exec %s %s prepare-one "%s" "$SLURM_ARRAY_TASK_ID"\n'
                % (PY, SWEEP, os.path.abspath(out_dir)))
    ana = os.path.join(sdir, "analyze.sbatch")
    out = os.path.abspath(out_dir)
    with open(ana, "w") as f:
        f.write(head + 'rm -f "%s/analysis.exit"\n%s %s/scripts/analyze.py "%s"\necho $? > "%s/analysis.exit"\n'
                % (out, PY, plan["repo"], out, out))
    return sdir, run, prep, ana


def sbatch(args, env):
    p = subprocess.run(["sbatch", "--parsable"] + args, env=env, capture_output=True, text=True)
    if p.returncode != 0:
        raise SpecError("sbatch %s failed (exit %d): %s" % (" ".join(args), p.returncode, p.stderr.strip()))
    return p.stdout.strip().split(";")[0]


def run_slurm(plan, out_dir, indices, throttle, wait, extra=(), prepare=(), poll=3.0):
    """The runs `indices` as sbatch job arrays, then the analysis job after them. The samples
    named in `prepare` are prepared first, one task each (`sweep.py prepare-one`): the runs of
    those samples are an array that waits for them, the others an array that starts at once
    (`throttle`: at most that many tasks at a time, per array). With `wait`, follows them all;
    False when it returns at once."""
    check_sbatch_args(extra)
    env = slurm_env()
    sdir, run, prep, ana = write_scripts(plan, out_dir)
    limit = "%%%d" % throttle if throttle else ""
    pjob = None
    if prepare:
        samples = [k for k, s in enumerate(plan["samples"]) if s["name"] in prepare]
        pjob = sbatch(prepare_job(plan, sdir, prep, samples, extra), env)
        guard.record_jobs(out_dir, [("prepare", pjob)])
        print("[sweep] slurm: preparation job %s (%d sample(s): %s, --array=%s; logs %s/prepare-K.out)"
              % (pjob, len(samples), ", ".join(sorted(prepare)), ",".join(str(k) for k in samples), sdir),
              flush=True)
    arrays = []
    for group, after in (([i for i in indices if plan["runs"][i]["sample"] not in prepare], None),
                         ([i for i in indices if plan["runs"][i]["sample"] in prepare], pjob)):
        if not group:
            continue
        array = ",".join(str(i) for i in group) + limit
        job = sbatch(array_job(plan, sdir, run, array, extra, after), env)
        guard.record_jobs(out_dir, [("array", job)])
        arrays.append(job)
        print("[sweep] slurm: array job %s (%d task%s, --array=%s, --requeue --signal=B:USR1@%d%s%s)"
              % (job, len(group), "" if len(group) == 1 else "s", array, SIGNAL_LEAD,
                 "".join(" " + e for e in extra),
                 ", after the preparations (afterany:%s)" % after if after else ""), flush=True)
    ajob = sbatch(analysis_job(plan, sdir, ana, extra, arrays), env)
    guard.record_jobs(out_dir, [("analysis", ajob)])
    print("[sweep] slurm: analysis job %s (afterany:%s)" % (ajob, ":".join(arrays)), flush=True)
    print("[sweep] slurm: task logs in %s; SLURM_CONF=%s" % (sdir, env.get("SLURM_CONF", "(default)")),
          flush=True)
    if not wait:
        print("[sweep] slurm: not waiting (--wait polls squeue and the status files)", flush=True)
        return False
    prog = Progress(plan, out_dir, indices, jobs=throttle or None)
    prog.poll()
    while any(in_queue(j, env) for j in ([pjob] if pjob else []) + arrays):
        time.sleep(poll)
        prog.poll()
    prog.poll()
    while in_queue(ajob, env):
        time.sleep(poll)
    code = read_text(os.path.join(os.path.abspath(out_dir), "analysis.exit"))
    print("[sweep] slurm: analysis job %s ended, exit status %s (log %s)"
          % (ajob, code or "unknown", os.path.join(sdir, "analyze.out")), flush=True)
    return True


# Job states after which a job does not run again (a requeued task passes through COMPLETING
# and REQUEUED back to PENDING: it is still in the queue).
FINAL_STATES = {"BOOT_FAIL", "CANCELLED", "COMPLETED", "DEADLINE", "FAILED", "NODE_FAIL",
                "OUT_OF_MEMORY", "PREEMPTED", "TIMEOUT", "REVOKED"}


def in_queue(job, env, tries=5, pause=2.0):
    """True while some task of the job is not in a final state (squeue --states=all shows the
    ones slurmctld still holds, finished or not). A busy slurmctld may time out: squeue is
    asked again, `tries` times in all, before that is an error."""
    for attempt in range(tries):
        p = subprocess.run(["squeue", "-h", "-j", job, "--states=all", "-o", "%i %T"], env=env,
                           capture_output=True, text=True)
        if p.returncode == 0 or "Invalid job id" in p.stderr:
            break
        if attempt + 1 < tries:
            time.sleep(pause)
    if p.returncode != 0:
        if "Invalid job id" in p.stderr:
            return False
        raise SpecError("squeue -j %s failed %d times (exit %d): %s"
                        % (job, tries, p.returncode, p.stderr.strip()))
    states = [line.split()[-1] for line in p.stdout.splitlines() if line.strip()]
    return any(s not in FINAL_STATES for s in states)


def read_text(path):
    try:
        with open(path) as f:
            return f.read().strip()
    except OSError:
        return None
