"""scripts/rhizodem export: a short real root run (the bundled sample, 1 mm deep,
grow --snapshots) and bags exported to ParaView series and read back with VTK's XML
reader: every particle with its radius, contact parts that add up to the cap force the
run reports, the root's bodies, .pvd collections listing every file with increasing
time; a bag of the same snapshots gives the same series, a bag of the old message
format still exports; missing or corrupt inputs give an error naming them. The
snapshots do not change the run (cap_force.csv bit for bit)."""
import csv
import glob
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import vtk_export
from vtk_readback import contact_force_on_i, read_pvd, read_vtp

REPO = os.environ.get("RHIZODEM_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("RHIZODEM_CLI") or os.path.join(REPO, ".ws/devel/lib/rhizodem/rhizodem_cli")
EXPORT = os.path.join(REPO, "scripts", "vtk_export.py")
EVERY = 2000  # steps between snapshots (a multiple of root.record_interval = 10)

HEADER = "uint32 seq\ntime stamp\nstring frame_id\n"
# ContactForces as recorded before kind, the parts and the branch lines were added.
OLD_CONTACTS = """std_msgs/Header header
int64 step
int32[] i
int32[] j
float64[] normal_force
float64[] tangential_force
float64[] point_x
float64[] point_y
"""


def msg_class(name, text):
    """A message class from its definition, as the recorder's bag holds it."""
    import genpy.dynamic
    full = text + "\n" + "=" * 80 + "\nMSG: std_msgs/Header\n" + HEADER
    return genpy.dynamic.generate_dynamic(name, full)[name]


def msg_file(name):
    with open(os.path.join(REPO, "msg", name + ".msg")) as f:
        return f.read()


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def by_step(rows):
    out = {}
    for r in rows:
        out.setdefault(int(r["step"]), []).append(r)
    return out


def export(*args):
    return subprocess.run([sys.executable, EXPORT] + list(args), capture_output=True, text=True,
                          timeout=300)


class ExportTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not os.access(CLI, os.X_OK):
            raise AssertionError("rhizodem_cli not built at %s (set RHIZODEM_CLI)" % CLI)
        cls.tmp = tempfile.mkdtemp(prefix="test_export-")
        cls.run_dir = os.path.join(cls.tmp, "run")
        base = [CLI, "grow", os.path.join(REPO, "config/grow_default.yaml"), "--sample",
                os.path.join(REPO, "config/samples/reference.sample"), "--set", "root.max_depth=0.001",
                "--quiet"]
        subprocess.run(base + ["-o", cls.run_dir, "--snapshots", str(EVERY)], check=True,
                       capture_output=True)
        cls.plain_dir = os.path.join(cls.tmp, "plain")
        subprocess.run(base + ["-o", cls.plain_dir], check=True, capture_output=True)
        cls.vtk_dir = os.path.join(cls.tmp, "vtk")
        cls.out = export(cls.run_dir, "-o", cls.vtk_dir)
        snap = os.path.join(cls.run_dir, "snapshots")
        cls.index = read_csv(os.path.join(snap, "index.csv"))
        cls.particles = by_step(read_csv(os.path.join(snap, "particles.csv")))
        cls.contacts = by_step(read_csv(os.path.join(snap, "contacts.csv")))
        cls.root = by_step(read_csv(os.path.join(snap, "root.csv")))
        cls.cap = {int(r["step"]): r for r in read_csv(os.path.join(cls.run_dir, "cap_force.csv"))}

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def frames(self, series, d=None):
        return read_pvd(os.path.join(d or self.vtk_dir, series + ".pvd"))

    # ------------------------------------------------------------ the run directory

    def test_snapshots_do_not_change_the_run(self):
        with open(os.path.join(self.run_dir, "cap_force.csv"), "rb") as a, \
                open(os.path.join(self.plain_dir, "cap_force.csv"), "rb") as b:
            self.assertEqual(a.read(), b.read())
        with open(os.path.join(self.run_dir, "summary.yaml")) as f:
            summary = f.read()
        self.assertIn("snapshots: %d" % EVERY, summary)
        self.assertIn("snapshot_count: %d" % len(self.index), summary)

    def test_every_snapshot_is_a_frame_of_each_series_listed_with_increasing_time(self):
        self.assertEqual(self.out.returncode, 0, self.out.stdout + self.out.stderr)
        self.assertGreaterEqual(len(self.index), 10)
        steps = [int(r["step"]) for r in self.index]
        self.assertEqual(steps[:3], [0, EVERY, 2 * EVERY])
        for series in ("particles", "contacts", "root"):
            frames = self.frames(series)
            self.assertEqual([os.path.basename(p) for _, p in frames],
                             ["%s_%06d.vtp" % (series, k) for k in range(len(self.index))])
            self.assertEqual(sorted(glob.glob(os.path.join(self.vtk_dir, series + "_*.vtp"))),
                             [p for _, p in frames], "the .pvd lists every file of the series")
            times = [t for t, _ in frames]
            self.assertTrue(all(a < b for a, b in zip(times, times[1:])), times)
            self.assertEqual(times, [float(r["time"]) for r in self.index])
            for (t, path), row in zip(frames, self.index):
                v = read_vtp(path)
                self.assertEqual(float(v["field"]["TimeValue"][0]), t)
                self.assertEqual(int(v["field"]["step"][0]), int(row["step"]))

    def test_particles_have_every_disk_with_its_radius(self):
        with open(os.path.join(self.run_dir, "summary.yaml")) as f:
            n = [int(l.split(":")[1]) for l in f if l.startswith("particles:")][0]
        for (_, path), row in zip(self.frames("particles"), self.index):
            v = read_vtp(path)
            rows = self.particles[int(row["step"])]
            self.assertEqual(len(v["points"]), n)
            self.assertEqual(int(row["particles"]), n)
            self.assertEqual(v["verts"], n, "one vertex per disk (glyphs, Point Gaussian)")
            np.testing.assert_array_equal(v["point"]["radius"], [float(r["radius"]) for r in rows])
            np.testing.assert_array_equal(v["point"]["diameter"], 2 * v["point"]["radius"])
            np.testing.assert_array_equal(v["points"][:, 0], [float(r["x"]) for r in rows])
            np.testing.assert_array_equal(v["points"][:, 1], [float(r["y"]) for r in rows])
            np.testing.assert_array_equal(v["points"][:, 2], 0.0)
            np.testing.assert_array_equal(v["point"]["velocity"][:, 0], [float(r["vx"]) for r in rows])
            np.testing.assert_array_equal(v["point"]["id"], np.arange(n))
        # The sample's radii: the first frame is the sample as planted.
        self.assertGreater(len(set(v["point"]["radius"])), 10, "polydisperse")

    def test_contact_parts_add_up_to_the_cap_force_the_run_reports(self):
        checked = damped = 0
        kinds = set()
        for (_, path), row in zip(self.frames("contacts"), self.index):
            step = int(row["step"])
            v = read_vtp(path)
            c = v["cell"]
            self.assertEqual(v["cells"], int(row["contacts"]))
            self.assertEqual(len(v["lines"]), int(row["contacts"]), "one line per contact")
            kinds.update(c["kind"].tolist())
            np.testing.assert_allclose(c["normal_total"],
                                       c["normal_elastic"] + c["normal_damping"] + c["cohesive"],
                                       rtol=1e-15, atol=0)
            force = contact_force_on_i(v)
            np.testing.assert_allclose(c["force"][:, :2], force, rtol=1e-12, atol=1e-15)
            # The cells are the run's contacts, part for part.
            rows = self.contacts.get(step, [])
            np.testing.assert_array_equal(c["normal_damping"], [float(r["fd"]) for r in rows])
            np.testing.assert_array_equal(c["tangential"], [float(r["ft"]) for r in rows])
            # The branch lines start on body i's side: a pair's line joins the two centres.
            pts = v["points"][v["lines"]]
            pair = c["kind"] == 0
            x = read_vtp(self.frames("particles")[self.index.index(row)][1])["points"]
            np.testing.assert_array_equal(pts[pair, 0, :], x[c["i"][pair]])
            np.testing.assert_array_equal(pts[pair, 1, :], x[c["j"][pair]])
            damped += int(np.count_nonzero(c["normal_damping"]))
            if step not in self.cap or row["exact"] != "1":
                continue
            meristem = int(row["root_bodies"]) - 1
            on_cap = (c["kind"] == 2) & (c["j"] == meristem)
            cap = self.cap[step]
            self.assertEqual(int(np.count_nonzero(on_cap)), int(cap["contacts"]))
            total = -force[on_cap].sum(axis=0)  # the soil's force on the meristem
            want = np.array([float(cap["fx"]), float(cap["fy"])])
            np.testing.assert_allclose(total, want, rtol=1e-9, atol=1e-12 * max(1.0, abs(want).max()))
            if int(cap["contacts"]) > 0:
                checked += 1
        self.assertGreaterEqual(checked, 2, "frames with the meristem in contact")
        self.assertGreater(damped, 0, "the dashpots are in the parts")
        self.assertTrue({0, 1, 2} <= kinds, kinds)

    def test_root_has_its_bodies_with_the_radius(self):
        for (_, path), row in zip(self.frames("root"), self.index):
            v = read_vtp(path)
            nb = int(row["root_bodies"])
            self.assertEqual(len(v["lines"]), nb)
            np.testing.assert_array_equal(v["cell"]["body"], np.arange(nb))
            np.testing.assert_array_equal(v["cell"]["radius"], 0.0005)
            np.testing.assert_array_equal(v["point"]["radius"], 0.0005)
            self.assertEqual(v["cell"]["meristem"].tolist(), [0] * (nb - 1) + [1])
            rows = self.root[int(row["step"])]
            np.testing.assert_array_equal(v["points"][1::2, 1], [float(r["by"]) for r in rows])
        self.assertGreater(nb, 2, "the root grew elements")

    def test_every_k_keeps_every_kth_frame(self):
        d = os.path.join(self.tmp, "every3")
        r = export(self.run_dir, "-o", d, "--every", "3", "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        frames = self.frames("particles", d)
        want = [float(row["time"]) for row in self.index][::3]
        self.assertEqual([t for t, _ in frames], want)
        self.assertEqual(len(glob.glob(os.path.join(d, "contacts_*.vtp"))), len(want))
        # A second export into the same folder leaves no file of the first behind.
        r = export(self.run_dir, "-o", d, "--every", "100", "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(len(glob.glob(os.path.join(d, "particles_*.vtp"))), 1)
        self.assertEqual(len(self.frames("particles", d)), 1)

    # ------------------------------------------------------------ bags

    def write_bag(self, path, old=False):
        """The run's snapshots as the recorder writes them: particles, contacts, root_state."""
        import genpy
        import rosbag
        P = msg_class("rhizodem/ParticleStates", msg_file("ParticleStates"))
        C = msg_class("rhizodem/ContactForces", OLD_CONTACTS if old else msg_file("ContactForces"))
        R = msg_class("rhizodem/RootState", msg_file("RootState"))
        kinds = {k: n for n, k in enumerate(vtk_export.KINDS)}
        f = lambda rows, key: [float(r[key]) for r in rows]
        with rosbag.Bag(path, "w") as bag:
            for row in self.index:
                step = int(row["step"])
                stamp = genpy.Time.from_sec(max(float(row["time"]), 1e-9))
                p = P()
                p.header.stamp, p.step = stamp, step
                rows = self.particles[step]
                p.x, p.y, p.theta = f(rows, "x"), f(rows, "y"), f(rows, "theta")
                p.vx, p.vy, p.omega, p.radius = f(rows, "vx"), f(rows, "vy"), f(rows, "omega"), f(rows, "radius")
                bag.write("/particles", p, stamp)
                c = C()
                c.header.stamp, c.step = stamp, step
                rows = self.contacts.get(step, [])
                if old:
                    rows = [r for r in rows if r["kind"] == "pair"]
                c.i, c.j = [int(r["i"]) for r in rows], [int(r["j"]) for r in rows]
                c.normal_force, c.tangential_force = f(rows, "fn"), f(rows, "ft")
                c.point_x, c.point_y = f(rows, "cx"), f(rows, "cy")
                if not old:
                    c.exact = row["exact"] == "1"
                    c.kind = bytes(kinds[r["kind"]] for r in rows)
                    c.damping_force, c.cohesive_force = f(rows, "fd"), f(rows, "fc")
                    c.sliding = [r["sliding"] == "1" for r in rows]
                    c.normal_x, c.normal_y = f(rows, "nx"), f(rows, "ny")
                    c.branch_ax, c.branch_ay = f(rows, "ax"), f(rows, "ay")
                    c.branch_bx, c.branch_by = f(rows, "bx"), f(rows, "by")
                bag.write("/contacts", c, stamp)
                r = R()
                r.header.stamp, r.step = stamp, step
                rows = self.root[step]
                r.elements, r.radius = len(rows) - 1, float(rows[0]["radius"])
                r.joint_x = f(rows[1:], "ax") + [float(rows[-1]["bx"])]
                r.joint_y = f(rows[1:], "ay") + [float(rows[-1]["by"])]
                bag.write("/root_state", r, stamp)
        return path

    def test_a_bag_gives_the_run_directorys_series(self):
        bag = self.write_bag(os.path.join(self.tmp, "run.bag"))
        d = os.path.join(self.tmp, "from_bag")
        r = export(bag, "-o", d)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("%d particles" % len(self.index), r.stdout)
        for series in ("particles", "contacts", "root"):
            a, b = self.frames(series, d), self.frames(series)
            self.assertEqual(len(a), len(b))
            np.testing.assert_allclose([t for t, _ in a], [t for t, _ in b], rtol=0, atol=1e-9)
            for (_, pa), (_, pb) in zip(a, b):
                va, vb = read_vtp(pa), read_vtp(pb)
                self.assertEqual(va["field"]["step"][0], vb["field"]["step"][0])
                if series == "root":  # the bag has joint points: the body ends meet there
                    self.assertEqual(len(va["lines"]), len(vb["lines"]))
                    np.testing.assert_allclose(va["points"], vb["points"], atol=1e-6)
                    continue
                np.testing.assert_array_equal(va["points"], vb["points"])
                for key in vb["cell"]:
                    np.testing.assert_array_equal(va["cell"][key], vb["cell"][key], key)
                for key in vb["point"]:
                    np.testing.assert_array_equal(va["point"][key], vb["point"][key], key)
                if series == "contacts":
                    self.assertEqual(va["field"]["exact"][0], vb["field"]["exact"][0])

    def test_a_bag_of_the_old_contact_format_still_exports_its_pairs(self):
        bag = self.write_bag(os.path.join(self.tmp, "old.bag"), old=True)
        d = os.path.join(self.tmp, "from_old_bag")
        r = export(bag, "-o", d, "--quiet")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        frames = self.frames("contacts", d)
        self.assertEqual(len(frames), len(self.index))
        v = read_vtp(frames[-1][1])
        self.assertEqual(set(v["cell"]["kind"].tolist()), {0})
        self.assertEqual(v["field"]["exact"][0], 0)
        np.testing.assert_array_equal(v["cell"]["normal_damping"], 0.0)
        x = read_vtp(self.frames("particles", d)[-1][1])["points"]
        np.testing.assert_array_equal(v["points"][v["lines"][:, 0]], x[v["cell"]["i"]])
        np.testing.assert_array_equal(v["points"][v["lines"][:, 1]], x[v["cell"]["j"]])

    # ------------------------------------------------------------ bad inputs

    def assertFailsNaming(self, src, what, *args):
        r = export(src, "-o", os.path.join(self.tmp, "bad_out"), *args)
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn(src, r.stderr)
        self.assertIn(what, r.stderr)
        self.assertNotIn("Traceback", r.stderr)
        return r.stderr

    def test_missing_and_corrupt_inputs_are_named(self):
        self.assertFailsNaming(os.path.join(self.tmp, "nothing.bag"), "no such bag or run directory")
        junk = os.path.join(self.tmp, "junk.bag")
        with open(junk, "wb") as f:
            f.write(b"#ROSBAG V2.0\n" + bytes(range(256)) * 40)
        self.assertFailsNaming(junk, "cannot read bag")
        cut = os.path.join(self.tmp, "cut.bag")
        with open(self.write_bag(os.path.join(self.tmp, "whole.bag")), "rb") as f:
            data = f.read()
        with open(cut, "wb") as f:
            f.write(data[: len(data) // 2])
        self.assertFailsNaming(cut, "bag")
        self.assertFailsNaming(self.plain_dir, "without snapshots")
        broken = os.path.join(self.tmp, "broken_run")
        shutil.copytree(self.run_dir, broken)
        path = os.path.join(broken, "snapshots", "contacts.csv")
        with open(path) as f:
            lines = f.readlines()
        fields = lines[5].split(",")
        fields[4] = "1.5e-3x"  # fn
        lines[5] = ",".join(fields)
        with open(path, "w") as f:
            f.writelines(lines)
        err = self.assertFailsNaming(broken, "contacts.csv")
        self.assertIn("not a number", err)
        r = export(self.run_dir, "-o", os.path.join(self.tmp, "x"), "--every", "0")
        self.assertEqual(r.returncode, 2, r.stderr)
        # An output folder that cannot be made: said, not a traceback.
        a_file = os.path.join(self.tmp, "a_file")
        with open(a_file, "w") as f:
            f.write("x\n")
        r = export(self.run_dir, "-o", os.path.join(a_file, "out"))
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("export: error: -o %s: cannot make the output folder (Not a directory); "
                      "nothing was written" % os.path.join(a_file, "out"), r.stderr)
        self.assertNotIn("Traceback", r.stderr)


if __name__ == "__main__":
    unittest.main()
