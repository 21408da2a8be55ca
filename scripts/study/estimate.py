"""Cost of a sweep for --dry-run: steps per run ~ (d0 + beta max_depth) / (u_g dt), each costing
the CPU time per step measured from finished runs in DIR or else from timing runs, per sample,
kind and the overrides that set the step, the growth rate or the cost of a step (STEP_KEYS). A
run deeper than TIMING_DEPTH_LONG is timed twice, 0.5 and 5 mm deep: a step costs more as the
root grows (its joints' sub-steps and its contacts; 1.2-2.5x over 30 mm in the soil series of
docs/STUDY.md), and a soft root grows more than its depth, so the per-step cost and the grown
length are extrapolated linearly from the two (CostModel). CPU time
(the growth loop's thread, summary.yaml cpu_seconds), not wall time: a core-hour is CPU, and on a
shared machine the wall clock charges a run for its neighbours (a timing run beside two others
took 2.4x its wall time alone)."""
import os
import subprocess
import tempfile

import yaml

from study import plan as plan_mod

TIMING_DEPTH = 0.0005  # m: a timing run grows this deep
TIMING_DEPTH_LONG = 0.005  # m: and a second one this deep, for runs deeper than it
# Overrides that change a run's time step, its growth rate or its cost per step: runs that
# differ in one of them are timed apart (a time.safety axis of 0.1 and 0.3 is 3x the steps).
STEP_KEYS = ("time.", "contact.kn", "contact.kt_over_kn", "root.tau_over_tg", "root.growth_rate",
             "root.mass_scale", "root.substeps", "root.kb", "root.element_length")


def read_yaml(path):
    try:
        with open(path) as f:
            d = yaml.safe_load(f)
        return d if isinstance(d, dict) else None
    except (OSError, yaml.YAMLError):
        return None


def scene_max_depth(scene):
    d = read_yaml(scene) or {}
    v = (d.get("root") or {}).get("max_depth") if isinstance(d.get("root"), dict) else None
    return float(v) if v is not None else 0.03  # the scene default (README, Keys)


def run_seconds(summary):
    """A run's cost [s]: its growth loop's CPU time, or its wall time where the summary has none."""
    cpu = float(summary.get("cpu_seconds") or 0)
    return cpu if cpu > 0 else float(summary.get("wall_seconds") or 0)


def rates(summary):
    """(steps per CPU second, u_g, dt, d0) from a summary.yaml, or None (per wall second where
    it has no cpu_seconds: run_seconds); d0 [m] is the growth beyond the final depth (the seed
    rests on the surface first): steps = (depth + d0) / (u_g dt)."""
    try:
        ug, dt = (float(summary[k]) for k in ("growth_rate", "dt"))
        sps = float(summary["steps"]) / run_seconds(summary)
        d0 = max(0.0, float(summary["steps"]) * ug * dt - float(summary["depth"]))
        return sps, ug, dt, d0
    except (KeyError, TypeError, ValueError, ZeroDivisionError, AttributeError):
        return None


def group_of(e):
    """(sample, kind, the step-setting overrides) a run is timed with."""
    step = tuple(sorted((k, str(v)) for k, v in e["overrides"].items()
                        if any(k == p or (p.endswith(".") and k.startswith(p)) for p in STEP_KEYS)))
    return e["sample"], e["kind"], step


def group_name(key):
    sample, kind, step = key
    return "%s/%s%s" % (sample, kind, "".join(" %s=%s" % kv for kv in step))


