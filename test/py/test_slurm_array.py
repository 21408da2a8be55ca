"""One-node Slurm end to end: `cluster up` (twice), a 3-run sweep as an sbatch job array
(throttled to 2) with the analysis job afterany, every run done; then a task requeued with
`scontrol requeue` after its first checkpoint goes on from it and ends with the results of
an uninterrupted run, bit for bit; `cluster down` last. The tests run in name order on one
cluster, which gets its own state dir and ports, so a cluster of the user's stays untouched."""
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import unittest

import yaml

REPO = os.environ.get("RHIZODEM_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
SWEEP = os.path.join(REPO, "scripts", "sweep.py")
CLUSTER = os.path.join(REPO, "scripts", "cluster.sh")
CLI = os.environ.get("RHIZODEM_CLI") or os.path.join(REPO, ".ws/devel/lib/rhizodem/rhizodem_cli")


def free_port_pair():
    for _ in range(50):
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        p = s.getsockname()[1]
        s.close()
        try:
            t = socket.socket()
            t.bind(("0.0.0.0", p + 1))
            t.close()
            return p
        except OSError:
            continue
    raise AssertionError("no two free consecutive ports")


class SlurmArrayTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="test_slurm_array-")
        cls.state = os.path.join(cls.tmp, "slurm")
        cls.env = dict(os.environ, RHIZODEM_SLURM_DIR=cls.state, RHIZODEM_SLURM_PORT=str(free_port_pair()),
                       SLURM_CONF=os.path.join(cls.state, "slurm.conf"), RHIZODEM_CLI=CLI,
                       RHIZODEM_SOURCE_DIR=REPO, PATH="/usr/bin:/usr/sbin:/bin:/sbin:" + os.environ["PATH"])
        cls.sample = os.path.join(cls.tmp, "small.sample")
        subprocess.run([CLI, "prepare", os.path.join(REPO, "config/small_sample.yaml"), "-o", cls.sample,
                        "--quiet"], check=True, capture_output=True)

    @classmethod
    def tearDownClass(cls):
        subprocess.run(["bash", CLUSTER, "down"], env=cls.env, capture_output=True, timeout=60)
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def cluster(self, cmd):
        return subprocess.run(["bash", CLUSTER, cmd], env=self.env, capture_output=True, text=True, timeout=90)

    def test_array_sweep_end_to_end(self):
        self.assertTrue(os.access(CLI, os.X_OK), "rhizodem_cli not built at %s" % CLI)
        t0 = time.monotonic()
        up = self.cluster("up")
        self.assertEqual(up.returncode, 0, up.stdout + up.stderr)
        self.assertIn("export SLURM_CONF=%s/slurm.conf" % self.state, up.stdout)
        again = self.cluster("up")
        self.assertEqual(again.returncode, 0, again.stdout + again.stderr)
        self.assertIn("already up", again.stdout)
        st = self.cluster("status")
        self.assertEqual(st.returncode, 0, st.stdout + st.stderr)
        self.assertIn("idle", st.stdout)
        t_up = time.monotonic() - t0

        sample = self.sample
        spec = os.path.join(self.tmp, "spec.yaml")
        with open(spec, "w") as f:
            f.write("sweep: slurm3\nscene: config/grow_default.yaml\nsamples: {small: %s}\n"
                    "set: {root.max_depth: 0.002}\naxes: {root.seed_x: [0.3, 0.5, 0.7]}\n" % sample)
        out = os.path.join(self.tmp, "out")
        t1 = time.monotonic()
        p = subprocess.run([sys.executable, SWEEP, spec, "-o", out, "--engine", "slurm", "--throttle", "2",
                            "--wait"], env=self.env, capture_output=True, text=True, timeout=240)
        t_sweep = time.monotonic() - t1
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("--array=0,1,2%2", p.stdout)
        job = p.stdout.split("array job ")[1].split(" ")[0]
        self.assertIn("(afterany:%s)" % job, p.stdout)
        self.assertIn("progress: 3/3 done, 0 failed, 0 left", p.stdout)
        for x in ("0.3", "0.5", "0.7"):
            with open(os.path.join(out, "runs", "small__x" + x, "status")) as f:
                self.assertEqual(f.read().strip(), "done")
        for i in range(3):
            self.assertTrue(os.path.exists(os.path.join(out, "slurm", "task-%d.out" % i)))
        # The analysis job ran after the array (its exit status is the analysis' own business).
        self.assertTrue(os.path.exists(os.path.join(out, "analysis.exit")), p.stdout)
        self.assertIn("analysis job", p.stdout)
        self.assertIn("--requeue --signal=B:USR1@", p.stdout)
        print("\n[test_slurm_array] cluster up %.1f s, 3-run sweep through sbatch %.1f s, total %.1f s"
              % (t_up, t_sweep, time.monotonic() - t0), file=sys.stderr)

    def test_preparations_are_slurm_tasks(self):
        """Samples to prepare are prepared by an array of their own (not where sweep runs); the
        runs of a sample at hand start at once, the others wait for it (afterany); a sample that
        cannot be prepared fails its runs with the preparation's diagnosis."""
        up = self.cluster("up")
        self.assertEqual(up.returncode, 0, up.stdout + up.stderr)
        spec = os.path.join(self.tmp, "prep.yaml")
        with open(spec, "w") as f:
            f.write("sweep: prep3\nscene: config/grow_default.yaml\nsamples:\n  small: %s\n"
                    "  seed2: {prepare: config/small_sample.yaml, prepare_set: {particles.seed: 2}}\n"
                    "  broken: {prepare: config/small_sample.yaml, prepare_set: {diagnostics.max_overlap: 0.001}}\n"
                    "set: {root.max_depth: 0.002}\naxes: {root.seed_x: [0.5]}\n" % self.sample)
        out = os.path.join(self.tmp, "prep")
        p = subprocess.run([sys.executable, SWEEP, spec, "-o", out, "--engine", "slurm", "--wait"],
                           env=self.env, capture_output=True, text=True, timeout=240)
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)  # the broken sample's run failed
        self.assertIn("preparation job", p.stdout)
        self.assertNotIn("preparing sample", p.stdout + p.stderr)  # not here: in the tasks
        pjob = p.stdout.split("preparation job ")[1].split(" ")[0]
        self.assertIn("after the preparations (afterany:%s)" % pjob, p.stdout)
        self.assertIn("progress: 2/3 done, 1 failed, 0 left", p.stdout)
        status = {}
        for name in ("small", "seed2", "broken"):
            with open(os.path.join(out, "runs", name + "__x0.5", "status")) as f:
                status[name] = f.read().strip()
        self.assertEqual(status["small"], "done")
        self.assertEqual(status["seed2"], "done")
        self.assertTrue(status["broken"].startswith("failed"), status)
        self.assertIn("sample broken could not be prepared", status["broken"])
        self.assertIn("above diagnostics.max_overlap = 0.001", status["broken"])
        self.assertTrue(os.path.exists(os.path.join(out, "samples", "seed2.sample")))
        logs = ""
        for name in os.listdir(os.path.join(out, "slurm")):
            if name.startswith("prepare-"):
                with open(os.path.join(out, "slurm", name)) as f:
                    logs += f.read()
        self.assertIn("preparing sample seed2", logs)
        self.assertIn("preparing sample broken", logs)

    def test_a_second_submission_is_refused_while_the_first_is_queued(self):
        """Submitting the same sweep again while its array is still in the queue would run its
        runs twice at once into the same folders: refused, naming the jobs; once they are gone
        (scancel), the same command submits again."""
        up = self.cluster("up")
        self.assertEqual(up.returncode, 0, up.stdout + up.stderr)
        spec = os.path.join(self.tmp, "twice.yaml")
        with open(spec, "w") as f:
            f.write("sweep: twice\nscene: config/grow_default.yaml\nsamples: {small: %s}\n"
                    "set: {root.max_depth: 0.002}\naxes: {root.seed_x: [0.5]}\n" % self.sample)
        out = os.path.join(self.tmp, "twice")
        sweep = [sys.executable, SWEEP, spec, "-o", out, "--engine", "slurm"]
        first = subprocess.run(sweep + ["--sbatch=--begin=now+300"], env=self.env, capture_output=True,
                               text=True, timeout=60)
        self.assertEqual(first.returncode, 0, first.stdout + first.stderr)
        job = first.stdout.split("array job ")[1].split(" ")[0]
        ajob = first.stdout.split("analysis job ")[1].split(" ")[0]
        again = subprocess.run(sweep, env=self.env, capture_output=True, text=True, timeout=60)
        self.assertEqual(again.returncode, 2, again.stdout + again.stderr)
        self.assertIn("Slurm jobs of an earlier submission are still in the queue: %s (array), %s (analysis)"
                      % (job, ajob), again.stderr)
        self.assertEqual(again.stdout.count("array job"), 0)
        subprocess.run(["scancel", job, ajob], env=self.env, check=True, timeout=30)
        t0 = time.monotonic()
        while time.monotonic() - t0 < 60 and subprocess.run(
                ["squeue", "-h", "-j", "%s,%s" % (job, ajob)], env=self.env, capture_output=True,
                text=True).stdout.strip():
            time.sleep(0.5)
        third = subprocess.run(sweep + ["--wait"], env=self.env, capture_output=True, text=True, timeout=240)
        self.assertEqual(third.returncode, 0, third.stdout + third.stderr)
        self.assertIn("progress: 1/1 done, 0 failed, 0 left", third.stdout)

    def task_state(self, task):
        return subprocess.run(["squeue", "-h", "-j", task, "-o", "%T"], env=self.env,
                              capture_output=True, text=True).stdout.strip()

    def release(self, task, t1):
        """Slurm holds a requeued job for its credential lifetime + 1 s (cred_expire, 121 s by
        default) before it may start again: once the task is pending again, let it start soon.
        Not at once: a credential made in the same second as the old one's revocation is taken
        for the revoked one, and slurmd fails the job ("Killing non-startable batch JobId=…: Job
        credential revoked"); 3 s later, and with the update itself waking the scheduler (a
        begin time in the future would wait for its next periodic pass, up to 60 s)."""
        state = self.task_state(task)
        while state != "PENDING" and time.monotonic() - t1 < 300:
            time.sleep(0.1)
            state = self.task_state(task)
        self.assertEqual(state, "PENDING", "the requeued task %s is not pending again (%s)\n%s"
                         % (task, state, self.story()))
        time.sleep(3.0)
        u = subprocess.run(["scontrol", "update", "jobid=" + task, "StartTime=now"], env=self.env,
                           capture_output=True, text=True)
        self.assertEqual(u.returncode, 0, u.stdout + u.stderr)

    @staticmethod
    def resumes(log_path):
        try:
            with open(log_path) as f:
                return f.read().count("[grow] resuming from")
        except OSError:
            return 0

    def test_requeue_goes_on_from_the_checkpoint(self):
        """A one-task array; `scontrol requeue` of the task once its first checkpoint is written:
        Slurm stops it (SIGTERM: it checkpoints again and exits 75) and runs it again (3 s later:
        the test shortens Slurm's 121 s hold on requeued jobs); then SIGUSR1 to its batch shell, as
        --signal=B:USR1@T sends before a time limit: it checkpoints and requeues itself. It goes
        on with --resume to the cap force, shape and summary of an uninterrupted run. The sweep
        passes its --sbatch options (a time limit, a partition, a comment) to the task."""
        self.assertTrue(os.access(CLI, os.X_OK), "rhizodem_cli not built at %s" % CLI)
        up = self.cluster("up")  # the cluster of the first test, or a new one when run alone
        self.assertEqual(up.returncode, 0, up.stdout + up.stderr)
        # 18 mm: about 3 s of growth on an AMD EPYC of 2026-12-24 (6 mm took as long at
        # time.safety 0.1; 12 s on the Xeon), so that the task is still running when each
        # signal comes (checkpoints every 0.3 s).
        depth, x = "0.018", "0.5"
        ref = os.path.join(self.tmp, "uninterrupted")
        t0 = time.monotonic()
        r = subprocess.run([CLI, "grow", os.path.join(REPO, "config/grow_default.yaml"), "--sample", self.sample,
                            "-o", ref, "--quiet", "--set", "root.max_depth=%s,root.seed_x=%s" % (depth, x)],
                           capture_output=True, text=True, timeout=600)
        self.assertEqual(r.returncode, 0, r.stderr)
        t_ref = time.monotonic() - t0
        spec = os.path.join(self.tmp, "requeue.yaml")
        with open(spec, "w") as f:
            f.write("sweep: requeue\nscene: config/grow_default.yaml\nsamples: {small: %s}\n"
                    "set: {root.max_depth: %s}\naxes: {root.seed_x: [%s]}\n" % (self.sample, depth, x))
        out = os.path.join(self.tmp, "requeue")
        run = os.path.join(out, "runs", "small__x" + x)
        t1 = time.monotonic()
        sweep_log = os.path.join(self.tmp, "requeue-sweep.out")
        with open(sweep_log, "w") as f:
            sweep = subprocess.Popen([sys.executable, SWEEP, spec, "-o", out, "--engine", "slurm", "--wait",
                                      "--checkpoint-every", "0.3", "--sbatch=--time=00:20:00",
                                      "--sbatch=--partition=main", "--sbatch=--comment=rhizodem-test"],
                                     env=self.env, stdout=f, stderr=subprocess.STDOUT, text=True)

        def story():
            """What the sweep, the task and the run said, for a failure's message."""
            parts = []
            for name, path in (("sweep", sweep_log), ("task", os.path.join(out, "slurm", "task-0.out")),
                               ("run", os.path.join(run, "log.txt")),
                               ("slurmctld", os.path.join(self.state, "slurmctld.log"))):
                try:
                    with open(path, errors="replace") as f:
                        parts.append("--- %s (%s):\n%s" % (name, path, f.read()[-3000:]))
                except OSError as e:
                    parts.append("--- %s: %s" % (name, e))
            return "\n".join(parts)
        self.story = story
        try:
            ckpt = os.path.join(run, "checkpoint.bin")
            while not os.path.exists(ckpt) and sweep.poll() is None and time.monotonic() - t1 < 300:
                time.sleep(0.1)
            self.assertTrue(os.path.exists(ckpt), "no checkpoint of the running task (sweep exit %s)\n%s"
                            % (sweep.poll(), story()))
            task = subprocess.run(["squeue", "-h", "--name", "sweep-requeue", "-t", "R", "-o", "%i"],
                                  env=self.env, capture_output=True, text=True).stdout.split()
            self.assertEqual(len(task), 1, "one running task, got %r" % task)
            # The --sbatch options reached the task (a time limit, as a real cluster's would be).
            shown = subprocess.run(["scontrol", "show", "job", task[0]], env=self.env, capture_output=True,
                                   text=True).stdout
            for want in ("TimeLimit=00:20:00", "Partition=main", "Comment=rhizodem-test"):
                self.assertIn(want, shown)
            q = subprocess.run(["scontrol", "requeue", task[0]], env=self.env, capture_output=True, text=True)
            self.assertEqual(q.returncode, 0, q.stdout + q.stderr)
            t_requeue = time.monotonic() - t1
            self.release(task[0], t1)
            # Then Slurm's warning before a time limit (sbatch --signal=B:USR1@T), sent now: the
            # batch shell (run-one) passes it on, the run checkpoints, and the task requeues itself.
            log_path = os.path.join(run, "log.txt")
            while self.resumes(log_path) < 1 and sweep.poll() is None and time.monotonic() - t1 < 300:
                time.sleep(0.1)
            self.assertEqual(self.resumes(log_path), 1, "the requeued task did not start again (sweep exit "
                             "%s)\n%s" % (sweep.poll(), story()))
            time.sleep(0.3)
            k = subprocess.run(["scancel", "--batch", "--signal=USR1", task[0]], env=self.env,
                               capture_output=True, text=True)
            self.assertEqual(k.returncode, 0, k.stdout + k.stderr)
            t_usr1 = time.monotonic() - t1
            self.release(task[0], t1)
            sweep.wait(timeout=400)
        finally:
            if sweep.poll() is None:
                sweep.kill()
        t_sweep = time.monotonic() - t1
        with open(sweep_log) as f:
            text = f.read()
        self.assertEqual(sweep.returncode, 0, story())
        self.assertIn("progress: 1/1 done, 0 failed, 0 left", text)
        with open(os.path.join(run, "status")) as f:
            self.assertEqual(f.read().strip(), "done")
        self.assertGreaterEqual(os.path.getmtime(os.path.join(out, "analysis.exit")),
                                os.path.getmtime(os.path.join(run, "status")),
                                "the analysis job (afterany) waited for the requeued task to finish")
        with open(os.path.join(run, "log.txt")) as f:
            log = f.read()
        self.assertIn("[grow] resuming from %s: step " % ckpt, log, "the requeued task went on from its checkpoint")
        self.assertFalse(os.path.exists(ckpt), "the finished run keeps no checkpoint")
        with open(os.path.join(out, "slurm", "task-0.out")) as f:
            task_log = f.read()
        self.assertIn("[sweep] small__x%s: done" % x, task_log, "the task's log (appended to when requeued)")
        for name in ("cap_force.csv", "shape.csv", "particles.csv", "contacts.csv", "root_final.csv"):
            with open(os.path.join(run, name), "rb") as a, open(os.path.join(ref, name), "rb") as b:
                self.assertTrue(a.read() == b.read(), "%s of the requeued task differs from the uninterrupted run's" % name)
        with open(os.path.join(run, "summary.yaml")) as a, open(os.path.join(ref, "summary.yaml")) as b:
            sa, sb = yaml.safe_load(a), yaml.safe_load(b)
        for k in ("steps", "elements", "records_below_surface", "mean_force_mg", "std_force_mg", "max_force_mg"):
            self.assertEqual(sa[k], sb[k], k)
        self.assertEqual(sa["restarts"], 2)
        self.assertIn("[grow] stopped by SIGUSR1", log)
        self.assertIn("[sweep] scontrol requeue ", task_log)
        self.assertIn(": ok", task_log.split("[sweep] scontrol requeue ")[1].split("\n")[0])
        how = "checkpointed at SIGTERM, status interrupted 75" if "[grow] stopped by SIGTERM" in log and \
            "small__x%s: interrupted 75" % x in task_log else "killed, went on from the last periodic checkpoint"
        print("\n[test_slurm_array] requeue: uninterrupted run %.1f s; task requeued by scontrol %.1f s after "
              "submission (%s), SIGUSR1 at %.1f s (requeued itself), done after %.1f s, restarts %d, "
              "mean_force_mg %s both" % (t_ref, t_requeue, how, t_usr1, t_sweep, sa["restarts"],
                                         sa["mean_force_mg"]), file=sys.stderr)

    def test_z_cluster_down(self):
        down = self.cluster("down")
        self.assertEqual(down.returncode, 0, down.stdout + down.stderr)
        self.assertIn("stopped slurmctld", down.stdout)
        self.assertEqual(self.cluster("status").returncode, 1)


if __name__ == "__main__":
    unittest.main()
