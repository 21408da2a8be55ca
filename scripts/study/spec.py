"""A sweep specification (YAML) and the run list it stands for.

Keys (any other key is an error naming it and the allowed ones):
  sweep: NAME                      letters, digits, '.', '_', '-'
  scene: FILE                      the base grow scene (relative to the repository root, or absolute)
  samples:                         one or more, NAME: ... (NAME: letters, digits, '_', '-')
    NAME: FILE                     a prepared sample file
    NAME: {prepare: SCENE}         a sample scene, prepared once into DIR/samples/NAME.sample
    NAME: {file: FILE, set: {..}}  per-sample overrides (a soil series: e.g. a sample-specific
    NAME: {prepare: SCENE, set: {..}}   root.max_depth or time.safety)
    NAME: {prepare: SCENE, prepare_set: {particles.seed: 2}}   the sample scene with these
                                   overrides (any scene key; another particle seed: an
                                   independent sample of the same soil)
    NAME: {..., scene: FILE, penetrometer_scene: FILE}   this sample's own grow / penetrometer
                                   scene (a cohesive sample needs scenes that list 'cohesion')
  set: {KEY: NUMBER, ...}          fixed overrides for every run
  axes: {KEY: [NUMBER, ...], ...}  the product of the axes is the run list, per sample
  penetrometer:                    optional: the rigid bar in every sample
    scene: FILE
    set: {KEY: NUMBER, ...}        (optional)
    axes: {KEY: [NUMBER, ...]}     (optional)
A KEY is a scene key `section.name` (README "Scene files"; the soil sections come from
the sample). A run's overrides are, later winning: set, the sample's set, the
penetrometer's set, the axis values. A key may not be in both `set` and `axes` of one
block. Run ids: SAMPLE__kb0.55__s0.86__x0.3 (penetrometer: SAMPLE__pen__s0.86__x0.3),
short names kb, s, x for root.kb, root.gap_ratio, root.seed_x, else the key's last part.
"""
import itertools
import math
import os
import re

import yaml

TOP_KEYS = ("sweep", "scene", "samples", "set", "axes", "penetrometer")
SAMPLE_KEYS = ("file", "prepare", "prepare_set", "set", "scene", "penetrometer_scene")
PEN_KEYS = ("scene", "set", "axes")
SHORT = {"root.kb": "kb", "root.gap_ratio": "s", "root.seed_x": "x"}
SECTIONS = ("root", "time", "neighbor", "diagnostics")
NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")
SAMPLE_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_-]*$")
KEY_RE = re.compile(r"^([a-z_]+)\.([a-z_]+)$")
SCENE_KEY_RE = re.compile(r"^[a-z_]+(\.[a-z_]+)?$")
NUM_RE = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")


class SpecError(Exception):
    """A bad sweep spec; the message names the file, the key, the value and what is allowed."""


def repo_root():
    env = os.environ.get("RHIZODEM_SOURCE_DIR")
    return os.path.abspath(env or os.path.join(os.path.dirname(__file__), "..", ".."))


def fmt(v):
    """A number as the CLI and the run ids get it: ints as ints, floats shortest round trip."""
    if isinstance(v, int):
        return str(v)
    return repr(v)[:-2] if repr(v).endswith(".0") else repr(v)


def set_arg(overrides):
    """key -> number as the CLI's --set value: k=v,k=v ('' for none)."""
    return ",".join("%s=%s" % (k, fmt(v)) for k, v in overrides.items())


class Run:
    def __init__(self, index, kind, sample, scene, overrides, point):
        self.index, self.kind, self.sample, self.scene = index, kind, sample, scene
        self.overrides = overrides  # key -> number, in the order applied
        self.point = point          # the axis values of this run
        self.group = {k: v for k, v in point.items() if k != "root.seed_x"}
        self.run_id = None

    def set_arg(self):
        return set_arg(self.overrides)


class Sample:
    def __init__(self, name, file, prepare, overrides, scene=None, pen_scene=None,
                 prepare_set=None):
        self.name, self.file, self.prepare, self.set = name, file, prepare, overrides
        self.scene, self.pen_scene = scene, pen_scene  # None: the spec's
        self.prepare_set = prepare_set or {}  # overrides of the sample scene when preparing

    def prepare_arg(self):
        """The preparation's --set value ('' without overrides)."""
        return set_arg(self.prepare_set)

    def path(self, out_dir):
        return self.file or os.path.join(os.path.abspath(out_dir), "samples", self.name + ".sample")


