"""Every Python module the repository's scripts and tests import, and every shared
library the built binaries link, comes from a Debian package in
scripts/deb_packages.txt or one those pull in (scripts/deb_deps.py)."""
import os
import unittest

import deb_deps

REPO = os.environ.get("RHIZODEM_SOURCE_DIR", deb_deps.REPO)
DEVEL_LIB = os.environ.get("RHIZODEM_DEVEL_LIB", os.path.join(REPO, ".ws", "devel", "lib"))
PACKAGES = os.path.join(REPO, "scripts", "deb_packages.txt")


class DebianDependencies(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.problems = deb_deps.check(PACKAGES, DEVEL_LIB)

    def _check_kind(self, kind):
        bad = [msg for k, _, msg in self.problems if k == kind]
        self.assertEqual(bad, [], "\n" + "\n".join(bad))

    def test_python_modules_come_from_listed_packages(self):
        self.assertIn("rosbag", deb_deps.imported_modules(REPO))  # the scan sees the scripts
        self._check_kind("python")

    def test_shared_libraries_come_from_listed_packages(self):
        self.assertTrue(os.path.isdir(DEVEL_LIB), "no built binaries in " + DEVEL_LIB)
        self.assertTrue(deb_deps.linked_libraries(DEVEL_LIB), "ldd found no libraries")
        self._check_kind("library")

    def test_a_package_missing_from_the_list_is_named(self):
        # The check itself: with rosbag's package dropped from a list of just
        # python3-rosbag, its module is reported with the package's name.
        import tempfile
        with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
            f.write("python3-numpy  # numpy only\n")
        try:
            msgs = [m for k, name, m in deb_deps.check(f.name, None) if name == "rosbag"]
        finally:
            os.unlink(f.name)
        self.assertEqual(len(msgs), 1, msgs)
        self.assertIn("python3-rosbag", msgs[0])

    def test_every_listed_package_is_installed(self):
        import subprocess
        missing = []
        for pkg in deb_deps.read_package_list(PACKAGES):
            r = subprocess.run(["dpkg-query", "-W", "-f=${Status}", pkg], capture_output=True, text=True)
            if r.stdout.strip() != "install ok installed":
                missing.append(pkg)
        self.assertEqual(missing, [], "listed in %s but not installed: %s" % (PACKAGES, missing))


if __name__ == "__main__":
    unittest.main()
