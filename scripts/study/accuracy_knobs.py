"""The knobs of the accuracy-cost map (issue #10, "The map"): for each numerical knob its
levels, the finest level (the reference every error is measured against) and where its
default comes from.

Three kinds of knob:
  set     a scene key a grow run overrides (`grow --set KEY=VALUE`); one sweep per knob,
          levels x seed positions, in one sample.
  sample  a key of the sample's scene (the grow command takes the soil from its sample, so
          `--set contact.kn=...` is refused): one sample prepared per level, the same seed
          positions grown in each.
  prep    a key of the sample preparation only (the equilibrium criterion): samples prepared
          per level and per particle seed; Φ, Z and the preparation time are compared.

A level is a number, or for root.substeps a multiple of the automatic count ("x2" = twice the
sub-steps the automatic choice gives), resolved once that count is known (a probe run's
summary). The default of a set knob is read from a probe run's effective scene (scene.yaml),
so a default changed in the code moves with it; it is added to the levels when missing.
"""
import math

QUICK_LEVELS = 3  # --quick: the finest level, the default, and the coarsest


class Knob:
    def __init__(self, name, kind, levels, finest, quick, what, default=None, unit="",
                 note="", keep=""):
        self.name = name          # the scene key (a prep/sample knob: its key in the sample scene)
        self.kind = kind          # set | sample | prep
        self.levels = list(levels)
        self.finest = finest
        self.quick = list(quick)  # the levels of --quick
        self.what = what
        self.default = default    # None: from the probe run's effective scene
        self.unit = unit
        self.note = note
        self.keep = keep          # why the default stays even where the map allows a cheaper level

    @property
    def short(self):
        return self.name.replace(".", "-")

    def level_list(self, quick):
        return list(self.quick if quick else self.levels)


def multiple(level):
    """'x2' -> 2.0 (a multiple of the automatic count), else None."""
    if isinstance(level, str) and level.startswith("x"):
        return float(level[1:])
    return None


KNOBS = [
    Knob("time.safety", "set", [0.025, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5], 0.025, [0.025, 0.4, 0.5],
         "δt as a fraction of the stable bound (it also sets the automatic joint sub-steps)"),
    Knob("time.root_respa", "set", [0, 1], 0, [0, 1],
         "root-contact time-step scheme (0: the whole soil steps at the root's δt; "
         "1: root contacts on their own sub-step level, docs/TIME_POLICY.md)"),
    Knob("root.substeps", "set", ["x4", "x2", 0, "x0.9", "x0.8"], "x4", ["x4", 0, "x0.8"],
         "joint sub-steps per step (0: automatic; xK: K times the automatic count; the "
         "automatic count puts a joint sub-step at most at time.safety (0.4) of its bound, so "
         "a count below about 0.4/0.5 = 0.8 of it is refused by the safe fraction; rounded up, "
         "the default run's is 33 and 25 the least allowed)"),
    Knob("neighbor.skin", "set", [1.6e-3, 8e-4, 4e-4, 2e-4, 1e-4], 1.6e-3, [1.6e-3, 4e-4, 1e-4],
         "Verlet-list skin (the largest skin is the most conservative list)", unit="m"),
    Knob("root.record_interval", "set", [1, 10, 100, 1000], 1, [1, 10, 100],
         "steps between cap-force records (changes the recorded series, not the dynamics)",
         unit="steps"),
    Knob("root.element_length", "set", [2.5e-4, 5e-4, 1e-3, 2e-3], 2.5e-4, [2.5e-4, 1e-3, 2e-3],
         "element length ℓ_g", unit="m"),
    Knob("root.tau_over_tg", "set", [400, 200, 100, 50, 25], 400, [400, 50, 25],
         "growth time τ/t_g (u_g = ⟨d⟩/(τ/t_g · t_g): larger is slower growth)"),
    Knob("root.mass_scale", "set", [1, 10, 100, 1000], 1, [1, 10, 100],
         "root mass and inertia multiplier (1 = off)"),
    Knob("contact.kn", "sample", [1e7, 3e6, 1e6, 3e5, 1e5], 1e7, [1e7, 1e6, 1e5],
         "normal contact stiffness K_n (and so the overlap); set in the sample, prepared per "
         "level (the grow command refuses contact.* overrides: the soil comes from the sample)",
         default=None, unit="N/m",
         note="each level is its own sample (prepared with that K_n), so its packing differs too"),
    Knob("settle.speed_ratio", "prep", [1e-5, 3e-5, 1e-4, 1e-3, 1e-2], 1e-5, [1e-5, 1e-4, 1e-2],
         "equilibrium criterion of sample preparation: mean speed < ratio √(g⟨d⟩), held "
         "settle.hold_tg", default=None,
         keep="Φ and Z do not see the motion a looser criterion leaves in the sample, which a "
              "root planted in it meets (at 1e-2 the disks still move at 1 % of √(g⟨d⟩))"),
]

BY_NAME = {k.name: k for k in KNOBS}


class KnobError(Exception):
    """A bad --knobs list (the message names the knob and lists the allowed ones)."""


def select(names):
    """The knobs named in a comma list (None or empty: all), in the table's order."""
    if not names:
        return list(KNOBS)
    wanted = [n.strip() for n in names.split(",") if n.strip()]
    for n in wanted:
        if n not in BY_NAME:
            raise KnobError("unknown knob '%s' in --knobs; allowed: %s" % (n, ", ".join(BY_NAME)))
    return [k for k in KNOBS if k.name in wanted]


def same(a, b):
    try:
        return math.isclose(float(a), float(b), rel_tol=1e-9, abs_tol=0.0)
    except (TypeError, ValueError):
        return a == b


def resolve_levels(knob, quick, default, auto_substeps=None):
    """(levels as numbers, finest, default) for a run: multiples of the automatic sub-step count
    become counts; the default is added when it is not a level. Levels that resolve to the same
    number are kept once (the first)."""
    def value(level):
        m = multiple(level)
        if m is None:
            return level
        if not auto_substeps:
            raise KnobError("%s: level %s needs the automatic sub-step count (a probe run's "
                            "summary 'substeps')" % (knob.name, level))
        return max(1, int(round(m * auto_substeps)))

    out = []
    for lv in knob.level_list(quick):
        v = value(lv)
        if not any(same(v, o) for o in out):
            out.append(v)
    finest = value(knob.finest)
    if default is not None and not any(same(default, o) for o in out):
        out.append(default)
    return out, finest, default
