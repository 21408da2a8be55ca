#!/usr/bin/python3
"""rostest checks of the node graph (test/graph_run.test).

The graph of graph_run.test grows a short root into the bundled sample and
records BAG. These checks, in order: the bag is written and readable by
`rosbag info` and the Python API and holds what run_end announced; its
cap-force series equals the ROS-free batch run's, number for number; bad
parameters end a node non-zero with a message naming them; SIGINT leaves a
valid closed bag; a SIGKILLed recorder's .active bag is recovered by
`rosbag reindex`; `rhizodem export` turns the bag into ParaView series that
VTK's reader loads, with contact parts that add up to the bag's cap force.
"""
import csv
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rosbag
import rospy
import rostest

PKG = "rhizodem"


def exe(name):
    """The built executable `name` of the package (devel space, not a copy elsewhere)."""
    dirs = subprocess.check_output(["catkin_find", "--without-underlays", "--libexec", PKG],
                                   text=True).split()
    paths = [os.path.join(d, name) for d in dirs if os.access(os.path.join(d, name), os.X_OK)]
    if not paths:
        raise AssertionError("no executable %s in %s" % (name, dirs))
    return paths[0]


def wait_for(predicate, timeout, what):
    t0 = time.time()
    while not predicate():
        if time.time() - t0 > timeout:
            raise AssertionError("timed out after %.0f s waiting for %s" % (timeout, what))
        time.sleep(0.2)


def cap_series_from_bag(path, topic):
    with rosbag.Bag(path) as bag:
        return [(m.step, m.axial, m.force_x, m.force_y, m.contacts, m.tip_x, m.tip_y, m.depth,
                 m.elements) for _, m, _ in bag.read_messages(topics=[topic])]


def cap_series_from_csv(path):
    with open(path) as f:
        return [(int(r["step"]), float(r["axial"]), float(r["fx"]), float(r["fy"]),
                 int(r["contacts"]), float(r["tip_x"]), float(r["tip_y"]), float(r["depth"]),
                 int(r["elements"])) for r in csv.DictReader(f)]


def topic_counts(path):
    with rosbag.Bag(path) as bag:
        info = bag.get_type_and_topic_info().topics
        return {t: info[t].message_count for t in info}


