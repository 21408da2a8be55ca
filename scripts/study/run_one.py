"""One run of a sweep (`sweep.py run-one DIR INDEX`): run.yaml first, then the batch CLI
(or the node graph with a plan made by --graph), log.txt, and the status file last.

A batch run is `grow ... --resume --checkpoint-every S`: stopped by SIGTERM, SIGINT or
SIGUSR1 (passed on to it), it writes RUN/checkpoint.bin and exits 75, the status says
`interrupted 75 ...`, and the next run-one of the same index continues it (log.txt is then
appended to). SIGUSR1 is what Slurm sends before a time limit (sbatch --signal=B:USR1@T):
after the checkpoint the task requeues itself (`scontrol requeue $SLURM_JOB_ID`).

Exit status: 0 when the run is done (or was done already), else the run's exit code
(2 a bad point, 3 an unstable run, 75 checkpointed and stopped, 128+N killed by signal N).
"""
import os
import re
import signal
import socket
import subprocess
import sys
import time

import yaml

from study import plan as plan_mod
from study import spec as spec_mod

DIAG_RE = re.compile(r"(rhizodem: (error|run stopped)|error:|\[ERROR\]|\[FATAL\]|unstable)")
NOISE_RE = re.compile(r"(\x1b\[[0-9;]*m|(?<=\]) \[\d+\.\d+\](?=:))")  # colours, ROS time stamps
# Consequences of an error said earlier in the log: a nodelet's start-up error comes first,
# the loader's "Failed to load nodelet" and bag_report's "no bag" (the run never wrote one) after.
FOLLOW_UP = ("Failed to load nodelet", "bag_report: error: no bag")
EXIT_CHECKPOINTED = 75  # rhizodem_cli grow: stopped by a signal after writing its checkpoint


def diagnosis(log_path, start=0):
    """The last diagnostic line of a log from byte `start` on (else its last non-empty line)."""
    try:
        with open(log_path, "rb") as f:
            f.seek(start)
            text = NOISE_RE.sub("", f.read().decode(errors="replace").replace("\r", "\n"))
    except OSError:
        return "(no log)"
    lines = [l.strip() for l in text.splitlines() if l.strip()]
    hits = [l for l in lines if DIAG_RE.search(l)]
    causes = [l for l in hits if not any(f in l for f in FOLLOW_UP)]
    return (causes or hits or lines or ["(empty log)"])[-1]


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def batch_command(plan, e, rdir):
    cli = os.environ.get("RHIZODEM_CLI") or plan["cli"]
    cmd = [cli, "grow", e["scene"], "--sample", e["sample_file"], "-o", rdir, "--quiet",
           "--resume", "--checkpoint-every", spec_mod.fmt(plan.get("checkpoint_every", plan_mod.CHECKPOINT_EVERY))]
    return cmd + (["--set", e["set_arg"]] if e["set_arg"] else []), None


def graph_command(plan, e, rdir):
    cli = os.environ.get("RHIZODEM_CLI") or plan["cli"]
    setup = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(cli))), "setup.bash")
    args = ["sample:=" + e["sample_file"], "scene:=" + e["scene"],
            "bag:=" + os.path.join(rdir, "run.bag"), "overwrite:=true"]
    for k, v in e["overrides"].items():
        if k not in plan_mod.GRAPH_ARGS:
            raise ValueError("run %s: key %s cannot go through the node graph (experiment.launch "
                             "takes only %s)" % (e["run_id"], k, ", ".join(plan_mod.GRAPH_ARGS)))
        args.append("%s:=%s" % (plan_mod.GRAPH_ARGS[k], spec_mod.fmt(v)))
    port = free_port()
    env = dict(os.environ, ROS_IP="127.0.0.1", ROS_HOSTNAME="127.0.0.1",
               ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_LOG_DIR=os.path.join(rdir, "ros_log"),
               PATH="/usr/bin:" + os.environ.get("PATH", ""), PYENV_VERSION="system")
    script = 'source "$0" && exec roslaunch -p "$1" rhizodem experiment.launch "${@:2}"'
    return ["bash", "-c", script, setup, str(port)] + args, env


class Child:
    """The running command, stopped with its process group on SIGTERM/SIGINT (scancel, Ctrl-C)
    and SIGUSR1 (Slurm's warning before a time limit: then requeue the task)."""
    proc = None
    signum = None
    requeue = False
    batch = False

    @classmethod
    def stop(cls, signum, frame):
        if cls.signum is None or signum == signal.SIGUSR1:
            cls.signum = signum
        if signum == signal.SIGUSR1:
            cls.requeue = True
        if cls.proc and cls.proc.poll() is None:
            try:
                # The batch CLI checkpoints on either; the node graph stops on SIGTERM.
                os.killpg(cls.proc.pid, signal.SIGUSR1 if cls.batch and signum == signal.SIGUSR1
                          else signal.SIGTERM)
            except OSError:
                pass