class Spec:
    def __init__(self, path):
        self.path = os.path.abspath(path)
        try:
            with open(path) as f:
                self.text = f.read()
        except OSError as e:
            raise SpecError("%s: cannot read the sweep spec: %s" % (path, e.strerror))
        try:
            data = yaml.safe_load(self.text)
        except yaml.YAMLError as e:
            raise SpecError("%s: not valid YAML: %s" % (path, str(e).replace("\n", " ")))
        self._where = path
        d = self._map(data, "", TOP_KEYS)
        for k in ("sweep", "scene", "samples"):
            if k not in d:
                raise SpecError("%s: key '%s' is missing (required: sweep, scene, samples)" % (path, k))
        if not isinstance(d["sweep"], str) or not NAME_RE.match(d["sweep"]):
            self._bad("sweep", d["sweep"], "a name of letters, digits, '.', '_', '-'")
        self.name = d["sweep"]
        self.scene = self._file(d["scene"], "scene")
        self.set = self._numbers(d.get("set", {}), "set")
        self.axes = self._axes(d.get("axes", {}), "axes")
        self._disjoint(self.set, self.axes, "")
        self.pen = None
        if d.get("penetrometer") is not None:
            p = self._map(d["penetrometer"], "penetrometer", PEN_KEYS)
            if "scene" not in p:
                raise SpecError("%s: key 'penetrometer.scene' is missing (the penetrometer scene file)" % path)
            self.pen = {"scene": self._file(p["scene"], "penetrometer.scene"),
                        "set": self._numbers(p.get("set", {}), "penetrometer.set"),
                        "axes": self._axes(p.get("axes", {}), "penetrometer.axes")}
            self._disjoint(self.pen["set"], self.pen["axes"], "penetrometer.")
        self.samples = self._samples(d["samples"])
        self.runs = self._run_list()

    # -- checks ---------------------------------------------------------------
    def _bad(self, key, value, allowed):
        raise SpecError("%s: key '%s' = %r: allowed: %s" % (self._where, key, value, allowed))

    def _map(self, v, key, allowed):
        where = key or "the top level"
        if not isinstance(v, dict):
            raise SpecError("%s: %s must be a map of keys (allowed: %s), got %r"
                            % (self._where, where, ", ".join(allowed), v))
        for k in v:
            if k not in allowed:
                name = "%s.%s" % (key, k) if key else str(k)
                raise SpecError("%s: unknown key '%s' (allowed%s: %s)"
                                % (self._where, name, " in " + key if key else "", ", ".join(allowed)))
        return v

    def _file(self, v, key):
        if not isinstance(v, str) or not v:
            self._bad(key, v, "a file path (relative to the repository root, or absolute)")
        p = v if os.path.isabs(v) else os.path.join(repo_root(), v)
        if not os.path.isfile(p):
            self._bad(key, v, "an existing file (looked for %s)" % p)
        return os.path.abspath(p)

    def _number(self, v, key):
        if isinstance(v, str) and NUM_RE.match(v.strip()):
            v = float(v)  # YAML 1.1 reads 1e6 (no dot) as a string
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            self._bad(key, v, "a finite number")
        return v

    def _key(self, k, where):
        m = KEY_RE.match(str(k))
        if not m or m.group(1) not in SECTIONS:
            raise SpecError("%s: key '%s.%s': not a scene key a run can override; allowed: "
                            "section.name with section one of %s (the soil comes from the sample)"
                            % (self._where, where, k, ", ".join(SECTIONS)))
        return str(k)

    def _scene_key(self, k, where):
        """Any scene key (section.name, or a top-level name such as gravity): the CLI checks
        that the scene has it when it prepares the sample."""
        if not SCENE_KEY_RE.match(str(k)):
            raise SpecError("%s: key '%s.%s': not a scene key; allowed: section.name or a "
                            "top-level name (README, 'Scene files')" % (self._where, where, k))
        return str(k)

    def _numbers(self, v, where, key=None, example="{root.max_depth: 0.015}"):
        """A map of keys (checked by `key`, default a key a run can override) to numbers."""
        key = key or self._key
        if not isinstance(v, dict):
            self._bad(where, v, "a map of scene keys to numbers, e.g. " + example)
        return {key(k, where): self._number(x, "%s.%s" % (where, k)) for k, x in v.items()}

    def _axes(self, v, where):
        if not isinstance(v, dict):
            self._bad(where, v, "a map of scene keys to lists of numbers, e.g. {root.kb: [0.55, 1]}")
        axes = {}
        for k, vals in v.items():
            key, name = self._key(k, where), "%s.%s" % (where, k)
            if not isinstance(vals, list) or not vals:
                self._bad(name, vals, "a non-empty list of numbers")
            nums = [self._number(x, name) for x in vals]
            dup = [x for i, x in enumerate(nums) if x in nums[:i]]
            if dup:
                self._bad(name, vals, "distinct numbers (%s is there twice)" % fmt(dup[0]))
            axes[key] = nums
        return axes

    def _disjoint(self, fixed, axes, where):
        both = [k for k in axes if k in fixed]
        if both:
            raise SpecError("%s: key '%s' is in both %sset and %saxes (allowed: one of them)"
                            % (self._where, both[0], where, where))

    def _samples(self, v):
        if not isinstance(v, dict) or not v:
            self._bad("samples", v, "a non-empty map NAME: FILE or NAME: {prepare: SCENE}")
        out = []
        for name, s in v.items():
            key = "samples.%s" % name
            if not isinstance(name, str) or not SAMPLE_RE.match(name):
                self._bad(key, name, "a sample name of letters, digits, '_', '-'")
            if isinstance(s, str):
                s = {"file": s}
            s = self._map(s, key, SAMPLE_KEYS)
            if ("file" in s) == ("prepare" in s):
                self._bad(key, s, "exactly one of 'file' (a sample) or 'prepare' (a sample scene)")
            f = self._file(s["file"], key + ".file") if "file" in s else None
            p = self._file(s["prepare"], key + ".prepare") if "prepare" in s else None
            scenes = [self._file(s[k], "%s.%s" % (key, k)) if k in s else None
                      for k in ("scene", "penetrometer_scene")]
            if scenes[1] and self.pen is None:
                self._bad(key + ".penetrometer_scene", s["penetrometer_scene"],
                          "only with a top-level 'penetrometer' block")
            if "prepare_set" in s and p is None:
                self._bad(key + ".prepare_set", s["prepare_set"],
                          "only with 'prepare' (a ready-made sample file is not prepared)")
            prep = self._numbers(s.get("prepare_set", {}), key + ".prepare_set", self._scene_key,
                                 "{particles.seed: 2}")
            out.append(Sample(name, f, p, self._numbers(s.get("set", {}), key + ".set"), *scenes,
                              prepare_set=prep))
        return out

    # -- the run list -----------------------------------------------------------
    def _run_list(self):
        runs = []
        for s in self.samples:
            blocks = [("grow", s.scene or self.scene, [self.set, s.set], self.axes)]
            if self.pen:
                blocks.append(("penetrometer", s.pen_scene or self.pen["scene"],
                               [self.set, s.set, self.pen["set"]], self.pen["axes"]))
            for kind, scene, fixed, axes in blocks:
                keys = list(axes)
                for values in itertools.product(*(axes[k] for k in keys)):
                    point = dict(zip(keys, values))
                    over = {}
                    for part in fixed + [point]:
                        over.update(part)
                    runs.append(Run(len(runs), kind, s, scene, over, point))
        short = short_names(k for r in runs for k in r.point)
        seen = {}
        for r in runs:
            parts = [r.sample.name] + (["pen"] if r.kind == "penetrometer" else [])
            r.run_id = "__".join(parts + [short[k] + fmt(v) for k, v in r.point.items()])
            if r.run_id in seen:
                raise SpecError("%s: runs %d and %d get the same run id '%s' (allowed: axis values "
                                "that differ)" % (self._where, seen[r.run_id], r.index, r.run_id))
            seen[r.run_id] = r.index
        return runs


def short_names(keys):
    keys = list(dict.fromkeys(keys))
    names = {k: SHORT.get(k, k.split(".")[-1]) for k in keys}
    for k in keys:
        if list(names.values()).count(names[k]) > 1:
            names[k] = k.replace(".", "-")
    return names
