"""scripts/rhizodem run: an argument that launch/experiment.launch does not declare, or one
that is not NAME:=VALUE, is refused before any set-up or launch (roslaunch itself would
ignore it and run the default experiment), naming the argument and the allowed ones; so is a
bag in a directory that is not there or a bag that exists (without overwrite:=true), and a
sample or scene that is not there, relative paths taken from the directory the command was
given in."""
import os
import re
import subprocess
import tempfile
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

    def test_a_bag_that_cannot_be_written_is_refused_before_any_set_up(self):
        with tempfile.TemporaryDirectory() as tmp:
            missing = os.path.join(tmp, "no_such_dir", "r.bag")
            p = run("bag:=" + missing)
            self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
            self.assertIn("run: bag:=%s: '%s' is not a directory this user can write to"
                          % (missing, os.path.dirname(missing)), p.stderr)
            self.assertNotIn("roslaunch", p.stdout + p.stderr)
            # A relative path is taken from the directory the command was given in.
            with open(os.path.join(tmp, "done.bag"), "w") as f:
                f.write("an earlier run\n")
            p = subprocess.run([FRONT, "run", "bag:=done.bag"], capture_output=True, text=True,
                               timeout=60, cwd=tmp, env=dict(os.environ, PATH="/usr/bin:/bin"))
            self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
            self.assertIn("run: bag:=%s exists; pass overwrite:=true" % os.path.join(tmp, "done.bag"),
                          p.stderr)
            with open(os.path.join(tmp, "done.bag")) as f:
                self.assertEqual(f.read(), "an earlier run\n")
            # sample:= and scene:= too: relative to the caller, and there.
            p = subprocess.run([FRONT, "run", "sample:=mine.sample"], capture_output=True, text=True,
                               timeout=60, cwd=tmp, env=dict(os.environ, PATH="/usr/bin:/bin"))
            self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
            self.assertIn("run: sample:=%s: no such readable file" % os.path.join(tmp, "mine.sample"),
                          p.stderr)

    def test_a_screenshot_into_a_folder_that_cannot_be_made_is_refused_first(self):
        with tempfile.TemporaryDirectory() as tmp:
            bag, a_file = os.path.join(tmp, "r.bag"), os.path.join(tmp, "a_file")
            for path in (bag, a_file):
                with open(path, "w") as f:
                    f.write("x\n")
            out = os.path.join(a_file, "shot.png")
            p = subprocess.run([FRONT, "screenshot", bag, "-o", out], capture_output=True, text=True,
                               timeout=60, env=dict(os.environ, PATH="/usr/bin:/bin"))
            self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
            self.assertIn("screenshot: -o %s: cannot make or write its folder %s" % (out, a_file), p.stderr)
            self.assertNotIn("rviz", p.stdout)


if __name__ == "__main__":
    unittest.main()
