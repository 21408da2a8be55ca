"""scripts/rhizodem run: an argument that launch/experiment.launch does not declare, or one
that is not NAME:=VALUE, is refused before any set-up or launch (roslaunch itself would
ignore it and run the default experiment), naming the argument and the allowed ones."""
import os
import re
import subprocess
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.environ.get("RHIZODEM_SOURCE_DIR", os.path.normpath(os.path.join(HERE, "..", "..")))
FRONT = os.path.join(REPO, "scripts", "rhizodem")
LAUNCH = os.path.join(REPO, "launch", "experiment.launch")


def run(*args):
    return subprocess.run([FRONT, "run"] + list(args), capture_output=True, text=True, timeout=60,
                          env=dict(os.environ, PATH="/usr/bin:/bin"))


def declared_args():
    """The launch file's arguments that a caller may set (those with a default)."""
    with open(LAUNCH) as f:
        return re.findall(r'<arg name="([^"]+)" default=', f.read())


class RunArguments(unittest.TestCase):
    def test_an_undeclared_argument_is_refused_naming_the_allowed_ones(self):
        p = run("kb:=0.5", "stiffness:=1")
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        self.assertIn("unknown argument 'stiffness' in 'stiffness:=1'", p.stderr)
        allowed = p.stderr.split("allowed (launch/experiment.launch): ")[1].split()
        self.assertEqual(allowed, declared_args())
        self.assertIn("kb", allowed)
        self.assertNotIn("manager", allowed)  # fixed inside the launch file (value=)
        self.assertNotIn("roslaunch", p.stdout + p.stderr)

    def test_an_argument_without_the_launch_syntax_is_refused(self):
        p = run("kb=0.5")
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        self.assertIn("'kb=0.5' is not NAME:=VALUE", p.stderr)


if __name__ == "__main__":
    unittest.main()
