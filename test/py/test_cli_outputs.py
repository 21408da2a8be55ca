"""Outputs the CLI cannot write are refused before the work that would fill them: `prepare -o`
(checked before the sedimentation, also for a removal scene), `removal --sample` and
`--checkpoint`, `grow -o` (a directory it cannot create): exit 2, naming the option, the path
and the reason, instead of an error after the run or an abort; and a writable output still
works, leaving no probe file behind."""
import os
import shutil
import subprocess
import tempfile
import unittest

REPO = os.environ.get("RHIZODEM_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("RHIZODEM_CLI") or os.path.join(REPO, ".ws/devel/lib/rhizodem/rhizodem_cli")
REMOVAL = "scene: removal\nparticles: {count: 200, columns: 10}\nremoval: {removals: 2}\n"


class CliOutputsTest(unittest.TestCase):
    def setUp(self):
        self.assertTrue(os.access(CLI, os.X_OK), "rhizodem_cli not built at %s" % CLI)
        self.tmp = tempfile.mkdtemp(prefix="test_cli_outputs-")
        self.file = os.path.join(self.tmp, "a_file")  # a file where a directory is expected
        with open(self.file, "w") as f:
            f.write("x\n")
        self.removal = os.path.join(self.tmp, "removal.yaml")
        with open(self.removal, "w") as f:
            f.write(REMOVAL)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def cli(self, *args):
        return subprocess.run([CLI] + list(args), capture_output=True, text=True, timeout=120)

    def assertRefused(self, p, option, path):
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("rhizodem: error: option %s '%s': cannot write there (Not a directory); "
                      "nothing was run" % (option, path), p.stderr)

    def test_prepare_refuses_before_sedimenting(self):
        out = os.path.join(self.file, "s.sample")
        for scene in (os.path.join(REPO, "config/reference_sample.yaml"), self.removal):
            p = self.cli("prepare", scene, "-o", out, "--quiet")
            self.assertRefused(p, "-o", out)
            self.assertNotIn("[prepare]", p.stderr)  # printed when the sedimentation starts

    def test_removal_refuses_its_sample_and_checkpoint(self):
        csv = os.path.join(self.tmp, "phi.csv")
        bad = os.path.join(self.file, "x")
        p = self.cli("removal", self.removal, "-o", csv, "--sample", bad, "--quiet")
        self.assertRefused(p, "--sample", bad)
        p = self.cli("removal", self.removal, "-o", csv, "--checkpoint", bad, "--quiet")
        self.assertRefused(p, "--checkpoint", bad)
        self.assertFalse(os.path.exists(csv))

    def test_grow_refuses_a_directory_it_cannot_make(self):
        out = os.path.join(self.file, "run")
        p = self.cli("grow", os.path.join(REPO, "config/grow_default.yaml"), "--sample",
                     os.path.join(REPO, "config/samples/reference.sample"), "-o", out, "--quiet",
                     "--set", "root.max_depth=0.001")
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("rhizodem: error: grow: -o '%s': cannot create the directory (Not a directory)"
                      % out, p.stderr)
        self.assertNotIn("terminate called", p.stderr)

    def test_a_writable_output_leaves_no_probe(self):
        out = os.path.join(self.tmp, "s.sample")
        p = self.cli("prepare", os.path.join(REPO, "config/small_sample.yaml"), "-o", out, "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(sorted(os.listdir(self.tmp)),
                         ["a_file", "removal.yaml", "s.sample", "s.sample.summary.yaml"])


if __name__ == "__main__":
    unittest.main()
