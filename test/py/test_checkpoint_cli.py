"""`rhizodem_cli grow --checkpoint-every S --resume`: a grow in the 200-disk sample stopped by
SIGTERM after its first checkpoint exits 75 with DIR/checkpoint.bin; the same command with
--resume finishes it with the cap_force.csv, shape.csv, final state and summary numbers of
an uninterrupted run, bit for bit, and removes the checkpoint. A checkpoint of another run, a
corrupt one, or outputs shorter than the checkpoint recorded are refused (exit 2) naming the
file and what differs, with nothing changed. Without --resume, a folder that holds a
checkpoint or a finished run's outputs is refused (exit 2, nothing changed) unless
--overwrite says to replace them."""
import os
import shutil
import signal
import subprocess
import tempfile
import time
import unittest

import yaml

REPO = os.environ.get("RHIZODEM_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("RHIZODEM_CLI") or os.path.join(REPO, ".ws/devel/lib/rhizodem/rhizodem_cli")
SCENE = os.path.join(REPO, "config/grow_default.yaml")
DEPTH = "root.max_depth=0.009"
OUTPUTS = ("cap_force.csv", "shape.csv", "particles.csv", "contacts.csv", "root_final.csv")
SAME_KEYS = ("stop_reason", "steps", "time", "depth", "elements", "records_below_surface",
             "mean_force_mg", "std_force_mg", "max_force_mg", "mean_force")


def read(path, mode="r"):
    with open(path, mode) as f:
        return f.read()


def summary(d):
    return yaml.safe_load(read(os.path.join(d, "summary.yaml")))


class CheckpointCliTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not os.access(CLI, os.X_OK):
            raise AssertionError("rhizodem_cli not built at %s (set RHIZODEM_CLI)" % CLI)
        cls.tmp = tempfile.mkdtemp(prefix="test_checkpoint_cli-")
        cls.sample = os.path.join(cls.tmp, "small.sample")
        subprocess.run([CLI, "prepare", os.path.join(REPO, "config/small_sample.yaml"), "-o", cls.sample,
                        "--quiet"], check=True, capture_output=True)
        cls.full = os.path.join(cls.tmp, "full")
        t0 = time.monotonic()
        p = cls.grow(cls.full)
        cls.full_seconds = time.monotonic() - t0
        if p.returncode != 0:
            raise AssertionError("the uninterrupted run failed: " + p.stderr)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    @classmethod
    def grow(cls, out, *extra, sets=(DEPTH,)):
        cmd = [CLI, "grow", SCENE, "--sample", cls.sample, "-o", out, "--quiet"]
        for s in sets:
            cmd += ["--set", s]
        return subprocess.run(cmd + list(extra), capture_output=True, text=True, timeout=600)

    def interrupted(self, out):
        """A run stopped by SIGTERM once its first periodic checkpoint is there. Checkpoints
        every 0.3 s and the signal 0.15 s after the first: the run (9 mm, 1.0 s on an AMD EPYC
        of 2026-12-24; 3 mm took 1.4 s at time.safety 0.1, 4 times that on the Xeon) is still going."""
        cmd = [CLI, "grow", SCENE, "--sample", self.sample, "-o", out, "--quiet", "--set", DEPTH,
               "--checkpoint-every", "0.3", "--resume"]
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        ckpt = os.path.join(out, "checkpoint.bin")
        t0 = time.monotonic()
        while not os.path.exists(ckpt) and proc.poll() is None and time.monotonic() - t0 < 300:
            time.sleep(0.05)
        self.assertIsNone(proc.poll(), "the run ended before its first checkpoint")
        time.sleep(0.15)
        proc.send_signal(signal.SIGTERM)
        stdout, stderr = proc.communicate(timeout=120)
        self.assertEqual(proc.returncode, 75, stderr)
        self.assertIn("stopped by SIGTERM at step", stderr)
        self.assertIn("--resume continues it", stderr)
        self.assertTrue(os.path.exists(ckpt))
        self.assertFalse(os.path.exists(os.path.join(out, "summary.yaml")), "no summary of an unfinished run")
        return stderr

    def test_sigterm_then_resume_gives_the_uninterrupted_run(self):
        out = os.path.join(self.tmp, "int")
        self.interrupted(out)
        cap_at_stop = read(os.path.join(out, "cap_force.csv"))
        full_cap = read(os.path.join(self.full, "cap_force.csv"))
        self.assertTrue(full_cap.startswith(cap_at_stop), "what was written is the run's beginning")
        self.assertLess(len(cap_at_stop), len(full_cap))
        p = self.grow(out, "--checkpoint-every", "1", "--resume")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("[grow] resuming from %s/checkpoint.bin: step " % out, p.stderr)
        for name in OUTPUTS:
            self.assertEqual(read(os.path.join(out, name), "rb"), read(os.path.join(self.full, name), "rb"),
                             "%s differs from the uninterrupted run's" % name)
        a, b = summary(out), summary(self.full)
        for k in SAME_KEYS:
            self.assertEqual(a[k], b[k], k)
        self.assertEqual(a["restarts"], 1)
        self.assertNotIn("restarts", b)
        self.assertFalse(os.path.exists(os.path.join(out, "checkpoint.bin")), "a finished run keeps no checkpoint")
        print("\n[test_checkpoint_cli] uninterrupted %.1f s, mean_force_mg %s both ways"
              % (self.full_seconds, a["mean_force_mg"]))

    def files(self, out):
        return {n: read(os.path.join(out, n), "rb") for n in sorted(os.listdir(out))}

    def test_without_resume_an_interrupted_run_is_kept(self):
        out = os.path.join(self.tmp, "forgot")
        self.interrupted(out)
        before = self.files(out)
        p = self.grow(out)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("grow: '%s/checkpoint.bin' is the checkpoint of a run that has not finished: "
                      "--resume goes on from it, --overwrite starts over" % out, p.stderr)
        self.assertEqual(self.files(out), before, "nothing changed")
        p = self.grow(out, "--resume")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("[grow] resuming from %s/checkpoint.bin" % out, p.stderr)
        self.assertEqual(read(os.path.join(out, "cap_force.csv"), "rb"),
                         read(os.path.join(self.full, "cap_force.csv"), "rb"))

    def test_a_finished_run_is_replaced_only_with_overwrite(self):
        out = os.path.join(self.tmp, "again")
        shutil.copytree(self.full, out)
        before = self.files(out)
        p = self.grow(out, sets=(DEPTH, "root.kb=0.5"))
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("grow: '{0}/summary.yaml', '{0}/cap_force.csv', '{0}/shape.csv' already there: "
                      "--overwrite replaces them".format(out), p.stderr)
        self.assertEqual(self.files(out), before, "nothing changed")
        p = self.grow(out, "--resume", "--overwrite")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("--resume and --overwrite together", p.stderr)
        self.assertEqual(self.files(out), before, "nothing changed")
        os.makedirs(os.path.join(out, "snapshots"))  # as an earlier run with --snapshots left it
        with open(os.path.join(out, "snapshots", "index.csv"), "w") as f:
            f.write("step,time,particles,contacts,root_bodies,exact\n0,0,200,0,1,1\n")
        p = self.grow(out, "--overwrite", sets=(DEPTH, "root.kb=0.5"))
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertFalse(os.path.exists(os.path.join(out, "snapshots")), "the earlier run's snapshots went")
        self.assertRegex(read(os.path.join(out, "scene.yaml")), r"\n  kb: 0\.5 ")
        self.assertNotEqual(read(os.path.join(out, "cap_force.csv"), "rb"), before["cap_force.csv"])

    def test_resume_without_a_checkpoint_starts_the_run(self):
        out = os.path.join(self.tmp, "fresh")
        p = self.grow(out, "--resume", sets=("root.max_depth=0.0005",))
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("--resume: no checkpoint", p.stderr)
        self.assertNotIn("restarts", summary(out))

    def test_bad_or_foreign_checkpoints_are_refused_and_change_nothing(self):
        out = os.path.join(self.tmp, "bad")
        self.interrupted(out)
        ckpt = os.path.join(out, "checkpoint.bin")
        cap = os.path.join(out, "cap_force.csv")
        before = {n: read(os.path.join(out, n), "rb") for n in ("checkpoint.bin", "cap_force.csv", "shape.csv")}

        def unchanged():
            for n, data in before.items():
                self.assertEqual(read(os.path.join(out, n), "rb"), data, "%s was changed" % n)

        # Another scene: root.kb differs.
        p = self.grow(out, "--resume", sets=(DEPTH, "root.kb=0.5"))
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("checkpoint '%s' was written by another run" % ckpt, p.stderr)
        self.assertIn("root.kb is 1 in the checkpoint and 0.5 here", p.stderr)
        unchanged()
        # Another sample of the same scene: one disk of ours moved by a nanometre.
        other = os.path.join(self.tmp, "other.sample")
        lines = read(self.sample).split("\n")
        i = lines.index("--- data") + 2  # the first particle line: move the disk a little
        x = lines[i].split(" ")
        x[0] = float.hex(float.fromhex(x[0]) + 1e-9)
        lines[i] = " ".join(x)
        # The sample's checksum covers the data lines: recompute it as the writer does.
        data = lines[lines.index("--- data") + 1:]
        h = 0xcbf29ce484222325
        for line in data:
            if line.startswith("checksum "):
                break
            for c in (line + "\n").encode():
                h = ((h ^ c) * 0x100000001b3) & 0xffffffffffffffff
        lines = [("checksum %016x" % h) if l.startswith("checksum ") else l for l in lines]
        with open(other, "w") as f:
            f.write("\n".join(lines))
        p = subprocess.run([CLI, "grow", SCENE, "--sample", other, "-o", out, "--quiet", "--set", DEPTH,
                            "--resume"], capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("was written by another run", p.stderr)
        self.assertIn("sample.state is ", p.stderr)
        unchanged()
        # A corrupt checkpoint.
        data = bytearray(before["checkpoint.bin"])
        data[len(data) // 2] ^= 0x40
        with open(ckpt, "wb") as f:
            f.write(data)
        p = self.grow(out, "--resume")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("checkpoint '%s': checksum mismatch" % ckpt, p.stderr)
        with open(ckpt, "wb") as f:
            f.write(before["checkpoint.bin"])
        # Records lost since the checkpoint: the cap-force file is shorter than it was then.
        with open(cap, "r+b") as f:
            f.truncate(100)
        p = self.grow(out, "--resume")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("records were lost", p.stderr)
        self.assertIn("has only 100", p.stderr)
        self.assertEqual(os.path.getsize(cap), 100, "nothing was cut or written")
        # A bad option value.
        p = self.grow(out, "--checkpoint-every", "-1")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("--checkpoint-every = '-1'", p.stderr)
        # A checkpoint of another build goes on, with a warning, and says so in the summary.
        for n, data in before.items():
            with open(os.path.join(out, n), "wb") as f:
                f.write(data)
        data = before["checkpoint.bin"]
        n = int.from_bytes(data[16:24], "little")  # the code version: after magic, format, byte order
        old = data[24:24 + n].decode()
        # The writer's version in the header and in the list of the run's builds.
        data = bytearray(data.replace(old.encode(), (old[:-1] + "X").encode()))
        h = 0xcbf29ce484222325
        for c in bytes(data[:-8]):
            h = ((h ^ c) * 0x100000001b3) & 0xffffffffffffffff
        data[-8:] = h.to_bytes(8, "little")
        with open(ckpt, "wb") as f:
            f.write(data)
        p = self.grow(out, "--resume")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("was written by code version %sX, this is %s" % (old[:-1], old), p.stderr)
        self.assertEqual(summary(out)["code_versions"], [old[:-1] + "X", old])
        self.assertEqual(read(cap, "rb"), read(os.path.join(self.full, "cap_force.csv"), "rb"))


if __name__ == "__main__":
    unittest.main()
