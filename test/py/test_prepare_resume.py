"""`rhizodem_cli prepare --resume` of a removal scene: a 200-disk, 4-removal preparation killed
(SIGKILL, as a node failure or a Slurm time limit would) after its second relaxation's
checkpoint goes on from FILE.ckpt and writes the sample and phi CSV of an uninterrupted
preparation, byte for byte, then removes the checkpoint. A checkpoint of another scene or a
corrupt one is refused (exit 2) naming the file and what differs, with nothing changed; --set
overrides reach the preparation and its checkpoint's identity. Without --resume the
checkpoint of a preparation that has not finished, and a finished sample, are refused (exit 2,
nothing changed) unless --overwrite says to replace them."""
import os
import shutil
import signal
import subprocess
import tempfile
import time
import unittest

REPO = os.environ.get("RHIZODEM_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("RHIZODEM_CLI") or os.path.join(REPO, ".ws/devel/lib/rhizodem/rhizodem_cli")
SCENE = """scene: removal
effects: [elastic, damping, friction, gravity]
particles: {count: 200, columns: 10}
removal: {removals: %d}
"""


def read(path, mode="r"):
    with open(path, mode) as f:
        return f.read()


def rows(csv):
    return [l for l in read(csv).splitlines() if l[:1].isdigit()] if os.path.exists(csv) else []


class PrepareResumeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not os.access(CLI, os.X_OK):
            raise AssertionError("rhizodem_cli not built at %s (set RHIZODEM_CLI)" % CLI)
        cls.tmp = tempfile.mkdtemp(prefix="test_prepare_resume-")
        cls.scene = cls.write_scene("removal.yaml", 4)
        cls.full = os.path.join(cls.tmp, "full.sample")
        p = subprocess.run([CLI, "prepare", cls.scene, "-o", cls.full, "--quiet"],
                           capture_output=True, text=True)
        if p.returncode != 0:
            raise AssertionError("the uninterrupted preparation failed: " + p.stderr)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    @classmethod
    def write_scene(cls, name, removals):
        path = os.path.join(cls.tmp, name)
        with open(path, "w") as f:
            f.write(SCENE % removals)
        return path

    def interrupted(self, name):
        """A preparation killed once its CSV has rows 0-2 (the checkpoint after relaxation 2)."""
        out = os.path.join(self.tmp, name)
        p = subprocess.Popen([CLI, "prepare", self.scene, "-o", out, "--quiet"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.monotonic() + 300
        while len(rows(out + ".phi.csv")) < 3 and p.poll() is None and time.monotonic() < deadline:
            time.sleep(0.01)
        p.send_signal(signal.SIGKILL)
        p.wait()
        self.assertTrue(os.path.exists(out + ".ckpt"), "no checkpoint after relaxation 2")
        self.assertFalse(os.path.exists(out), "killed after it finished: the test interrupted nothing")
        return out

    def resume(self, out, scene=None):
        return subprocess.run([CLI, "prepare", scene or self.scene, "-o", out, "--resume", "--quiet"],
                              capture_output=True, text=True)

    def test_killed_then_resumed_gives_the_uninterrupted_sample(self):
        out = self.interrupted("killed.sample")
        p = self.resume(out)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("resuming after relaxation", p.stderr)
        self.assertEqual(read(out, "rb"), read(self.full, "rb"), "sample files differ")
        self.assertEqual(rows(out + ".phi.csv"), rows(self.full + ".phi.csv"))
        self.assertEqual(len(rows(out + ".phi.csv")), 5, "each row once")
        self.assertFalse(os.path.exists(out + ".ckpt"), "the checkpoint of a finished preparation is removed")

    def test_without_resume_nothing_recorded_is_replaced(self):
        out = self.interrupted("forgot.sample")
        ckpt, csv = read(out + ".ckpt", "rb"), read(out + ".phi.csv", "rb")
        p = subprocess.run([CLI, "prepare", self.scene, "-o", out, "--quiet"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("prepare: '%s.ckpt' is the checkpoint of a preparation that has not finished: "
                      "--resume goes on from it" % out, p.stderr)
        self.assertEqual(read(out + ".ckpt", "rb"), ckpt, "the checkpoint was changed")
        self.assertEqual(read(out + ".phi.csv", "rb"), csv, "the rows recorded were changed")
        self.assertEqual(self.resume(out).returncode, 0)
        sample = read(out, "rb")
        for cmd in (["prepare", self.scene, "-o", out],
                    ["removal", self.scene, "-o", out + ".phi.csv", "--sample", out]):
            p = subprocess.run([CLI] + cmd + ["--quiet"], capture_output=True, text=True)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn("already there: --overwrite replaces", p.stderr)
            self.assertEqual(read(out, "rb"), sample, "the sample was changed")
        p = subprocess.run([CLI, "prepare", self.scene, "-o", out, "--quiet", "--overwrite"],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(read(out, "rb"), read(self.full, "rb"))

    def test_foreign_or_corrupt_checkpoints_are_refused_and_change_nothing(self):
        out = self.interrupted("refused.sample")
        ckpt, csv = read(out + ".ckpt", "rb"), read(out + ".phi.csv", "rb")
        p = self.resume(out, self.write_scene("other.yaml", 5))
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn(out + ".ckpt", p.stderr)
        self.assertIn("removal.removals", p.stderr)
        with open(out + ".ckpt", "r+b") as f:
            f.seek(200)
            f.write(b"\xff\xfe")
        broken = read(out + ".ckpt", "rb")
        p = self.resume(out)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("checksum mismatch", p.stderr)
        self.assertEqual(read(out + ".ckpt", "rb"), broken, "the checkpoint was changed")
        self.assertEqual(read(out + ".phi.csv", "rb"), csv, "the rows recorded were changed")
        self.assertNotEqual(broken, ckpt)

    def test_set_overrides_reach_the_removal_and_its_checkpoint(self):
        # --set with the scene's own seed changes nothing; another seed is another sample
        same = os.path.join(self.tmp, "seed1.sample")
        p = subprocess.run([CLI, "prepare", self.scene, "-o", same, "--set", "particles.seed=1",
                            "--quiet"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(read(same, "rb"), read(self.full, "rb"))
        other = os.path.join(self.tmp, "seed2.sample")
        p = subprocess.run([CLI, "prepare", self.scene, "-o", other, "--set", "particles.seed=2",
                            "--quiet"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertNotEqual(read(other, "rb"), read(self.full, "rb"))
        # the checkpoint of seed 1 is not resumed as seed 2's, and stays as it was
        out = self.interrupted("reseeded.sample")
        ckpt = read(out + ".ckpt", "rb")
        p = subprocess.run([CLI, "prepare", self.scene, "-o", out, "--resume", "--set",
                            "particles.seed=2", "--quiet"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("particles.seed", p.stderr)
        self.assertEqual(read(out + ".ckpt", "rb"), ckpt)
        p = subprocess.run([CLI, "prepare", self.scene, "-o", out, "--set", "particles.sed=2"],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 2)
        self.assertIn("override of unknown key 'particles.sed'", p.stderr)


if __name__ == "__main__":
    unittest.main()
