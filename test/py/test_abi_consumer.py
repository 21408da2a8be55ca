"""The core used from another program (issue #11): test/abi_consumer/ is built as its own
CMake project with the distribution's default flags (dpkg-buildflags: no -march=native, none
of rhizodem's definitions), finding the package through catkin's config, and grows a short
root through the bundled sample. It must run clean (no allocator mismatch: the core's Eigen
objects change hands both ways) and give the same cap-force series, to the last bit, and the
same final particles as `rhizodem_cli grow` on the same scene: the core computes the same
thing whoever calls it and whatever that program's flags."""
import os
import shutil
import subprocess
import tempfile
import unittest

REPO = os.environ.get("RHIZODEM_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("RHIZODEM_CLI") or os.path.join(REPO, ".ws/devel/lib/rhizodem/rhizodem_cli")
DEVEL = os.path.dirname(os.environ.get("RHIZODEM_DEVEL_LIB") or os.path.join(REPO, ".ws/devel/lib"))
SCENE = os.path.join(REPO, "config/grow_default.yaml")
SAMPLE = os.path.join(REPO, "config/samples/reference.sample")
# 0.3 mm: about 42000 steps, the last 18000 with the cap pressing on a disk.
SETTINGS = {"root.max_depth": "0.0003"}
# Debian 12's dpkg-buildflags, should the tool be missing.
DEBIAN_DEFAULTS = {"CPPFLAGS": "-Wdate-time -D_FORTIFY_SOURCE=2",
                   "CXXFLAGS": "-g -O2 -fstack-protector-strong -Wformat -Werror=format-security",
                   "LDFLAGS": "-Wl,-z,relro"}


def buildflags(name):
    if shutil.which("dpkg-buildflags"):
        return subprocess.run(["dpkg-buildflags", "--get", name], capture_output=True, text=True,
                              check=True).stdout.strip()
    return DEBIAN_DEFAULTS[name]


def tail(p):
    return ("\n--- stdout ---\n" + p.stdout[-3000:] + "\n--- stderr ---\n" + p.stderr[-3000:])


def bits(x):
    return float(x).hex()


class CoreFromAnotherProgram(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not os.access(CLI, os.X_OK):
            raise AssertionError("rhizodem_cli not built at %s (set RHIZODEM_CLI)" % CLI)
        cls.tmp = tempfile.mkdtemp(prefix="test_abi_consumer-")
        build = os.path.join(cls.tmp, "build")
        cls.cxxflags = buildflags("CPPFLAGS") + " " + buildflags("CXXFLAGS")
        env = dict(os.environ, PATH="/usr/bin:/bin:" + os.environ.get("PATH", ""))
        for k in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL"):  # not the calling make's (run_tests)
            env.pop(k, None)
        configure = subprocess.run(
            ["cmake", "-S", os.path.join(REPO, "test/abi_consumer"), "-B", build,
             "-DCMAKE_PREFIX_PATH=" + DEVEL, "-DCMAKE_BUILD_TYPE=None",
             "-DCMAKE_CXX_FLAGS=" + cls.cxxflags,
             "-DCMAKE_EXE_LINKER_FLAGS=" + buildflags("LDFLAGS")],
            capture_output=True, text=True, env=env, timeout=300)
        if configure.returncode != 0:
            raise AssertionError("configuring test/abi_consumer failed" + tail(configure))
        make = subprocess.run(["cmake", "--build", build], capture_output=True, text=True, env=env,
                              timeout=600)
        if make.returncode != 0:
            raise AssertionError("building test/abi_consumer failed" + tail(make))
        # What the compiler got: CMake's record of the target's flags and definitions.
        with open(os.path.join(build, "CMakeFiles", "abi_consumer.dir", "flags.make")) as f:
            cls.flags = dict(l.split(" = ", 1) for l in f.read().splitlines() if " = " in l)
        consumer = os.path.join(build, "abi_consumer")

        # The two runs side by side.
        cls.cli_out = os.path.join(cls.tmp, "cli")
        cls.consumer_out = os.path.join(cls.tmp, "consumer.txt")
        sets = ",".join("%s=%s" % kv for kv in SETTINGS.items())
        procs = {
            "cli": subprocess.Popen([CLI, "grow", SCENE, "--sample", SAMPLE, "-o", cls.cli_out,
                                     "--set", sets, "--quiet"],
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True),
            "consumer": subprocess.Popen([consumer, SCENE, SAMPLE, cls.consumer_out] +
                                         ["%s=%s" % kv for kv in SETTINGS.items()],
                                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True),
        }
        cls.results = {}
        for name, p in procs.items():
            out, err = p.communicate(timeout=900)
            cls.results[name] = subprocess.CompletedProcess(p.args, p.returncode, out, err)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_built_with_the_default_flags_only(self):
        flags, defines = self.flags["CXX_FLAGS"], self.flags.get("CXX_DEFINES", "")
        self.assertIn("-O2", flags)
        for flag in ("-march", "-mavx", "-mfma", "-mtune", "EIGEN_"):
            self.assertNotIn(flag, flags + " " + defines)

    def test_consumer_runs_clean_with_the_cores_eigen_abi(self):
        r = self.results["consumer"]
        self.assertEqual(r.returncode, 0, "abi_consumer failed (rc %d)%s" % (r.returncode, tail(r)))
        self.assertIn("stop: depth", r.stdout)

    def test_same_cap_force_bits_and_particles_as_the_cli(self):
        c = self.results["cli"]
        self.assertEqual(c.returncode, 0, "rhizodem_cli grow failed" + tail(c))
        r = self.results["consumer"]
        self.assertTrue(os.path.isfile(self.consumer_out), "abi_consumer wrote nothing" + tail(r))
        mine, particles = [], []
        with open(self.consumer_out) as f:
            for line in f:
                w = line.split()
                if w[0] == "cap":
                    mine.append((int(w[1]), bits(float.fromhex(w[2]))) +
                                tuple(bits(float.fromhex(x)) for x in w[3:6]) + (int(w[6]),) +
                                tuple(bits(float.fromhex(x)) for x in w[7:10]) + (int(w[10]),))
                elif w[0] == "particle":
                    particles.append((float.fromhex(w[2]), float.fromhex(w[3])))
        cli = []
        with open(os.path.join(self.cli_out, "cap_force.csv")) as f:
            header = f.readline().strip().split(",")
            col = {k: i for i, k in enumerate(header)}
            for line in f:
                v = line.strip().split(",")
                cli.append((int(v[col["step"]]), bits(v[col["time"]])) +
                           tuple(bits(v[col[k]]) for k in ("axial", "fx", "fy")) +
                           (int(v[col["contacts"]]),) +
                           tuple(bits(v[col[k]]) for k in ("tip_x", "tip_y", "depth")) +
                           (int(v[col["elements"]]),))
        self.assertGreater(len(cli), 1000)
        self.assertTrue(any(rec[5] > 0 for rec in cli), "the cap never touched a disk")
        self.assertEqual(len(mine), len(cli), "different numbers of cap-force records")
        for a, b in zip(mine, cli):
            self.assertEqual(a, b, "first differing cap-force record (consumer, CLI)")
        with open(os.path.join(self.cli_out, "particles.csv")) as f:
            f.readline()
            theirs = [tuple(float(x) for x in line.split(",")[:2]) for line in f]
        self.assertEqual(len(particles), len(theirs))
        for k, (a, b) in enumerate(zip(particles, theirs)):  # particles.csv: 10 digits
            for p, q in zip(a, b):
                self.assertAlmostEqual(p, q, delta=1e-9 * max(abs(q), 1e-3), msg="particle %d" % k)


if __name__ == "__main__":
    unittest.main()
