"""One sweep at a time in an output directory. Two invocations that run the same runs at once
would write the same run folders and checkpoints: while one `sweep` works in DIR it holds
DIR/sweep.lock (flock; the file says which process), and the Slurm jobs it submits are listed
in DIR/slurm/jobs.txt. A later invocation is refused while the lock is held or while a job
listed there is still in the queue, naming it, instead of submitting the runs a second time."""
import fcntl
import os
import shutil
import subprocess
import sys
import time

from study.spec import SpecError

_held = []  # the open lock files of this process (closed, and so released, at exit)


def make_dir(out_dir):
    """DIR and its parents, or SpecError naming DIR and why not."""
    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as e:
        raise SpecError("-o %s: cannot make the output folder (%s); nothing was run" % (out_dir, e.strerror))


def lock(out_dir):
    """Take DIR/sweep.lock for this process, or refuse: another sweep works here."""
    make_dir(out_dir)
    path = os.path.join(out_dir, "sweep.lock")
    f = open(path, "a+")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        f.seek(0)
        who = f.read().strip() or "a process"
        f.close()
        raise SpecError("%s: another sweep is working in this directory (%s); wait for it to end, "
                        "or stop it, then run the same command again" % (out_dir, who))
    f.seek(0)
    f.truncate()
    f.write("pid %d on %s since %s" % (os.getpid(), os.uname().nodename,
                                       time.strftime("%Y-%m-%d %H:%M:%S")))
    f.flush()
    _held.append(f)


def jobs_file(out_dir):
    return os.path.join(out_dir, "slurm", "jobs.txt")


def record_jobs(out_dir, jobs):
    """Append (kind, job id) lines to DIR/slurm/jobs.txt."""
    os.makedirs(os.path.dirname(jobs_file(out_dir)), exist_ok=True)
    with open(jobs_file(out_dir), "a") as f:
        for kind, job in jobs:
            f.write("%s %s\n" % (kind, job))


def check_no_jobs_queued(out_dir, in_queue, env):
    """Refuse while a job of an earlier submission into DIR is in the queue. Without squeue
    here (the directory was moved to another machine) the check is left out, with a warning."""
    try:
        with open(jobs_file(out_dir)) as f:
            listed = [line.split() for line in f if len(line.split()) == 2]
    except OSError:
        return
    if not listed:
        return
    if not shutil.which("squeue", path=env.get("PATH")):
        print("[sweep] warning: %s lists Slurm jobs of earlier submissions, and there is no squeue "
              "here to ask whether they still run" % jobs_file(out_dir), file=sys.stderr)
        return
    try:
        queued = [(kind, job) for kind, job in listed if in_queue(job, env)]
    except (SpecError, subprocess.SubprocessError) as e:
        raise SpecError("%s: cannot tell whether the Slurm jobs of an earlier submission still run "
                        "(%s); if that cluster is gone (a one-node cluster stopped), delete %s and run "
                        "the same command again" % (out_dir, e, jobs_file(out_dir)))
    if queued:
        ids = ",".join(job for _, job in queued)
        raise SpecError("%s: Slurm jobs of an earlier submission are still in the queue: %s; wait for "
                        "them (squeue -j %s) or cancel them (scancel %s), then run the same command "
                        "again" % (out_dir, ", ".join("%s (%s)" % (job, kind) for kind, job in queued),
                                   ids, ids.replace(",", " ")))