class GraphChecks(unittest.TestCase):
    batch = None

    @classmethod
    def setUpClass(cls):
        rospy.init_node("graph_checks")
        cls.bag = rospy.get_param("~bag")
        cls.sample = rospy.get_param("~sample")
        cls.scene = rospy.get_param("~scene")
        cls.max_depth = rospy.get_param("~max_depth")
        cls.cli = exe("rhizodem_cli")
        cls.tmp = tempfile.mkdtemp(prefix="rhizodem_graph_checks_")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)
        if os.path.exists(cls.bag):
            os.remove(cls.bag)

    def run_batch(self):
        if GraphChecks.batch is None:
            out = os.path.join(self.tmp, "batch")
            subprocess.run([self.cli, "grow", self.scene, "--sample", self.sample, "-o", out,
                            "--set", "root.max_depth=%r" % self.max_depth, "--quiet"],
                           check=True, stdout=subprocess.DEVNULL)
            GraphChecks.batch = cap_series_from_csv(os.path.join(out, "cap_force.csv"))
        return GraphChecks.batch

    def test_1_bag_is_written_and_rosbag_info_reads_it(self):
        wait_for(lambda: os.path.exists(self.bag), 600, "the bag " + self.bag)
        self.assertFalse(os.path.exists(self.bag + ".active"), "the .active bag was renamed")
        info = subprocess.run(["rosbag", "info", self.bag], capture_output=True, text=True)
        self.assertEqual(info.returncode, 0, info.stderr)
        for topic in ("/cap_force", "/root_state", "/particles", "/contacts", "/run_end",
                      "/run_params", "/run_scene", "/growth_request", "/growth_command"):
            self.assertIn(topic, info.stdout)

    def test_2_bag_holds_what_run_end_announced(self):
        counts = topic_counts(self.bag)
        with rosbag.Bag(self.bag) as bag:
            ends = [m for _, m, _ in bag.read_messages(topics=["/run_end"])]
            params = [m.data for _, m, _ in bag.read_messages(topics=["/run_params"])]
            requests = [m for _, m, _ in bag.read_messages(topics=["/growth_request"])]
            commands = [m for _, m, _ in bag.read_messages(topics=["/growth_command"])]
            last_cap = list(bag.read_messages(topics=["/cap_force"]))[-1].message
        self.assertEqual(len(ends), 1)
        end = ends[0]
        self.assertEqual(end.status, "done", end.reason)
        self.assertEqual(end.reason, "depth")
        self.assertEqual(counts["/cap_force"], end.cap_force_count)
        self.assertEqual(counts["/root_state"], end.root_state_count)
        self.assertEqual(counts["/particles"], end.particles_count)
        self.assertEqual(counts["/contacts"], end.contacts_count)
        self.assertEqual(counts["/diagnostics"], end.diagnostics_count)
        self.assertIn("mean_force_mg:", end.summary)
        self.assertIn("code_version: ", params[0])
        self.assertIn("/soil_sim/scene", params[0])
        self.assertEqual(len(requests), len(commands))
        self.assertEqual(len(requests), last_cap.elements, "one start + one per matured element")
        depth = float(end.summary.split("\ndepth: ")[1].split()[0])
        self.assertGreaterEqual(depth, self.max_depth)
        self.assertGreaterEqual(last_cap.depth, self.max_depth - 1e-4)

    def test_3_cap_force_series_equals_the_batch_run(self):
        graph = cap_series_from_bag(self.bag, "/cap_force")
        batch = self.run_batch()
        self.assertGreater(len(batch), 1000)
        self.assertEqual(len(graph), len(batch))
        for k, (g, b) in enumerate(zip(graph, batch)):
            if g != b:
                self.fail("record %d differs: graph %r, batch %r" % (k, g, b))

    calls = 0

    def node(self, name, args, timeout=60):
        # A fresh node name each time: private parameters stay on the master.
        GraphChecks.calls += 1
        return subprocess.run([exe(name), "__name:=bad%d_%s" % (self.calls, name)] + args,
                              capture_output=True, text=True, timeout=timeout)

    def test_4_bad_parameters_end_the_node_nonzero_naming_them(self):
        ok = ["_sample:=" + self.sample, "_scene:=" + self.scene]
        r = self.node("soil_sim", ok + ["_kb:=-1"])
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("root.kb", r.stderr)
        self.assertIn("-1", r.stderr)
        r = self.node("soil_sim", ok + ["_kb:=abc"])
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("kb = 'abc': expected a number in (0, 1e6] N m/rad", r.stderr)
        r = self.node("soil_sim", ok + ["_max_depth:=-1e-9"])
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("(with the launch overrides: root.max_depth = -1e-09)", r.stderr)
        r = self.node("soil_sim", ok + ["_particles_interval:=15"])
        self.assertEqual(r.returncode, 1)
        self.assertIn("particles_interval = 15", r.stderr)
        r = self.node("soil_sim", ok + ["_kbb:=1"])
        self.assertEqual(r.returncode, 1)
        self.assertIn("unknown parameter /bad%d_soil_sim/kbb" % self.calls, r.stderr)
        r = self.node("soil_sim", ["_sample:=/nonexistent.sample", "_scene:=" + self.scene])
        self.assertEqual(r.returncode, 1)
        self.assertIn("/nonexistent.sample", r.stderr)
        r = self.node("root_growth", ["_scene:=" + self.scene, "_seed_x:=2"])
        self.assertEqual(r.returncode, 1)
        self.assertIn("root.seed_x", r.stderr)
        wait_for(lambda: os.path.exists(self.bag), 600, "the bag " + self.bag)
        before = os.stat(self.bag)
        r = self.node("recorder", ["_bag:=" + self.bag])
        self.assertEqual(r.returncode, 1)
        self.assertIn("exists", r.stderr)
        after = os.stat(self.bag)
        self.assertEqual((before.st_size, before.st_mtime), (after.st_size, after.st_mtime))

    def interrupted_run(self, ns, sig):
        """Graph in namespace ns (three processes) and a recorder sent `sig` mid-run."""
        bag = os.path.join(self.tmp, ns + ".bag")
        env = dict(os.environ, ROS_NAMESPACE="/" + ns)
        rec = subprocess.Popen([exe("recorder"), "_bag:=" + bag], env=env,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        graph = subprocess.Popen(
            ["roslaunch", PKG, "experiment.launch", "record:=false", "wait_for_recorder:=true",
             "nodelets:=false",
             "required:=false", "particles_interval:=2000", "contacts_interval:=2000",
             "sample:=" + self.sample, "scene:=" + self.scene],
            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            wait_for(lambda: os.path.exists(bag + ".active") and
                     os.path.getsize(bag + ".active") > 3e6, 300, "3 MB in " + bag + ".active")
            rec.send_signal(sig)
            rec.wait(60)
        finally:
            graph.send_signal(signal.SIGINT)
            try:
                graph.wait(60)
            except subprocess.TimeoutExpired:
                graph.kill()
        return bag, rec.returncode

    def test_5_sigint_leaves_a_valid_closed_bag(self):
        bag, rc = self.interrupted_run("sigint", signal.SIGINT)
        self.assertEqual(rc, 0)
        self.assertTrue(os.path.exists(bag))
        self.assertFalse(os.path.exists(bag + ".active"))
        series = cap_series_from_bag(bag, "/sigint/cap_force")
        self.assertGreater(len(series), 100)
        batch = self.run_batch()
        self.assertEqual(series, batch[:len(series)],
                         "three processes give the batch run's series too")

    def test_6_sigkilled_recorder_bag_is_recovered_by_reindex(self):
        bag, rc = self.interrupted_run("sigkill", signal.SIGKILL)
        self.assertEqual(rc, -signal.SIGKILL)
        active = bag + ".active"
        self.assertFalse(os.path.exists(bag))
        self.assertTrue(os.path.exists(active))
        r = subprocess.run(["rosbag", "reindex", active], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        series = cap_series_from_bag(active, "/sigkill/cap_force")
        self.assertGreater(len(series), 100)
        self.assertEqual(series, self.run_batch()[:len(series)])

    def test_7_export_of_the_bag_loads_in_vtk_and_adds_up_to_the_cap_force(self):
        wait_for(lambda: os.path.exists(self.bag), 600, "the bag " + self.bag)
        pkg = subprocess.check_output(["rospack", "find", PKG], text=True).strip()
        sys.path.insert(0, os.path.join(pkg, "test", "py"))
        from vtk_readback import contact_force_on_i, read_pvd, read_vtp
        out = os.path.join(self.tmp, "vtk")
        r = subprocess.run([sys.executable, os.path.join(pkg, "scripts", "vtk_export.py"), self.bag,
                            "-o", out], capture_output=True, text=True, timeout=600)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with rosbag.Bag(self.bag) as bag:
            parts = {m.step: len(m.x) for _, m, _ in bag.read_messages(topics=["/particles"])}
            caps = {m.step: m for _, m, _ in bag.read_messages(topics=["/cap_force"])}
            roots = [m.step for _, m, _ in bag.read_messages(topics=["/root_state"])]
        frames = read_pvd(os.path.join(out, "particles.pvd"))
        self.assertEqual(len(frames), len(parts))
        for (t, path), (step, n) in zip(frames, sorted(parts.items())):
            v = read_vtp(path)
            self.assertEqual((int(v["field"]["step"][0]), len(v["points"])), (step, n))
        self.assertEqual(len(read_pvd(os.path.join(out, "root.pvd"))), len(set(roots)))
        checked = 0
        contacts = read_pvd(os.path.join(out, "contacts.pvd"))
        times = [t for t, _ in contacts]
        self.assertTrue(all(a < b for a, b in zip(times, times[1:])))
        for _, path in contacts:
            v = read_vtp(path)
            step = int(v["field"]["step"][0])
            if not v["field"]["exact"][0] or step not in caps or not caps[step].contacts:
                continue
            bodies = caps[step].elements + 1  # the seed and the elements
            on_cap = (v["cell"]["kind"] == 2) & (v["cell"]["j"] == bodies - 1)
            self.assertEqual(int(on_cap.sum()), caps[step].contacts)
            f = -contact_force_on_i(v)[on_cap].sum(axis=0)
            want = (caps[step].force_x, caps[step].force_y)
            scale = max(abs(want[0]), abs(want[1]))
            self.assertAlmostEqual(f[0], want[0], delta=1e-9 * scale)
            self.assertAlmostEqual(f[1], want[1], delta=1e-9 * scale)
            checked += 1
        self.assertGreater(checked, 0, "no exported contacts frame with the meristem in contact")


if __name__ == "__main__":
    rostest.rosrun(PKG, "graph_checks", GraphChecks, sys.argv)
