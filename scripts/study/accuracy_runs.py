"""Running the accuracy map on the sweep tooling: a probe run (the defaults and the automatic
sub-step count), a spec per knob (levels x seed positions) run like `sweep.py SPEC -o DIR`
(plan, samples, engines; runs already `done` are skipped), the preparation-criterion samples,
and reading the runs back per level and seed.

Layout of OUT: samples/ (the quick mode's small sample), probe/ (the probe grow),
<knob>/ (a sweep directory: spec.yaml, plan.json, runs/...; a sample knob also scenes/ and
samples/; the prep knob prep/ with one sample, log and timing per level and seed).
"""
import concurrent.futures
import os
import re
import subprocess
import time

import numpy as np
import yaml

from study import engines, estimate, plan as plan_mod, progress, runs_io, sample_origin, spec_check, stats
from study import prepare as prepare_mod
from study import spec as spec_mod
from study.accuracy_knobs import same

UNKNOWN = "override of unknown key '"
WALL_RE = re.compile(r"^# sample .* \(([0-9.]+) s wall, (\d+) steps\)", re.M)


def read_yaml(path):
    try:
        with open(path) as f:
            d = yaml.safe_load(f)
        return d if isinstance(d, dict) else {}
    except (OSError, yaml.YAMLError):
        return {}


def key_refusal(cli, scene, key, value):
    """None when the scene takes an override of KEY (`rhizodem_cli check`), else the CLI's
    reason (naming the key)."""
    why = spec_check.check_lists(cli, scene, ["%s=%s" % (key, spec_mod.fmt(value))])[0]
    if why and (UNKNOWN + key + "'" in why or "section is given but scene is" in why):
        return why
    return None


def prepare(cli, scene, out, log):
    """Prepare a sample (kept when it exists and was prepared from SCENE); (seconds of wall
    time, steps) from its log."""
    why = sample_origin.mismatch(out, scene)
    if why:
        raise RuntimeError(why)
    if not (os.path.exists(out) and os.path.exists(log)):
        os.makedirs(os.path.dirname(out), exist_ok=True)
        with open(log, "w") as f:
            rc = subprocess.call([cli, "prepare", scene, "-o", out, "--quiet", "--overwrite"], stdout=f,
                                 stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        if rc != 0:
            text = open(log, errors="replace").read().strip().splitlines()
            if os.path.exists(out):
                os.remove(out)
            raise RuntimeError("prepare %s failed (exit %d): %s" % (scene, rc, (text or ["?"])[-1]))
        sample_origin.record(out, scene)
    m = WALL_RE.search(open(log, errors="replace").read())
    return (float(m.group(1)), int(m.group(2))) if m else (None, None)


def probe(cli, scene, sample, out_dir):
    """A short grow with no override: (effective scene dict, summary dict)."""
    d = os.path.join(out_dir, "probe")
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "log.txt"), "w") as log:
        rc = subprocess.call([cli, "grow", scene, "--sample", sample, "-o", d, "--quiet", "--overwrite", "--set",
                              "root.max_depth=0.0002"], stdout=log, stderr=subprocess.STDOUT)
    if rc != 0:
        raise RuntimeError("the probe run failed (exit %d, log %s)" % (rc, os.path.join(d, "log.txt")))
    return read_yaml(os.path.join(d, "scene.yaml")), read_yaml(os.path.join(d, "summary.yaml"))


def scene_value(scene, key):
    node = scene
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node


def sample_scene(base, key, value, path, pseed=None):
    """The sample scene BASE with KEY set to VALUE (and particles.seed to PSEED, if given),
    written to PATH."""
    d = read_yaml(base)
    sec, name = key.split(".")
    d.setdefault(sec, {})[name] = value
    if pseed is not None:
        d.setdefault("particles", {})["seed"] = pseed
    os.makedirs(os.path.dirname(path), exist_ok=True)
    text = "# %s with %s = %s%s (written by scripts/accuracy.py)\n" % (
        base, key, spec_mod.fmt(value), "" if pseed is None else ", particles.seed %d" % pseed)
    plan_mod.atomic_write(path, text + yaml.safe_dump(d, sort_keys=False))
    return path


def level_name(prefix, v):
    s = ("%g" % v).replace("+", "").replace(".", "p").replace("-", "m")
    return prefix + s


