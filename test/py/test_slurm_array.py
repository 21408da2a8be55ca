"""One-node Slurm end to end: `cluster up` (twice), a 3-run sweep as an sbatch job array
(throttled to 2) with the analysis job afterany, every run done, `cluster down`.
The cluster gets its own state dir and ports, so a cluster of the user's stays untouched."""
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import unittest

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

        sample = os.path.join(self.tmp, "small.sample")
        subprocess.run([CLI, "prepare", os.path.join(REPO, "config/small_sample.yaml"), "-o", sample,
                        "--quiet"], check=True, capture_output=True)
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

        down = self.cluster("down")
        self.assertEqual(down.returncode, 0, down.stdout + down.stderr)
        self.assertIn("stopped slurmctld", down.stdout)
        self.assertEqual(self.cluster("status").returncode, 1)
        print("\n[test_slurm_array] cluster up %.1f s, 3-run sweep through sbatch %.1f s, total %.1f s"
              % (t_up, t_sweep, time.monotonic() - t0), file=sys.stderr)


if __name__ == "__main__":
    unittest.main()