class CostModel:
    """A group's cost: a run `depth` deep grows L = d0 + beta depth (beta = 1: the tip goes down as
    the root grows; more where a soft root bends), in L / (u_g dt) steps, each costing
    1/sps + c1 L/2 CPU seconds on average (c1: the per-step cost added per metre grown; 0 from
    one timing run or from finished runs, whose mean rate is for their own depth)."""

    def __init__(self, sps, ug, dt, d0, beta=1.0, c1=0.0):
        self.sps, self.ug, self.dt, self.d0, self.beta, self.c1 = sps, ug, dt, d0, beta, c1

    def grown(self, depth):
        return self.d0 + self.beta * depth

    def steps(self, depth):
        return self.grown(depth) / (self.ug * self.dt)

    def seconds(self, depth):
        return self.steps(depth) * (1.0 / self.sps + 0.5 * self.c1 * self.grown(depth))

    def describe(self):
        text = "%.0f steps per CPU s, u_g %.4g m/s, dt %.3g s, d0 %.2g mm" % (
            self.sps, self.ug, self.dt, self.d0 * 1e3)
        if self.c1 or self.beta != 1.0:
            text += ", grown length d0 + %.3g depth, a step %.3g us more per mm grown" % (
                self.beta, 1e3 * self.c1)
        return text

    @classmethod
    def from_rates(cls, r):
        return cls(*r) if r else None

    @classmethod
    def from_two(cls, short, long):
        """From two timing runs' summaries (the second grown deeper): per-step cost and grown
        length linear in the length grown; a per-step cost falling with length (noise) or a
        root growing less than its depth gives c1 = 0 or beta = 1; None if either is unusable."""
        a, b = rates(short), rates(long)
        if not (a and b):
            return None
        ug, dt = a[1], a[2]
        la, lb = (float(s["steps"]) * ug * dt for s in (short, long))
        da, db = float(short["depth"]), float(long["depth"])
        if lb <= la or db <= da:
            return cls.from_rates(b)
        ma, mb = 1.0 / a[0], 1.0 / b[0]
        c1 = max(0.0, 2.0 * (mb - ma) / (lb - la))
        base = ma - 0.5 * c1 * la
        if base <= 0:
            c1, base = 0.0, mb
        beta = max(1.0, (lb - la) / (db - da))
        return cls(1.0 / base, ug, dt, max(0.0, la - beta * da), beta, c1)


def timing_summary(plan, e, depth):
    """A short grow of the run e, `depth` deep; (summary, None) or (None, why)."""
    if not os.path.exists(e["sample_file"]):
        return None, "sample %s not prepared yet (the sweep prepares it first)" % e["sample"]
    over = dict(e["overrides"], **{"root.max_depth": depth})
    with tempfile.TemporaryDirectory(prefix="rhizodem-timing-") as tmp:
        cmd = [plan["cli"], "grow", e["scene"], "--sample", e["sample_file"], "-o", tmp, "--quiet",
               "--set", ",".join("%s=%r" % kv for kv in over.items())]
        try:
            p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
        except (OSError, subprocess.TimeoutExpired) as err:
            return None, "timing run failed: %s" % err
        if p.returncode != 0:
            last = (p.stderr.strip().splitlines() or ["?"])[-1]
            return None, "timing run of %s failed (exit %d): %s" % (e["run_id"], p.returncode, last)
        s = read_yaml(os.path.join(tmp, "summary.yaml"))
    return (s, None) if rates(s) else (None, "timing run wrote no usable summary.yaml")


def timed_model(plan, e, depth):
    """(CostModel, how) of the group of e from timing runs: one TIMING_DEPTH deep, and for a
    run deeper than TIMING_DEPTH_LONG a second one that deep; (None, why) if none ran."""
    short, why = timing_summary(plan, e, TIMING_DEPTH)
    if short is None:
        return None, why
    if depth <= TIMING_DEPTH_LONG:
        return CostModel.from_rates(rates(short)), "a %.1f mm timing run of %s" % (TIMING_DEPTH * 1e3, e["run_id"])
    long, why = timing_summary(plan, e, TIMING_DEPTH_LONG)
    if long is None:
        return CostModel.from_rates(rates(short)), "a %.1f mm timing run of %s (the %.0f mm one: %s)" % (
            TIMING_DEPTH * 1e3, e["run_id"], TIMING_DEPTH_LONG * 1e3, why)
    return CostModel.from_two(short, long), "timing runs of %s %.1f and %.0f mm deep" % (
        e["run_id"], TIMING_DEPTH * 1e3, TIMING_DEPTH_LONG * 1e3)


def run_depth(e):
    depth = e["overrides"].get("root.max_depth", None)
    return float(depth) if depth is not None else scene_max_depth(e["scene"])