# -- the sweep of one knob ---------------------------------------------------------------
def write_spec(knob, levels, seeds, cfg, kdir, pseeds=None):
    """The sweep spec of a set or sample knob; returns (spec path, sample name -> level). A
    sample knob prepares one sample per level, or with PSEEDS one per level and particles.seed
    (named LEVEL__pSEED; sample_seed() reads the seed back from the name)."""
    spec = {"sweep": "accuracy-" + knob.short, "scene": cfg["scene"],
            "set": {"root.max_depth": cfg["depth"], "diagnostics.energy": 1}}
    names = {}
    if knob.kind == "set":
        spec["samples"] = {cfg["sample_name"]: cfg["sample"]}
        spec["axes"] = {knob.name: levels, "root.seed_x": seeds}
    else:
        spec["samples"] = {}
        for v in levels:
            for ps in pseeds or [None]:
                n = level_name(knob.name.split(".")[-1], v) + ("" if ps is None else "__p%d" % ps)
                scene = sample_scene(cfg["sample_scene"], knob.name, v,
                                     os.path.join(kdir, "scenes", n + ".yaml"), ps)
                spec["samples"][n] = {"prepare": scene}
                names[n] = v
        spec["axes"] = {"root.seed_x": seeds}
    path = os.path.join(kdir, "spec.yaml")
    os.makedirs(kdir, exist_ok=True)
    plan_mod.atomic_write(path, "# written by scripts/accuracy.py\n" + yaml.safe_dump(spec, sort_keys=False))
    return path, names


def write_default_spec(seeds, cfg, ddir, name="accuracy-default"):
    """The sweep of the defaults alone (every knob at its default: the same scene), one run per
    seed; the set knobs' sweeps leave their default level to it, so that it runs once for all."""
    spec = {"sweep": name, "scene": cfg["scene"],
            "set": {"root.max_depth": cfg["depth"], "diagnostics.energy": 1},
            "samples": {cfg["sample_name"]: cfg["sample"]}, "axes": {"root.seed_x": seeds}}
    path = os.path.join(ddir, "spec.yaml")
    os.makedirs(ddir, exist_ok=True)
    plan_mod.atomic_write(path, "# written by scripts/accuracy.py\n" + yaml.safe_dump(spec, sort_keys=False))
    return path


def check_base_point(out, mode, base, write=True):
    """The map varies one knob at a time about a base point: every other knob at this build's
    default. Runs made about another base point are not this map's (a level's runs and the
    defaults' would be compared across two base points). OUT/base_point.yaml keeps each mode's
    base point; returns None, or the refusal naming the knobs whose default changed."""
    path = os.path.join(out, "base_point.yaml")
    kept = read_yaml(path) if os.path.exists(path) else {}
    if not isinstance(kept, dict):
        return "%s: not a mapping of modes to base points; move it away (or use a new -o)" % path
    old = kept.get(mode) or {}
    moved = ["%s %s (runs) -> %s (this build)" % (k, old[k], v) for k, v in base.items()
             if k in old and not same(old[k], v)]
    if moved:
        return ("%s holds runs made about other defaults: %s; allowed: the same defaults. Give the "
                "map a new output directory (-o), or move %s away" % (out, "; ".join(moved), out))
    if write:
        kept[mode] = dict(old, **base)
        plan_mod.atomic_write(path, "# the defaults the runs in this folder were made about "
                              "(scripts/accuracy.py)\n" + yaml.safe_dump(kept, sort_keys=True))
    return None


def cost_drift(first_dir, again_dir, tip_window_d):
    """The defaults' ensemble and the same runs made again later: the median over the seeds of
    the CPU-time ratio (again / first), each seed's ratio, and whether every run gave the same
    ⟨F⟩ (it must: same scene, seed and build)."""
    first = collect(first_dir, None, {}, tip_window_d, level="d").get("d", {})
    again = collect(again_dir, None, {}, tip_window_d, level="d").get("d", {})
    both = [s for s in sorted(first) if s in again and "failed" not in first[s]
            and "failed" not in again[s] and first[s].get("cpu") and again[s].get("cpu")]
    ratios = [again[s]["cpu"] / first[s]["cpu"] for s in both]
    return {"ratio": float(np.median(ratios)) if ratios else None, "ratios": ratios, "seeds": both,
            "same_results": all(first[s]["mean"] == again[s]["mean"] for s in both)}


def make_plan(spec_path, kdir, cli):
    spec = spec_mod.Spec(spec_path)
    return spec, plan_mod.make_plan(spec, kdir, cli, False)