def stop_line(log_path):
    """The CLI's `[grow] stopped by ...` line of the last segment in the log."""
    try:
        with open(log_path, errors="replace") as f:
            lines = [l.strip() for l in f if l.startswith("[grow] stopped by")]
    except OSError:
        lines = []
    return lines[-1][len("[grow] "):] if lines else "stopped by a signal after its checkpoint"


def requeue_self():
    """scontrol requeue of this Slurm task (it goes on from its checkpoint when it runs again)."""
    job = os.environ.get("SLURM_JOB_ID")
    if not job:
        return
    p = subprocess.run(["scontrol", "requeue", job], capture_output=True, text=True,
                       env=dict(os.environ, PATH="/usr/bin:" + os.environ.get("PATH", "")))
    msg = "[sweep] scontrol requeue %s: %s" % (job, "ok" if p.returncode == 0 else
                                               "failed (exit %d): %s" % (p.returncode, p.stderr.strip()))
    print(msg, flush=True)


def run(cmd, env, log, cwd):
    Child.proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                  env=env, cwd=cwd, start_new_session=True)
    rc = Child.proc.wait()
    return 128 - rc if rc < 0 else rc


def run_one(out_dir, index):
    plan = plan_mod.load_plan(out_dir)
    if not 0 <= index < len(plan["runs"]):
        print("run-one: index %d out of range: the sweep has runs 0..%d" % (index, len(plan["runs"]) - 1),
              file=sys.stderr)
        return 2
    e = plan["runs"][index]
    rdir = plan_mod.run_dir(out_dir, e)
    if plan_mod.read_status(rdir) == "done":
        print("[sweep] %s: done already" % e["run_id"])
        return 0
    os.makedirs(rdir, exist_ok=True)
    status = os.path.join(rdir, "status")
    if not os.path.exists(e["sample_file"]):
        # A sample to prepare that is not there: its preparation failed (and gave this run
        # its diagnosis, kept) or has not run.
        line = plan_mod.read_status(rdir)
        if not (line or "").startswith("failed"):
            prepared = any(s["name"] == e["sample"] and s["prepare"] for s in plan["samples"])
            line = "failed 1 sample %s: no file %s%s" % (
                e["sample"], e["sample_file"], " (its preparation has not run: prepare-one)" if prepared else "")
            plan_mod.atomic_write(status, line + "\n")
        print("[sweep] %s: %s" % (e["run_id"], line), flush=True)
        return 1
    if os.path.exists(status):
        os.remove(status)
    meta = {k: e[k] for k in ("run_id", "kind", "sample", "sample_file", "scene", "overrides", "group")}
    meta["index"] = index
    meta["engine"] = "graph" if plan["graph"] else "batch"
    meta["code_version"] = plan["code_version"]
    mean_d = plan_mod.sample_mean_d(e["sample_file"])
    if mean_d is not None:
        meta["mean_d"] = mean_d
    plan_mod.atomic_write(os.path.join(rdir, "run.yaml"), yaml.safe_dump(meta, sort_keys=False))
    Child.batch = not plan["graph"]
    for s in (signal.SIGTERM, signal.SIGINT, signal.SIGUSR1):
        signal.signal(s, Child.stop)
    log_path = os.path.join(rdir, "log.txt")
    t0 = time.monotonic()
    # A run that goes on from its checkpoint keeps the log of its earlier part.
    resuming = Child.batch and os.path.exists(os.path.join(rdir, "checkpoint.bin"))
    with open(log_path, "a" if resuming else "w") as log:
        try:
            cmd, env = (graph_command if plan["graph"] else batch_command)(plan, e, rdir)
            log.write("$ %s\n" % " ".join(cmd))
            log.flush()
            rc = run(cmd, env, log, plan["repo"])
            if rc == 0 and plan["graph"] and Child.signum is None:
                report = [sys.executable, os.path.join(plan["repo"], "scripts", "bag_report.py"),
                          os.path.join(rdir, "run.bag")]
                log.write("$ %s\n" % " ".join(report))
                log.flush()
                rc = run(report, None, log, plan["repo"])
        except (OSError, ValueError) as err:
            log.write("rhizodem: error: cannot run: %s\n" % err)
            rc = 127
    if Child.batch and rc == EXIT_CHECKPOINTED:
        line = "interrupted %d %s; it goes on from its checkpoint when run again" % (rc, stop_line(log_path))
    elif Child.signum is not None:
        rc = 128 + Child.signum
        line = "failed %d stopped by signal %d (%s)" % (rc, Child.signum, signal.Signals(Child.signum).name)
    else:
        line = "done" if rc == 0 else "failed %d %s" % (rc, diagnosis(log_path))
    plan_mod.atomic_write(status, line + "\n")
    print("[sweep] %s: %s (%.1f s)" % (e["run_id"], line, time.monotonic() - t0), flush=True)
    if Child.requeue:  # last: Slurm ends this task when it takes the requeue
        requeue_self()
    return rc