def measure(plan, out_dir, timing=True):
    """group_of(run) -> (CostModel or None, how, done runs' (seconds, steps) by index)."""
    groups = {}
    for e in plan["runs"]:
        groups.setdefault(group_of(e), []).append(e)
    out = {}
    for key, entries in groups.items():
        found, costs = [], {}
        for e in entries:
            rdir = plan_mod.run_dir(out_dir, e)
            s = read_yaml(os.path.join(rdir, "summary.yaml"))
            if plan_mod.read_status(rdir) == "done" and rates(s):
                found.append(rates(s))
                costs[e["index"]] = (run_seconds(s), float(s.get("steps") or 0))
        if found:
            n = len(found)
            model = CostModel(*(sum(x[i] for x in found) / n for i in range(4)))
            how = "mean of %d finished run%s in %s" % (n, "s" * (n > 1), out_dir)
        elif timing:
            model, how = timed_model(plan, entries[0], max(run_depth(x) for x in entries))
        else:
            model, how = None, "no finished run and no timing run"
        out[key] = (model, how, costs)
    return out


def estimate(plan, out_dir, timing=True):
    """Rows (entry, status, steps, seconds) and the notes on how they were made."""
    m = measure(plan, out_dir, timing)
    rows, notes = [], []
    for key, (model, how, _) in m.items():
        notes.append("%s: %s (%s)" % (group_name(key), model.describe() if model else "no rate", how))
    for e in plan["runs"]:
        model, _, costs = m[group_of(e)]
        st = plan_mod.read_status(plan_mod.run_dir(out_dir, e)) or "pending"
        steps = model.steps(run_depth(e)) if model else None
        secs = model.seconds(run_depth(e)) if model else None
        if st == "done" and e["index"] in costs:
            secs, steps = costs[e["index"]]
        rows.append((e, st, steps, secs))
    return rows, notes


def print_dry_run(plan, out_dir, timing=True):
    rows, notes = estimate(plan, out_dir, timing)
    print("index\trun_id\tkind\tsample\tstatus\test_steps\test_seconds\toverrides")
    for e, st, steps, secs in rows:
        print("%d\t%s\t%s\t%s\t%s\t%s\t%s\t%s" % (
            e["index"], e["run_id"], e["kind"], e["sample"], st.split(" ")[0],
            "%.3g" % steps if steps else "?", "%.1f" % secs if secs is not None else "?", e["set_arg"]))
    to_run = [r for r in rows if r[1] != "done"]
    known = [r[3] for r in to_run if r[3] is not None]
    allk = [r[3] for r in rows if r[3] is not None]
    print("[sweep] %d runs (%d to run); estimated %.3g core-hours for the runs to run, %.3g for all%s"
          % (len(rows), len(to_run), sum(known) / 3600, sum(allk) / 3600,
             "" if len(known) == len(to_run) else " (%d runs without an estimate)" % (len(to_run) - len(known))))
    print("[sweep] how: steps per run = (d0 + beta max_depth) / (u_g dt) (the depth stop; d0: growth "
          "before the tip is below the surface, beta = 1 unless a root %.0f mm deep grew more than its "
          "depth, measured; a floor or time stop ends a run earlier), time = steps x CPU per step "
          "(the growth loop's thread), measured per sample, kind and the overrides that set the step, "
          "the growth rate or the cost of a step (%s), and for runs deeper than %.0f mm extrapolated "
          "linearly in the length grown from timing runs %.1f and %.0f mm deep; done runs: their CPU "
          "time and steps" % (TIMING_DEPTH_LONG * 1e3, ", ".join(k + "*" if k.endswith(".") else k
                                                                for k in STEP_KEYS),
                                 TIMING_DEPTH_LONG * 1e3, TIMING_DEPTH * 1e3, TIMING_DEPTH_LONG * 1e3))
    for n in notes:
        print("[sweep]   " + n)
    return rows


def time_limit_hint(rows, factor=3.0, lead=120.0):
    """A Slurm --time for the runs still to run: `factor` × the longest one's estimate plus
    the checkpoint's warning (`lead` s), rounded up to 5 min; (text, longest run id, its
    seconds), or None without an estimate."""
    est = [(secs, e["run_id"]) for e, st, steps, secs in rows if st != "done" and secs is not None]
    if not est:
        return None
    secs, run_id = max(est)
    minutes = int(-(-(factor * secs + lead) // 300)) * 5
    return "%02d:%02d:00" % divmod(minutes, 60), run_id, secs