def run_sweep(spec_path, kdir, cli, engine, jobs):
    """What `sweep.py SPEC -o KDIR --engine E --jobs N` does; returns the number of runs not done."""
    spec, plan = make_plan(spec_path, kdir, cli)
    plan_mod.write_plan(spec, plan, kdir)
    unprepared = prepare_mod.prepare_here(plan, kdir, jobs)
    to_run = [i for i in plan_mod.pending(plan, kdir) if plan["runs"][i]["sample"] not in unprepared]
    n = len(plan["runs"])
    print("[accuracy] %s: %d runs, %d done already, %d to run (engine %s, %d jobs)" % (
        spec.name, n, n - len(plan_mod.pending(plan, kdir)), len(to_run), engine, jobs), flush=True)
    for i in to_run:
        stale = os.path.join(plan_mod.run_dir(kdir, plan["runs"][i]), "status")
        if os.path.exists(stale):
            os.remove(stale)
    if to_run:
        (engines.run_parallel if engine == "parallel" else engines.run_local)(plan, kdir, to_run, jobs)
    return progress.report(plan, kdir)


def estimate_knob(spec_path, kdir, cli, levels_of_run):
    """Estimated seconds for the knob's runs not done: timing runs per level and their cost
    model (the sweep's estimate.timed_model: one 0.5 mm run, and a 5 mm one for a deeper run)."""
    spec, plan = make_plan(spec_path, kdir, cli)
    by_level, total, missing = {}, 0.0, []
    for e in plan["runs"]:
        lv = levels_of_run(e)
        if plan_mod.read_status(plan_mod.run_dir(kdir, e)) == "done":
            continue
        depth = float(e["overrides"]["root.max_depth"])
        if lv not in by_level:
            model, how = estimate.timed_model(plan, e, depth)
            by_level[lv] = model or how
        model = by_level[lv]
        if isinstance(model, str):
            missing.append("%s: %s" % (e["run_id"], model))
            continue
        total += model.seconds(depth)
    return total, missing


# -- reading the runs back ----------------------------------------------------------------
def read_tip(path, s_max, ug):
    """(s, xy) of the records with grown length s = u_g t <= s_max (and one beyond), from
    cap_force.csv, read only as far as needed."""
    s, xy = [], []
    with open(path) as f:
        head = f.readline().strip().split(",")
        it, ix, iy = head.index("time"), head.index("tip_x"), head.index("tip_y")
        for line in f:
            p = line.split(",")
            sv = float(p[it]) * ug
            s.append(sv)
            xy.append((float(p[ix]), float(p[iy])))
            if sv > s_max:
                break
    return np.array(s), np.array(xy).reshape(-1, 2)


def sample_seed(name):
    """The particles.seed of a sample that write_spec named LEVEL__pSEED, else None."""
    head, sep, tail = name.rpartition("__p")
    return int(tail) if sep and head and tail.isdigit() else None


def member_key(sample, seed_x):
    """An ensemble member's key: root.seed_x, or (particles.seed, root.seed_x) for a sample knob
    prepared from several particle seeds (the pairs sort by sample, then position)."""
    ps = sample_seed(sample)
    return seed_x if ps is None else (ps, seed_x)


