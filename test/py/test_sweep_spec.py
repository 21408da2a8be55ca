"""The sweep spec: parsing, its errors (file, key, value, what is allowed) and the run list; a
prepared sample is reused only for the scene it was prepared from."""
import os
import subprocess
import sys
import tempfile
import textwrap
import unittest

from study import plan as plan_mod, run_one, sample_origin
from study.spec import Spec, SpecError

REPO = os.environ.get("RHIZODEM_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
SWEEP = os.path.join(REPO, "scripts", "sweep.py")

BASE = """\
sweep: t
scene: config/grow_default.yaml
samples:
  reference: config/samples/reference.sample
  small: {prepare: config/small_sample.yaml, set: {root.max_depth: 0.01}}
set: {root.max_depth: 0.015}
axes:
  root.kb: [0.55, 1, 3, 6]
  root.gap_ratio: [0.86, 1.54]
  root.seed_x: [0.3, 0.4, 0.5, 0.6, 0.7]
penetrometer:
  scene: config/penetrometer.yaml
  axes: {root.gap_ratio: [0.86], root.seed_x: [0.3, 0.5, 0.7]}
"""


class SpecTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        os.environ["RHIZODEM_SOURCE_DIR"] = REPO

    def tearDown(self):
        self.tmp.cleanup()

    def spec(self, text):
        path = os.path.join(self.tmp.name, "spec.yaml")
        with open(path, "w") as f:
            f.write(textwrap.dedent(text))
        return Spec(path)

    def error(self, text, *parts):
        with self.assertRaises(SpecError) as cm:
            self.spec(text)
        msg = str(cm.exception)
        self.assertIn("spec.yaml", msg)
        for p in parts:
            self.assertIn(p, msg)
        return msg

    def test_run_list_is_the_product_of_the_axes_per_sample(self):
        s = self.spec(BASE)
        self.assertEqual(len(s.runs), 2 * (4 * 2 * 5 + 3))
        self.assertEqual([r.index for r in s.runs], list(range(86)))
        grow = [r for r in s.runs if r.kind == "grow" and r.sample.name == "reference"]
        points = {(r.point["root.kb"], r.point["root.gap_ratio"], r.point["root.seed_x"]) for r in grow}
        self.assertEqual(len(points), 40)
        self.assertEqual(grow[0].run_id, "reference__kb0.55__s0.86__x0.3")
        self.assertEqual(grow[-1].run_id, "reference__kb6__s1.54__x0.7")
        self.assertEqual(grow[0].group, {"root.kb": 0.55, "root.gap_ratio": 0.86})
        self.assertEqual(grow[0].overrides, {"root.max_depth": 0.015, "root.kb": 0.55,
                                             "root.gap_ratio": 0.86, "root.seed_x": 0.3})
        self.assertEqual(grow[0].set_arg(), "root.max_depth=0.015,root.kb=0.55,root.gap_ratio=0.86,root.seed_x=0.3")
        pen = [r for r in s.runs if r.kind == "penetrometer"]
        self.assertEqual(len(pen), 6)
        self.assertEqual(pen[0].run_id, "reference__pen__s0.86__x0.3")
        self.assertTrue(pen[0].scene.endswith("config/penetrometer.yaml"))
        self.assertEqual(len({r.run_id for r in s.runs}), 86)
        small = [r for r in s.runs if r.sample.name == "small"]
        self.assertEqual(small[0].overrides["root.max_depth"], 0.01)  # the sample's set wins
        self.assertIsNone(small[0].sample.file)
        self.assertEqual(small[0].sample.path("/o"), "/o/samples/small.sample")
        self.assertTrue(os.path.isabs(s.runs[0].sample.file))

    def test_no_axes_one_run_per_sample_and_numbers_in_e_notation(self):
        s = self.spec("sweep: t\nscene: config/grow_default.yaml\n"
                      "samples: {a: config/samples/reference.sample}\nset: {root.kb: 1e6}\n")
        self.assertEqual([r.run_id for r in s.runs], ["a"])
        self.assertEqual(s.runs[0].overrides, {"root.kb": 1e6})

    def test_unknown_keys(self):
        self.error(BASE + "sweeps: x\n", "unknown key 'sweeps'", "sweep, scene, samples, set, axes, penetrometer")
        self.error(BASE.replace("{prepare:", "{prepair:"), "samples.small.prepair", "file, prepare, prepare_set, set, scene, penetrometer_scene")
        self.error(BASE.replace("  axes: {root.gap", "  axis: {root.gap"), "penetrometer.axis", "scene, set, axes")

    def test_bad_values(self):
        self.error(BASE.replace("[0.55, 1, 3, 6]", "[0.55, one]"), "axes.root.kb", "'one'", "a finite number")
        self.error(BASE.replace("[0.55, 1, 3, 6]", "[0.55, .nan]"), "axes.root.kb", "a finite number")
        self.error(BASE.replace("[0.55, 1, 3, 6]", "[]"), "axes.root.kb", "[]", "a non-empty list of numbers")
        self.error(BASE.replace("[0.55, 1, 3, 6]", "0.55"), "axes.root.kb", "a non-empty list")
        self.error(BASE.replace("[0.55, 1, 3, 6]", "[1, 3, 1.0]"), "axes.root.kb", "distinct numbers")
        self.error(BASE.replace("sweep: t", "sweep: a b"), "key 'sweep'", "'a b'")
        self.error(BASE.replace("0.015}", "true}"), "set.root.max_depth", "True", "a finite number")
        self.error(BASE.replace("grow_default.yaml", "nothere.yaml"), "key 'scene'", "an existing file")
        self.error(BASE.replace("reference.sample", "none.sample"), "samples.reference.file", "an existing file")
        self.error(BASE.replace("{prepare: config/small_sample.yaml,", "{file: a, prepare: b,"),
                   "samples.small", "exactly one of 'file'")

    def test_a_sample_with_its_own_scenes(self):
        s = self.spec(BASE.replace("small: {prepare: config/small_sample.yaml,",
                                   "small: {prepare: config/small_sample.yaml, scene: config/study/grow_cohesive.yaml,"
                                   " penetrometer_scene: config/study/penetrometer_cohesive.yaml,"))
        scenes = {(r.sample.name, r.kind): os.path.basename(r.scene) for r in s.runs}
        self.assertEqual(scenes, {("reference", "grow"): "grow_default.yaml",
                                  ("reference", "penetrometer"): "penetrometer.yaml",
                                  ("small", "grow"): "grow_cohesive.yaml",
                                  ("small", "penetrometer"): "penetrometer_cohesive.yaml"})
        no_pen = BASE[:BASE.index("penetrometer:")]
        self.error(no_pen.replace("small: {prepare: config/small_sample.yaml,",
                                  "small: {prepare: config/small_sample.yaml, penetrometer_scene: config/penetrometer.yaml,"),
                   "samples.small.penetrometer_scene", "only with a top-level 'penetrometer' block")
        self.error(BASE.replace("small: {prepare: config/small_sample.yaml,",
                                "small: {prepare: config/small_sample.yaml, scene: nope.yaml,"),
                   "samples.small.scene", "an existing file")

    def test_a_sample_prepared_with_overrides(self):
        s = self.spec(BASE.replace("small: {prepare: config/small_sample.yaml,",
                                   "small: {prepare: config/small_sample.yaml, "
                                   "prepare_set: {particles.seed: 2, gravity: 9.81},"))
        small = next(x for x in s.samples if x.name == "small")
        self.assertEqual(small.prepare_arg(), "particles.seed=2,gravity=9.81")
        self.assertEqual(next(x for x in s.samples if x.name == "reference").prepare_arg(), "")
        self.error(BASE.replace("reference: config/samples/reference.sample",
                                "reference: {file: config/samples/reference.sample, prepare_set: {particles.seed: 2}}"),
                   "samples.reference.prepare_set", "only with 'prepare'")
        self.error(BASE.replace("small: {prepare: config/small_sample.yaml,",
                                "small: {prepare: config/small_sample.yaml, prepare_set: {particles.seed: two},"),
                   "samples.small.prepare_set.particles.seed", "'two'", "a finite number")
        self.error(BASE.replace("small: {prepare: config/small_sample.yaml,",
                                "small: {prepare: config/small_sample.yaml, prepare_set: {Particles Seed: 2},"),
                   "samples.small.prepare_set.Particles Seed", "not a scene key")

    def test_keys_a_run_cannot_take(self):
        self.error(BASE.replace("root.max_depth: 0.015", "particles.count: 10"), "set.particles.count",
                   "root, time, neighbor, diagnostics")
        self.error(BASE.replace("root.max_depth: 0.015", "kb: 1"), "set.kb", "section.name")
        self.error(BASE.replace("root.max_depth: 0.015", "root.kb: 1"), "'root.kb' is in both set and axes")

    def test_missing_and_empty(self):
        self.error("sweep: t\nscene: config/grow_default.yaml\n", "'samples' is missing")
        self.error("sweep: t\nscene: config/grow_default.yaml\nsamples: {}\n", "samples", "non-empty map")
        self.error("", "the top level", "must be a map")

    def test_sweep_py_exits_2_naming_the_problem(self):
        path = os.path.join(self.tmp.name, "bad.yaml")
        with open(path, "w") as f:
            f.write(BASE.replace("[0.55, 1, 3, 6]", "[]"))
        p = subprocess.run([sys.executable, SWEEP, path, "-o", os.path.join(self.tmp.name, "o"), "--dry-run"],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("axes.root.kb", p.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp.name, "o")))
        with open(path, "w") as f:
            f.write(BASE.replace("root.max_depth: 0.015", "root.kb_ratio: 10"))
        p = subprocess.run([sys.executable, SWEEP, path, "-o", os.path.join(self.tmp.name, "o"), "--graph",
                            "--dry-run"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("root.kb_ratio cannot be swept through the node graph", p.stderr)
        self.assertIn("root.kb, root.gap_ratio, root.seed_x, root.max_depth", p.stderr)


class SampleOriginTest(unittest.TestCase):
    def test_a_sample_from_another_scene_is_refused_by_name(self):
        with tempfile.TemporaryDirectory() as tmp:
            scene = os.path.join(tmp, "small.yaml")
            with open(os.path.join(REPO, "config", "small_sample.yaml")) as f:
                text = f.read()
            with open(scene, "w") as f:
                f.write(text)
            spec_path = os.path.join(tmp, "spec.yaml")
            with open(spec_path, "w") as f:
                f.write("sweep: t\nscene: config/grow_default.yaml\nsamples:\n  small: {prepare: %s}\n"
                        "axes: {root.seed_x: [0.5]}\n" % scene)
            out = os.path.join(tmp, "o")
            spec = Spec(spec_path)
            sample = spec.samples[0].path(out)
            os.makedirs(os.path.dirname(sample))
            with open(sample, "w") as f:
                f.write("a sample\n")
            plan_mod.make_plan(spec, out, "cli", False)  # no origin file: taken as it is
            sample_origin.record(sample, scene)
            plan_mod.make_plan(spec, out, "cli", False)  # the same scene
            with open(scene, "w") as f:
                f.write(text + "\n# another scene\n")
            with self.assertRaises(SpecError) as cm:
                plan_mod.make_plan(spec, out, "cli", False)
            msg = str(cm.exception)
            self.assertIn("sample small: %s was prepared from another scene (%s" % (sample, scene), msg)
            self.assertIn("allowed: the same scene", msg)


class DefaultsTest(unittest.TestCase):
    """A sweep folder records its build's defaults; a build whose defaults differ is refused."""
    CLI = os.environ.get("RHIZODEM_CLI") or os.path.join(REPO, ".ws/devel/lib/rhizodem/rhizodem_cli")

    def plan(self, out):
        spec_path = os.path.join(os.path.dirname(out), "spec.yaml")
        with open(spec_path, "w") as f:
            f.write("sweep: t\nscene: config/grow_default.yaml\nsamples:\n"
                    "  reference: config/samples/reference.sample\naxes: {root.seed_x: [0.3, 0.5]}\n")
        spec = Spec(spec_path)
        return spec, plan_mod.make_plan(spec, out, self.CLI, False)

    def test_other_defaults_are_refused_by_key_and_an_older_folder_is_not_stamped(self):
        if not os.access(self.CLI, os.X_OK):
            raise AssertionError("rhizodem_cli not built at %s (set RHIZODEM_CLI)" % self.CLI)
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "o")
            spec, plan = self.plan(out)
            plan_mod.write_plan(spec, plan, out)
            path = os.path.join(out, "defaults.yaml")
            with open(path) as f:
                text = f.read()
            with open(os.path.join(REPO, "config", "reference_sample.yaml")) as f:
                shipped = plan_mod.flat_keys(f.read())  # every key at its default (a gtest checks)
            recorded = plan_mod.flat_keys(text)
            for k in ("time.safety", "contact.kn", "neighbor.skin", "settle.speed_ratio"):
                self.assertEqual(float(recorded[k]), float(shipped[k]), k)
            self.plan(out)  # the same build: accepted
            with open(path, "w") as f:
                f.write(text.replace("  safety: ", "  safety: 0.1 #", 1).replace("  skin: ", "  skin: 0.0008 #", 1))
            with self.assertRaises(SpecError) as cm:
                self.plan(out)
            msg = str(cm.exception)
            self.assertIn("holds runs and samples made with other defaults: neighbor.skin 0.0008 (the "
                          "folder's) -> 0.0004 (this build); time.safety 0.1 (the folder's) -> %r (this "
                          "build)" % recorded["time.safety"], msg)
            self.assertIn("Use a new output directory (-o)", msg)
            # A folder with runs done before it recorded defaults is not stamped with these.
            os.remove(path)
            run = os.path.join(out, "runs", plan["runs"][0]["run_id"])
            os.makedirs(run)
            with open(os.path.join(run, "status"), "w") as f:
                f.write("done\n")
            spec, plan = self.plan(out)
            plan_mod.write_plan(spec, plan, out)
            self.assertFalse(os.path.exists(path))


class DiagnosisTest(unittest.TestCase):
    def test_an_appended_log_is_diagnosed_from_this_attempt_on(self):
        with tempfile.NamedTemporaryFile("w", suffix=".log", delete=False) as f:
            f.write("rhizodem: error: the first attempt's error\n")
            start = f.tell()
            f.write("[sweep] 2026-12-17 12:00:00: prepare x.yaml\nkilled at relax 3/9\n")
        try:
            self.assertEqual(run_one.diagnosis(f.name), "rhizodem: error: the first attempt's error")
            self.assertEqual(run_one.diagnosis(f.name, start), "killed at relax 3/9")
        finally:
            os.remove(f.name)


if __name__ == "__main__":
    unittest.main()
