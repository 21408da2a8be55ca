"""Cost of a sweep for --dry-run: steps per run ~ (max_depth + d0) / (u_g dt), over the steps per
CPU second measured from finished runs in DIR or else from a short timing run, per sample, kind
and the overrides that set the step, the growth rate or the cost of a step (STEP_KEYS). CPU time
(the growth loop's thread, summary.yaml cpu_seconds), not wall time: a core-hour is CPU, and on a
shared machine the wall clock charges a run for its neighbours (a timing run beside two others
took 2.4x its wall time alone)."""
import os
import subprocess
import tempfile

import yaml

from study import plan as plan_mod

TIMING_DEPTH = 0.0005  # m: a timing run grows this deep
# Overrides that change a run's time step, its growth rate or its cost per step: runs that
# differ in one of them are timed apart (a time.safety axis of 0.1 and 0.3 is 3x the steps).
STEP_KEYS = ("time.", "contact.kn", "contact.kt_over_kn", "root.tau_over_tg", "root.growth_rate",
             "root.mass_scale", "root.substeps", "root.kb")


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


def timing_run(plan, e):
    """A short grow of the group's first run; (rates, how) or (None, why)."""
    if not os.path.exists(e["sample_file"]):
        return None, "sample %s not prepared yet (the sweep prepares it first)" % e["sample"]
    over = dict(e["overrides"], **{"root.max_depth": TIMING_DEPTH})
    with tempfile.TemporaryDirectory(prefix="rhizodem-timing-") as tmp:
        cmd = [plan["cli"], "grow", e["scene"], "--sample", e["sample_file"], "-o", tmp, "--quiet",
               "--set", ",".join("%s=%r" % kv for kv in over.items())]
        try:
            p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        except (OSError, subprocess.TimeoutExpired) as err:
            return None, "timing run failed: %s" % err
        if p.returncode != 0:
            last = (p.stderr.strip().splitlines() or ["?"])[-1]
            return None, "timing run of %s failed (exit %d): %s" % (e["run_id"], p.returncode, last)
        r = rates(read_yaml(os.path.join(tmp, "summary.yaml")))
    how = "a %.1f mm timing run of %s" % (TIMING_DEPTH * 1e3, e["run_id"])
    return r, how if r else "timing run wrote no usable summary.yaml"


def measure(plan, out_dir, timing=True):
    """group_of(run) -> (steps per CPU s, u_g, dt, d0, how, done runs' (seconds, steps) by index)."""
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
            sps, ug, dt, d0 = (sum(x[i] for x in found) / n for i in range(4))
            how = "mean of %d finished run%s in %s" % (n, "s" * (n > 1), out_dir)
        elif timing:
            r, how = timing_run(plan, entries[0])
            sps, ug, dt, d0 = r if r else (None, None, None, None)
        else:
            sps = ug = dt = d0 = None
            how = "no finished run and no timing run"
        out[key] = (sps, ug, dt, d0, how, costs)
    return out


def estimate(plan, out_dir, timing=True):
    """Rows (entry, status, steps, seconds) and the notes on how they were made."""
    m = measure(plan, out_dir, timing)
    rows, notes = [], []
    for key, (sps, ug, dt, d0, how, _) in m.items():
        rate = ("%.0f steps per CPU s, u_g %.4g m/s, dt %.3g s, d0 %.2g mm" % (sps, ug, dt, d0 * 1e3)
                if sps else "no rate")
        notes.append("%s: %s (%s)" % (group_name(key), rate, how))
    for e in plan["runs"]:
        sps, ug, dt, d0, _, costs = m[group_of(e)]
        st = plan_mod.read_status(plan_mod.run_dir(out_dir, e)) or "pending"
        depth = e["overrides"].get("root.max_depth", None)
        depth = float(depth) if depth is not None else scene_max_depth(e["scene"])
        steps = (depth + d0) / (ug * dt) if sps else None
        secs = steps / sps if sps else None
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
    print("[sweep] how: steps per run = (max_depth + d0) / (u_g dt) (the depth stop; d0: growth "
          "before the tip is below the surface, measured; a floor or time stop "
          "ends a run earlier), time = steps / steps per CPU second (the growth loop's thread) "
          "measured per sample, kind and the overrides that set the step or the growth rate "
          "(%s); done runs: their CPU time and steps" % ", ".join(k + "*" if k.endswith(".") else k
                                                                for k in STEP_KEYS))
    for n in notes:
        print("[sweep]   " + n)