def collect(kdir, knob, sample_levels, tip_window_d, level=None):
    """level -> member -> run record (dict); the member is root.seed_x, or (particles.seed,
    root.seed_x) where a level has several samples (member_key); failed runs have 'failed'
    with the diagnosis. With
    `level`, every run in KDIR is at that level (the defaults' sweep; `knob` may then be None).
    Only the runs of KDIR's
    plan count: a run directory left by another map (the quick map's small sample, another
    depth or seed list) in the same folder is not one of this map's levels."""
    runs, problems = runs_io.discover(kdir)
    entries = {e["run_id"]: e for e in plan_mod.load_plan(kdir)["runs"]}
    planned = set(entries)
    stale = [r.run_id for r in runs if r.run_id not in planned]
    if stale:
        print("[accuracy] %s: %d run folder(s) not in this map's plan ignored (%s%s)" % (
            kdir, len(stale), stale[0], ", …" if len(stale) > 1 else ""))
    runs = [r for r in runs if r.run_id in planned]
    problems = [p for p in problems if p[0] in planned]
    out = {}
    fixed = level
    for r in runs:
        if fixed is not None:
            level = fixed
        else:
            level = sample_levels.get(r.sample) if knob.kind == "sample" else r.overrides.get(knob.name)
        seed = member_key(r.sample, float(r.overrides.get("root.seed_x")))
        rec = {"run_id": r.run_id, "seed": seed, "dir": r.dir}
        status, why = runs_io.read_status(r.dir)
        if status != "done":
            rec["failed"] = "%s: %s" % (status, why)
            out.setdefault(level, {})[seed] = rec
            continue
        s = runs_io.summary_values(open(os.path.join(r.dir, "summary.yaml")).read())
        try:
            series = runs_io.load_series(r)
        except runs_io.BadRun as e:
            rec["failed"] = "unreadable: %s" % e
            out.setdefault(level, {})[seed] = rec
            continue
        st = stats.run_stats(series.force_mg)
        mean_d = series.mean_d
        ug = s.get("growth_rate")
        ts, txy = read_tip(os.path.join(r.dir, "cap_force.csv"), tip_window_d * mean_d, ug)
        # the energy budget's own CPU time is not the level's cost
        budget = s.get("energy_seconds") or 0.0
        cpu = s.get("cpu_seconds")
        rec.update(mean=st["mean_mg"], std=st["std_mg"], records=st["records"], force=series.force_mg,
                   wall=s.get("wall_seconds"), cpu=None if cpu is None else max(cpu - budget, 0.0),
                   energy=s.get("energy_residual_ratio"), steps=s.get("steps"),
                   dt=s.get("dt"), substeps=s.get("substeps"), ug=ug, mean_d=mean_d,
                   tip_s=ts / mean_d, tip_xy=txy / mean_d,
                   code_version=str(read_yaml(os.path.join(r.dir, "summary.yaml")).get("code_version", "")))
        out.setdefault(level, {})[seed] = rec
    for name, status, why in problems:
        print("[accuracy] %s: %s" % (name, why))
        # A run that failed before it started (its sample could not be prepared) is a member of
        # its level that did not finish, as a run that failed later is.
        e = entries[name]
        lv = fixed if fixed is not None else (
            sample_levels.get(e.get("sample")) if knob.kind == "sample"
            else (e.get("overrides") or {}).get(knob.name))
        member = member_key(str(e.get("sample", "")), float(e["overrides"]["root.seed_x"]))
        out.setdefault(lv, {})[member] = {"run_id": name, "seed": member,
                                          "failed": "%s: %s" % (status, why)}
    return out


def match_level(levels, v):
    for lv in levels:
        if same(lv, v):
            return lv
    return None


# -- the preparation criterion --------------------------------------------------------------
def run_prep(knob, levels, pseeds, cfg, kdir, jobs):
    """Prepare one sample per level and particle seed (kept when done); level -> seed -> record."""
    jobs_list = []
    for v in levels:
        for ps in pseeds:
            name = "%s__seed%d" % (level_name(knob.name.split(".")[-1], v), ps)
            base = os.path.join(kdir, "scenes", name + ".yaml")
            d = read_yaml(cfg["sample_scene"])
            d.setdefault("particles", {})["seed"] = ps
            d.setdefault(knob.name.split(".")[0], {})[knob.name.split(".")[1]] = v
            os.makedirs(os.path.dirname(base), exist_ok=True)
            plan_mod.atomic_write(base, "# %s, particles.seed %d, %s = %s (scripts/accuracy.py)\n"
                                  % (cfg["sample_scene"], ps, knob.name, spec_mod.fmt(v))
                                  + yaml.safe_dump(d, sort_keys=False))
            jobs_list.append((v, ps, base, os.path.join(kdir, "prep", name + ".sample"),
                              os.path.join(kdir, "prep", name + ".log")))

    def one(job):
        v, ps, scene, out, log = job
        rec = {"seed": ps, "run_id": os.path.basename(out)[:-len(".sample")]}
        t0 = time.monotonic()
        try:
            wall, steps = prepare(cfg["cli"], scene, out, log)
            summ = read_yaml(out + ".summary.yaml")
            rec.update(phi=float(summ["packing_fraction"]), z=float(summ["coordination"]),
                       wall=wall if wall is not None else time.monotonic() - t0, steps=steps,
                       cpu=wall)
        except (RuntimeError, KeyError, TypeError, ValueError) as e:
            rec["failed"] = str(e)
        return v, ps, rec

    print("[accuracy] %s: %d samples to prepare or reuse (%d jobs)" % (knob.name, len(jobs_list), jobs),
          flush=True)
    out = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        for v, ps, rec in pool.map(one, jobs_list):
            out.setdefault(v, {})[ps] = rec
    return out
