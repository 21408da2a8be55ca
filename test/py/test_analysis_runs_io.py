#!/usr/bin/python3
"""Reading sweep runs (scripts/study/runs_io.py): status files, cap_force.csv, run.bag."""
import os
import shutil
import sys
import tempfile
import unittest

import numpy as np
import yaml

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))

from study import runs_io, stats  # noqa: E402

HEADER = "step,time,time_tg,force_mg,axial,fx,fy,contacts,tip_x,tip_y,depth,elements"
MG, MEAN_D = 0.19, 3.1e-3


def write_run(root, run_id, force_mg, depth, status="done", meta=None, summary=True):
    """A run directory as the sweep runner and `rhizodem_cli grow` leave it."""
    d = os.path.join(root, "runs", run_id)
    os.makedirs(d)
    m = {"run_id": run_id, "kind": "grow", "sample": "ref", "sample_file": "/x/ref.sample",
         "scene": "/nonexistent/grow.yaml", "overrides": {"root.kb": 0.5, "root.seed_x": 0.3},
         "group": {"root.kb": 0.5}, "mean_d": MEAN_D}
    m.update(meta or {})
    with open(os.path.join(d, "run.yaml"), "w") as f:
        yaml.safe_dump(m, f)
    if status is not None:
        with open(os.path.join(d, "status"), "w") as f:
            f.write(status + "\n")
    with open(os.path.join(d, "cap_force.csv"), "w") as f:
        f.write(HEADER + "\n")
        for i, (fm, z) in enumerate(zip(force_mg, depth)):
            f.write("%d,%.17g,%.17g,%.17g,%.17g,0,%.17g,2,0.06,0.1,%.17g,3\n"
                    % (10 * i, 1e-5 * i, 1e-4 * i, fm, fm * MG, fm * MG, z))
    if summary:
        with open(os.path.join(d, "summary.yaml"), "w") as f:
            f.write("# grow run\nstop_reason: depth\ndepth: 0.0155  # m below the surface\n"
                    "depth_d: 5  # in <d>\nmean_force_mg: 1\nmg: %.17g  # <m>g, N\ncode_version: abc\n" % MG)
    return d


class StatusTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def test_status_lines(self):
        for line, want in (("done", ("done", "")), ("failed 3 unstable at step 12", ("failed", "3 unstable at step 12")),
                           ("weird", ("failed", "unexpected status line 'weird'"))):
            with open(os.path.join(self.tmp, "status"), "w") as f:
                f.write(line + "\n")
            self.assertEqual(runs_io.read_status(self.tmp), want)
        os.remove(os.path.join(self.tmp, "status"))
        self.assertEqual(runs_io.read_status(self.tmp)[0], "missing")


class CsvTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def load(self, run_id):
        runs, problems = runs_io.discover(self.tmp)
        run = [r for r in runs if r.run_id == run_id][0]
        return run, runs_io.load_series(run)

    def test_records_above_the_surface_are_left_out(self):
        f = np.array([500.0, 500.0, 0.0, 2.0, 4.0, 0.0, 6.0])
        z = np.array([-1e-3, 0.0, 1e-4, 2e-4, 3e-4, 4e-4, 5e-4])
        write_run(self.tmp, "a", f, z)
        run, s = self.load("a")
        np.testing.assert_array_equal(s.force_mg, [0.0, 2.0, 4.0, 0.0, 6.0])
        self.assertEqual(s.records, 7)
        self.assertAlmostEqual(s.mg, MG)
        st = stats.run_stats(s.force_mg)
        self.assertAlmostEqual(st["mean_mg"], 2.4)
        self.assertAlmostEqual(st["std_mg"], np.std([0, 2, 4, 0, 6], ddof=1))
        self.assertEqual(st["max_mg"], 6.0)
        self.assertAlmostEqual(st["zero_fraction"], 0.4)
        self.assertEqual(run.value("root.kb"), 0.5)
        self.assertEqual(run.group_key(), ("grow", "ref", (("root.kb", 0.5),)))

    def test_mean_d_from_the_summary_when_run_yaml_has_none(self):
        write_run(self.tmp, "b", [1.0, 2.0], [1e-4, 2e-4], meta={"mean_d": None})
        self.assertAlmostEqual(self.load("b")[1].mean_d, 0.0155 / 5)

    def test_mg_from_the_columns_without_a_summary(self):
        write_run(self.tmp, "c", [1.0, 2.0], [1e-4, 2e-4], summary=False)
        self.assertAlmostEqual(self.load("c")[1].mg, MG)

    def test_corrupt_files_name_the_file_and_the_problem(self):
        d = write_run(self.tmp, "bad", [1.0, 2.0, 3.0], [1e-4, 2e-4, 3e-4])
        path = os.path.join(d, "cap_force.csv")
        with open(path) as f:
            lines = f.read().splitlines()
        with open(path, "w") as f:
            f.write("\n".join(lines[:2] + ["12,garbage,,x"] + lines[2:]) + "\n")
        with self.assertRaises(runs_io.BadRun) as e:
            self.load("bad")
        self.assertIn(path, str(e.exception))
        self.assertIn("corrupt", str(e.exception))
        with open(path, "w") as f:
            f.write("a,b,c\n1,2,3\n")
        with self.assertRaisesRegex(runs_io.BadRun, "header"):
            self.load("bad")
        with open(path, "w") as f:
            f.write(HEADER + "\n")
        with self.assertRaisesRegex(runs_io.BadRun, "no records"):
            self.load("bad")
        write_run(self.tmp, "above", [1.0], [-1e-3])
        with self.assertRaisesRegex(runs_io.BadRun, "no record below the surface"):
            self.load("above")
        os.remove(os.path.join(self.tmp, "runs", "above", "cap_force.csv"))
        with self.assertRaisesRegex(runs_io.BadRun, "neither cap_force.csv nor run.bag"):
            self.load("above")

    def test_an_unreadable_run_yaml_is_a_problem_not_a_crash(self):
        d = write_run(self.tmp, "y", [1.0], [1e-4])
        with open(os.path.join(d, "run.yaml"), "w") as f:
            f.write("run_id: [unclosed\n")
        runs, problems = runs_io.discover(self.tmp)
        self.assertEqual(runs, [])
        self.assertEqual(problems[0][0], "y")
        self.assertIn("run.yaml", problems[0][2])

    def test_a_run_whose_sample_failed_is_named_with_the_status_diagnosis(self):
        d = os.path.join(self.tmp, "runs", "unprepared")
        os.makedirs(d)
        with open(os.path.join(d, "status"), "w") as f:
            f.write("failed 1 sample loose could not be prepared (exit -15, log L): killed\n")
        runs, problems = runs_io.discover(self.tmp)
        self.assertEqual(problems, [("unprepared", "failed",
                                     "1 sample loose could not be prepared (exit -15, log L): killed")])


