"""The root-run comparison of the bench runs each build with its own libraries first
(bench/root_vs_old.py own_libraries_first): with a sourced workspace of the current build in
LD_LIBRARY_PATH, the old build's rhizodem_cli loaded the current librhizodem_core.so and
crashed ("double free or corruption", seen on 2026-12-24). No build needed."""
import os
import shutil
import tempfile
import unittest

import bench_modules

root_vs_old = bench_modules.load("root_vs_old")


def touch(path):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    open(path, "w").close()


class OwnLibrariesFirst(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="rhizodem_root_env_")

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def test_a_workspace_build_puts_its_devel_lib_first(self):
        lib = os.path.join(self.tmp, "old", ".ws", "devel", "lib")
        cli = os.path.join(lib, "rhizodem", "rhizodem_cli")
        touch(cli)
        touch(os.path.join(lib, "librhizodem_core.so"))
        caller = {"LD_LIBRARY_PATH": "/work/main/.ws/devel/lib:/opt/ros/noetic/lib", "PATH": "/usr/bin"}
        env = root_vs_old.own_libraries_first(cli, caller)
        self.assertEqual(env["LD_LIBRARY_PATH"].split(":"),
                         [lib, "/work/main/.ws/devel/lib", "/opt/ros/noetic/lib"])
        self.assertEqual(env["PATH"], "/usr/bin")
        self.assertEqual(caller["LD_LIBRARY_PATH"], "/work/main/.ws/devel/lib:/opt/ros/noetic/lib",
                         "the caller's environment is not changed")

    def test_libraries_beside_the_cli_and_no_path_before(self):
        snap = os.path.join(self.tmp, "bin")
        cli = os.path.join(snap, "rhizodem_cli")
        touch(cli)
        touch(os.path.join(snap, "librhizodem_core.so"))
        self.assertEqual(root_vs_old.own_libraries_first(cli, {})["LD_LIBRARY_PATH"], snap)
        env = root_vs_old.own_libraries_first(cli, {"LD_LIBRARY_PATH": snap + "::/x"})
        self.assertEqual(env["LD_LIBRARY_PATH"], snap + ":/x", "its folder once, empty entries gone")


if __name__ == "__main__":
    unittest.main()