def have_rosbag():
    try:
        import genpy.dynamic  # noqa: F401
        import rosbag  # noqa: F401
        return True
    except ImportError:
        return False


CAP_MSG = open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "msg",
                            "RootCapForce.msg")).read()
HEADER_MSG = "uint32 seq\ntime stamp\nstring frame_id\n"


@unittest.skipUnless(have_rosbag(), "needs python3-rosbag (Debian) and /usr/bin/python3")
class BagTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def write_bag(self, path, force_mg, depth, with_end=True):
        import genpy.dynamic
        import rosbag
        import rospy
        sep = "\n" + "=" * 80 + "\nMSG: std_msgs/Header\n"
        cap_cls = genpy.dynamic.generate_dynamic("rhizodem/RootCapForce", CAP_MSG + sep + HEADER_MSG)
        end_cls = genpy.dynamic.generate_dynamic("rhizodem/RunEnd", "string status\nstring summary\n")
        Cap, End = cap_cls["rhizodem/RootCapForce"], end_cls["rhizodem/RunEnd"]
        with rosbag.Bag(path, "w") as bag:
            for i, (fm, z) in enumerate(zip(force_mg, depth)):
                t = rospy.Time.from_sec(1 + 0.01 * i)
                m = Cap(step=10 * i, axial=fm * MG, force_y=fm * MG, contacts=1, depth=z, elements=2)
                m.header.stamp = t
                bag.write("/cap_force", m, t)
            if with_end:
                bag.write("/run_end", End(status="done", summary="depth: 0.0155  # m\ndepth_d: 5\n"
                                          "mg: %.17g  # <m>g, N\n" % MG), rospy.Time.from_sec(100))

    def test_bag_and_csv_give_the_same_series(self):
        f = np.array([500.0, 0.0, 2.0, 4.0, 3.5])
        z = np.array([-1e-3, 1e-4, 2e-4, 3e-4, 4e-4])
        write_run(self.tmp, "csv", f, z)
        d = write_run(self.tmp, "bag", f, z, meta={"mean_d": None})
        os.remove(os.path.join(d, "cap_force.csv"))
        self.write_bag(os.path.join(d, "run.bag"), f, z)
        runs, _ = runs_io.discover(self.tmp)
        by_id = {r.run_id: runs_io.load_series(r) for r in runs}
        a, b = by_id["csv"], by_id["bag"]
        self.assertTrue(b.source.endswith("run.bag"))
        np.testing.assert_allclose(b.force_mg, a.force_mg, rtol=1e-12)
        self.assertAlmostEqual(b.mg, MG)
        self.assertAlmostEqual(b.mean_d, 0.0155 / 5)

    def test_a_bag_without_run_end_or_a_damaged_bag_is_named(self):
        d = write_run(self.tmp, "bag", [1.0], [1e-4])
        os.remove(os.path.join(d, "cap_force.csv"))
        path = os.path.join(d, "run.bag")
        self.write_bag(path, [1.0, 2.0], [1e-4, 2e-4], with_end=False)
        run = runs_io.discover(self.tmp)[0][0]
        with self.assertRaisesRegex(runs_io.BadRun, "no run_end"):
            runs_io.load_series(run)
        with open(path, "wb") as f:
            f.write(b"#ROSBAG V2.0\n" + b"\x00garbage" * 20)
        with self.assertRaises(runs_io.BadRun) as e:
            runs_io.load_series(run)
        self.assertIn(path, str(e.exception))
        self.assertIn("cannot read the bag", str(e.exception))


if __name__ == "__main__":
    unittest.main()
