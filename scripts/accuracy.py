#!/usr/bin/python3
"""The accuracy-cost map of the numerical knobs (issue #10; scripts/rhizodem accuracy).

usage: accuracy.py [--quick] [--report FILE] [--figures DIR] [-o OUT] [--jobs N]
                   [--knobs a,b,...] [--engine local|parallel] [--dry-run]
                   [--depth M] [--seeds x1,x2,...|FIRST:LAST:COUNT] [--levels N]
                   [--samples-per-level K]

For every knob (scripts/study/accuracy_knobs.py) a sweep of its levels x seed positions is
planned and run on the sweep tooling (scripts/study: spec, plan, engines, run_one; runs already
`done` are skipped, so a rerun only makes the report again); each level's ensemble is compared
with the finest level's: ⟨F⟩ and std (difference of ensemble means with its 95 % CI), the pdf's
α and β, the tip path over a short early window, and the CPU time per run, measured side by
side in this invocation. Every set knob at its default is the same scene, so their default
level is one sweep, OUT/default, run once and shared. The equilibrium criterion of sample
preparation is compared by the Φ, Z and preparation time of samples prepared per level and particle seed. Writes the report
(default OUT/ACCURACY.md), one Pareto figure per knob and OUT/accuracy.json.

--quick: the 200-disk sample (prepared once into OUT), 2.5 mm deep, 3 seeds, 3 levels per
knob. Otherwise: the reference sample, 10 mm deep, 5 seeds, every level; the estimated
core-hours are printed first (from short timing runs, as `sweep --dry-run`).
--samples-per-level K: a sample knob (contact.kn: each level is its own sample, so its packing
differs too) prepares K samples per level, from particles.seed 1 … K, and grows every seed
position in each; a level's ensemble is then its K × seeds runs, paired with the finest level's
by (particles.seed, root.seed_x), so that the samples' own spread is in the error.
Exit status: 0 the report is written, 1 a run failed (the report lists it), 2 bad usage.
"""
import argparse
import datetime
import os
import shlex
import shutil
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study import accuracy_knobs as ak  # noqa: E402
from study import guard  # noqa: E402
from study import machine  # noqa: E402
from study.cli_args import positive_int  # noqa: E402
from study import accuracy_metrics as am  # noqa: E402
from study import accuracy_report as ar  # noqa: E402
from study import accuracy_runs as arun  # noqa: E402
from study import plan as plan_mod, spec as spec_mod  # noqa: E402
from study.spec import SpecError  # noqa: E402

REPO = spec_mod.repo_root()
MODES = {
    "quick": {"sample_scene": "config/small_sample.yaml", "sample": None, "depth": 0.0025,
              "seeds": [0.3, 0.5, 0.7], "pseeds": [1, 2, 3], "tip_window_d": 0.5},
    "full": {"sample_scene": "config/reference_sample.yaml", "sample": "config/samples/reference.sample",
             "depth": 0.01, "seeds": [0.3, 0.4, 0.5, 0.6, 0.7], "pseeds": [1, 2, 3, 4, 5],
             "tip_window_d": 1.0},
}
DEFAULTS_SCENE = "config/reference_sample.yaml"  # every sample-scene key at its default


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="rhizodem accuracy", description="the accuracy-cost map")
    ap.add_argument("--quick", action="store_true", help="small sample, 2.5 mm, 3 seeds, 3 levels")
    ap.add_argument("-o", "--out", help="output directory (default runs/accuracy, with --quick "
                    "runs/accuracy_quick: the two maps' runs and samples are not each other's)")
    ap.add_argument("--report", help="the markdown report (default OUT/ACCURACY.md)")
    ap.add_argument("--figures", help="folder of the Pareto figures (default OUT/figures)")
    ap.add_argument("--jobs", type=positive_int, default=2, help="runs at a time (default %(default)s)")
    ap.add_argument("--knobs", help="comma list of knobs (default: all): " + ", ".join(ak.BY_NAME))
    ap.add_argument("--engine", choices=("local", "parallel"),
                    help="default: parallel if GNU parallel is installed, else local")
    ap.add_argument("--dry-run", action="store_true", help="print the levels and the estimate; run nothing")
    ap.add_argument("--depth", type=float, help="root.max_depth [m] (default: 2.5 mm quick, 10 mm full)")
    ap.add_argument("--seeds", help="comma list of root.seed_x values, or FIRST:LAST:COUNT evenly "
                    "spaced (default: 3 quick, 5 full)")
    ap.add_argument("--levels", type=positive_int,
                    help="keep at most N levels per knob (the finest, the default, then the coarsest)")
    ap.add_argument("--samples-per-level", type=positive_int, metavar="K",
                    help="sample knobs: K samples per level, from particles.seed 1 … K (default: one, "
                    "from the sample scene's own seed)")
    return ap.parse_args(argv)


def usage_error(msg):
    print("accuracy: error: %s" % msg, file=sys.stderr)
    return 2


def absrepo(p):
    return p if os.path.isabs(p) else os.path.join(REPO, p)


def sample_default(cfg, key):
    v = arun.scene_value(arun.read_yaml(cfg["sample_scene"]), key)
    if v is None:
        v = arun.scene_value(arun.read_yaml(absrepo(DEFAULTS_SCENE)), key)
    return float(v) if v is not None else None


def base_point(pscene, cfg):
    """Every knob's default in this build (all knobs, not only the selected ones: each is part of
    the base point the others vary about)."""
    base = {}
    for k in ak.BY_NAME.values():
        v = arun.scene_value(pscene, k.name) if k.kind == "set" else sample_default(cfg, k.name)
        if v is not None and not isinstance(v, (dict, list)):
            try:
                base[k.name] = float(v)
            except (TypeError, ValueError):
                base[k.name] = str(v)
    return base


def trim(levels, finest, default, n):
    """At most n levels: the finest, the default, then from the coarse end."""
    if not n or len(levels) <= n:
        return levels
    keep = [finest] + ([default] if default is not None and default != finest else [])
    for v in reversed(levels):
        if len(keep) >= n:
            break
        if v not in keep:
            keep.append(v)
    return [v for v in levels if v in keep]


def parse_seeds(text):
    """--seeds: '0.3,0.5,0.7', or 'FIRST:LAST:COUNT' for COUNT evenly spaced seed positions from
    FIRST to LAST (rounded to 6 decimals, so that 0.14:0.86:25 is 0.14, 0.17, … as written out).
    ValueError on anything else."""
    if ":" in text:
        first, last, count = text.split(":")
        first, last, count = float(first), float(last), int(count)
        if count < 2:
            raise ValueError(text)
        return [round(first + k * (last - first) / (count - 1), 6) for k in range(count)]
    return [float(x) for x in text.split(",")]


def main(argv):
    t_start = time.monotonic()
    a = parse_args(argv)
    try:
        knobs = ak.select(a.knobs)
    except ak.KnobError as e:
        return usage_error(str(e))
    mode = "quick" if a.quick else "full"
    cfg = dict(MODES[mode])
    if a.depth is not None:
        if not 0 < a.depth <= 1:
            return usage_error("--depth %g: allowed (0, 1] m" % a.depth)
        cfg["depth"] = a.depth
    if a.seeds:
        try:
            cfg["seeds"] = parse_seeds(a.seeds)
        except ValueError:
            return usage_error("--seeds %s: a comma list of numbers in (0, 1), or FIRST:LAST:COUNT "
                               "(COUNT ≥ 2 evenly spaced positions from FIRST to LAST)" % a.seeds)
        if not all(0 < s < 1 for s in cfg["seeds"]) or len(set(cfg["seeds"])) != len(cfg["seeds"]):
            return usage_error("--seeds %s: distinct numbers in (0, 1)" % a.seeds)
    if a.levels == 1:
        return usage_error("--levels 1: allowed: 2 or more (the finest level and at least one to "
                           "measure against it)")
    if a.samples_per_level and not any(k.kind == "sample" for k in knobs):
        return usage_error("--samples-per-level %d: only for the knobs prepared per level (%s); "
                           "--knobs has none" % (a.samples_per_level, ", ".join(
                               k.name for k in ak.BY_NAME.values() if k.kind == "sample")))
    cfg["sample_pseeds"] = list(range(1, a.samples_per_level + 1)) if a.samples_per_level else None
    engine = a.engine or ("parallel" if shutil.which("parallel") else "local")
    cli = plan_mod.default_cli()
    if not os.access(cli, os.X_OK):
        return usage_error("rhizodem_cli not found at %s (set RHIZODEM_CLI, or `scripts/rhizodem build`)" % cli)
    out = os.path.abspath(a.out or ("runs/accuracy_quick" if a.quick else "runs/accuracy"))
    report = os.path.abspath(a.report or os.path.join(out, "ACCURACY.md"))
    figdir = os.path.abspath(a.figures or os.path.join(out, "figures"))
    if a.report and not os.path.isdir(os.path.dirname(report)):
        return usage_error("--report %s: its directory does not exist" % a.report)
    if os.path.isdir(report):
        return usage_error("--report %s: a directory; allowed: the report's file name (e.g. ACCURACY.md)"
                           % (a.report or report))
    if os.path.exists(figdir) and not os.path.isdir(figdir):
        return usage_error("--figures %s: not a directory" % (a.figures or figdir))
    guard.make_dir(out)
    if not a.dry_run:
        guard.lock(out)  # one map at a time in OUT: two would run the same runs at once
    cfg["cli"] = cli
    cfg["scene"] = os.path.join(REPO, "config", "grow_default.yaml")
    cfg["sample_scene"] = absrepo(cfg["sample_scene"])
    if cfg["sample"] is None:
        cfg["sample"] = os.path.join(out, "samples", "small.sample")
        arun.prepare(cli, cfg["sample_scene"], cfg["sample"], cfg["sample"][:-len(".sample")] + ".log")
    cfg["sample"] = absrepo(cfg["sample"])
    cfg["sample_name"] = os.path.basename(cfg["sample"])[:-len(".sample")].replace(".", "_")
    pscene, psum = arun.probe(cli, cfg["scene"], cfg["sample"], out)
    auto = int(psum.get("substeps") or 0) or None
    print("[accuracy] %s mode: sample %s, depth %.3g mm, seeds %s; probe: dt %s s, %s automatic "
          "joint sub-steps, %s steps/s" % (mode, cfg["sample"], cfg["depth"] * 1e3, cfg["seeds"],
                                           psum.get("dt"), auto, psum.get("steps_per_second")), flush=True)

    plans = []
    for k in knobs:
        entry = {"knob": k}
        if k.kind == "set":
            d = arun.scene_value(pscene, k.name)
            default = float(d) if d is not None else None
            if d is None or arun.key_refusal(cli, cfg["scene"], k.name, k.levels[0] if not
                                              isinstance(k.levels[0], str) else 0):
                entry["unavailable"] = arun.key_refusal(cli, cfg["scene"], k.name, 0) or \
                    "the effective scene of this build has no key %s" % k.name
                plans.append(entry)
                print("[accuracy] %s: not available in this build (%s)" % (k.name, entry["unavailable"]))
                continue
        else:
            default = sample_default(cfg, k.name)
        levels, finest, default = ak.resolve_levels(k, a.quick, default, auto)
        levels = trim(levels, finest, default, a.levels)
        entry.update(levels=levels, finest=finest, default=default, dir=os.path.join(out, k.short))
        # A set knob's default level is the defaults' scene: its runs are the shared sweep's.
        entry["shared_default"] = k.kind == "set" and default is not None and \
            any(ak.same(v, default) for v in levels)
        own = [v for v in levels if not (entry["shared_default"] and ak.same(v, default))]
        if k.kind != "prep":
            entry["spec"], entry["sample_levels"] = arun.write_spec(
                k, own, cfg["seeds"], cfg, entry["dir"],
                cfg["sample_pseeds"] if k.kind == "sample" else None)
        plans.append(entry)
        print("[accuracy] %s: levels %s (finest %s, default %s)" % (
            k.name, ", ".join(spec_mod.fmt(v) for v in levels), spec_mod.fmt(finest),
            spec_mod.fmt(default) if default is not None else "?"), flush=True)

    base = base_point(pscene, cfg)
    problem = arun.check_base_point(out, mode, base, write=not a.dry_run)
    if problem:
        return usage_error(problem)
    cfg["base_point"] = base
    ddir = os.path.join(out, "default")
    dspec = arun.write_default_spec(cfg["seeds"], cfg, ddir) if any(
        p.get("shared_default") for p in plans) else None
    if mode == "full" or a.dry_run:
        total, missing = 0.0, []
        if dspec:
            s, m = arun.estimate_knob(dspec, ddir, cli, lambda e: "default")
            total += s
            missing += m
            print("[accuracy] estimate the defaults (shared by the set knobs): %.3g core-hours" % (s / 3600),
                  flush=True)
        for p in plans:
            if "spec" not in p:
                continue
            lv_of = (lambda e, p=p: e["overrides"].get(p["knob"].name)) if p["knob"].kind == "set" \
                else (lambda e: e["sample"])
            s, m = arun.estimate_knob(p["spec"], p["dir"], cli, lv_of)
            total += s
            missing += m
            print("[accuracy] estimate %s: %.3g core-hours" % (p["knob"].name, s / 3600), flush=True)
        print("[accuracy] estimated %.3g core-hours for the grow runs to run (%d jobs: about %.3g h of "
              "wall time)%s" % (total / 3600, a.jobs, total / 3600 / a.jobs,
                                "; no estimate for %d runs (%s)" % (len(missing), missing[0]) if missing else ""),
              flush=True)
        if a.dry_run:
            return 0

    failed_any = False
    if dspec:
        failed_any |= arun.run_sweep(dspec, ddir, cli, engine, a.jobs) > 0
    for p in plans:
        if "levels" not in p:
            continue
        k = p["knob"]
        if k.kind == "prep":
            data = arun.run_prep(k, p["levels"], cfg["pseeds"], cfg, p["dir"], a.jobs)
            rows = am.evaluate(p["levels"], p["finest"], p["default"], data, kind="prep")
            kind = "prep"
        else:
            try:
                failed_any |= arun.run_sweep(p["spec"], p["dir"], cli, engine, a.jobs) > 0
            except SpecError as e:
                print("[accuracy] %s: %s" % (k.name, e), file=sys.stderr)
                p["unavailable"] = str(e)
                continue
            raw = arun.collect(p["dir"], k, p.get("sample_levels", {}), cfg["tip_window_d"])
            if p["shared_default"]:  # replaces any default-level runs of an older layout
                raw = {lv: recs for lv, recs in raw.items() if not ak.same(lv, p["default"])}
                raw.update(arun.collect(ddir, k, {}, cfg["tip_window_d"], level=p["default"]))
            data = {}
            for lv, recs in raw.items():
                m = arun.match_level(p["levels"], lv)
                if m is not None:
                    data[m] = recs
            rows = am.evaluate(p["levels"], p["finest"], p["default"], data,
                               tip_window_d=cfg["tip_window_d"])
            kind = "grow"
        p.update(rows=rows, kind=kind, data=data)

    # The cost axis's drift: the defaults' ensemble again, after every knob (the same runs, so
    # the same results; only the machine's period differs). A saving smaller than that drift
    # does not move a default.
    gain = am.GAIN
    if dspec:
        again = os.path.join(out, "default_again")
        aspec = arun.write_default_spec(cfg["seeds"], cfg, again, name="accuracy-default-again")
        failed_any |= arun.run_sweep(aspec, again, cli, engine, a.jobs) > 0
        cfg["drift"] = arun.cost_drift(ddir, again, cfg["tip_window_d"])
        if cfg["drift"]["ratio"] is not None:
            gain = max(am.GAIN, abs(1.0 - cfg["drift"]["ratio"]))
        print("[accuracy] " + ar.drift_line(cfg["drift"], gain), flush=True)
    cfg["gain"] = gain
    choose_all(plans, gain, figdir)

    wall = time.monotonic() - t_start
    a.argv = list(argv)
    write(report, out, figdir, plans, cfg, mode, engine, a, wall, psum)
    print("[accuracy] wrote %s, %s/accuracy.json and %d figure(s) in %s (%.0f s)" % (
        report, out, sum(bool(p.get("figure")) + bool(p.get("seed_figure")) for p in plans), figdir, wall))
    return 1 if failed_any else 0


def choose_all(plans, gain, figdir):
    """Each knob's default by the rule, its sentence and its Pareto figure."""
    for p in plans:
        if "rows" not in p:
            continue
        k, rows, kind = p["knob"], p["rows"], p["kind"]
        chosen, why = am.choose_prep(rows) if kind == "prep" else am.choose(rows, gain=gain)
        p.update(chosen=chosen, why=why)
        p["sentence"] = ar.sentence(k, rows, chosen, why, kind, gain=gain)
        kept = next((r for r in rows if r["default"]), None) if k.keep else None
        p["figure"] = ar.pareto_figure(k, rows, kept or chosen,
                                       os.path.join(figdir, "pareto_%s.png" % k.short), kind)
        if kind == "grow":
            p["seed_figure"] = ar.seeds_figure(k, rows, os.path.join(figdir, "seeds_%s.png" % k.short))
        print("[accuracy] " + p["sentence"], flush=True)


def summary_table(plans):
    """One line per knob: today's default, the level the rule chose, and what it saves."""
    L = ["| knob | today's default | chosen | cost of the chosen / the default's | chosen's error | why |",
         "|---|---|---|---|---|---|"]
    whys = {"within": "cheapest level within the rule", "reference-only": "only the finest qualifies",
            "unresolved": "cheaper levels not shown as accurate", "none": "no level finished"}
    for p in plans:
        if "rows" not in p:
            continue
        k, rows, ch = p["knob"], p["rows"], p["chosen"]
        dflt = next((r for r in rows if r["default"]), None)
        key = "F" if p["kind"] == "grow" else "phi"
        ratio = "%.2f" % (ch["cost"] / dflt["cost"]) if ch and dflt and dflt.get("cost") and ch.get("cost") else "–"
        err = "–" if not ch else "0 (the finest)" if ch["reference"] else "%s %s" % (
            "⟨F⟩" if key == "F" else "Φ", ar.err_text(ch["errors"][key]))
        why = whys.get(p["why"], p["why"])
        if k.keep and dflt is not None and ch is not None and ch is not dflt:
            why += "; the default is kept (see below)"
        L.append("| %s | %s | %s | %s | %s | %s |" % (
            k.name, ar.level_text(k, dflt["value"]) if dflt else "–",
            ar.level_text(k, ch["value"]) if ch else "–", ratio, err, why))
    return L


def write(report, out, figdir, plans, cfg, mode, engine, a, wall, psum):
    # The defaults' runs appear under every set knob: count each run once.
    runs = list({r.get("dir") or id(r): r for p in plans for recs in p.get("data", {}).values()
                 for r in recs.values()}.values())
    cpu = sum(r.get("cpu") or 0 for r in runs if "failed" not in r)
    grows = len({r.get("dir") or id(r) for p in plans if p.get("kind") == "grow"
                 for recs in p["data"].values() for r in recs.values()})
    preps = sum(1 for p in plans if p.get("kind") == "prep" for recs in p["data"].values() for _ in recs)
    versions = sorted({r.get("code_version") for r in runs if r.get("code_version")})
    today = datetime.date.today().isoformat()
    # A map of some knobs only (--knobs) names them: it is not the map of every knob.
    pseeds = cfg.get("sample_pseeds")
    title = ("the map of the numerical knobs" if not getattr(a, "knobs", None) else
             "%s at %d seed positions%s" % (", ".join(p["knob"].name for p in plans if p.get("knob")),
                                            len(cfg["seeds"]), " in %d samples per level" % len(pseeds)
                                            if pseeds else ""))
    L = ["# Accuracy against cost: %s" % title, "",
         "Made by `scripts/rhizodem accuracy%s` on %s (%s, %d cores; runs %d at a time, engine %s); "
         "this invocation took %.0f s of wall time, reusing the runs already done in its output "
         "directory (the runs' own CPU time is below). Every number, figure and default below is "
         "computed by the script (`scripts/accuracy.py`, `scripts/study/accuracy_*.py`) from these "
         "runs." % (
             "".join(" " + shlex.quote(x) for x in getattr(a, "argv", [])), today, machine.cpu_model(), os.cpu_count() or 0, a.jobs, engine, wall),
         "",
         "## How big the runs were", "",
         "- mode: %s; sample `%s` (%s disks); grown %.3g mm deep (`root.max_depth`) with the scene "
         "`config/grow_default.yaml`" % (mode, os.path.relpath(cfg["sample"], REPO) if cfg["sample"].startswith(REPO)
                                         else cfg["sample"], int(psum.get("particles") or 0), cfg["depth"] * 1e3),
         "- ensemble per level: seed positions root.seed_x = %s%s"
         % (", ".join(spec_mod.fmt(s) for s in cfg["seeds"]),
            "; the preparation criterion: particles.seed = %s" % ", ".join(str(s) for s in cfg["pseeds"])
            if any(p.get("kind") == "prep" for p in plans) else ""),
         ] + (["- the knobs prepared per level (%s): %d samples per level, prepared from particles.seed "
               "= %s, every seed position grown in each: %d members per level, paired with the finest "
               "level's by (particles.seed, root.seed_x)" % (
                   ", ".join(p["knob"].name for p in plans if p.get("knob") and p["knob"].kind == "sample"),
                   len(pseeds), ", ".join(str(s) for s in pseeds), len(pseeds) * len(cfg["seeds"]))]
              if pseeds else []) + [
         "- base point: each knob is varied with every other knob at this build's default: %s" % (
             ", ".join("%s %s" % (k, spec_mod.fmt(v)) for k, v in cfg.get("base_point", {}).items())),
         "- the knobs set in the scene share one ensemble at the defaults (every knob at its default is "
         "the same scene, bit for bit): `default/` in the output directory, run once",
         "- %d grow runs and %d sample preparations in all, %.3g CPU-hours (%.0f s: the growth loops' "
         "thread CPU time and the preparations' wall time)%s" % (
             grows, preps, cpu / 3600, cpu, "; and the defaults' %d runs made again for the cost's drift"
             % len(cfg["drift"]["seeds"]) if cfg.get("drift") else ""),
         "- probe run (defaults of this build): δt %s s, %s automatic joint sub-steps, %s steps/s" % (
             psum.get("dt"), psum.get("substeps"), psum.get("steps_per_second")),
         "- code: %s" % (", ".join(versions) or "unknown"), "",
         "## How the errors are measured", "",
         "- Each level's ensemble (one run per seed position) is compared with the finest level's: the "
         "error is the difference of the ensemble means with its 95 % confidence interval, paired by seed "
         "(the same seed positions in the same sample) when both ensembles are complete, else Welch's; "
         "`*` marks an error whose CI excludes 0 (significant). ⟨F⟩ and std in ⟨m⟩g (records below the surface).",
         ] + ([
         "- %d seed positions: each paired difference is also correlated with the next seed's "
         "(`neighbour_correlation`; \"(r 0.xx)\" after an error): seeds side by side in one sample "
         "need not be independent, and where r > 0 the CI is widened by √((1 + r)/(1 − r)) (the "
         "error of the mean of a series whose neighbours correlate by r), so that close seeds do not "
         "count as more samples than they are." % len(cfg["seeds"])]
         if len(cfg["seeds"]) >= am.MIN_NEIGHBOUR_PAIRS else []) + [
         "- α, β: the pdf fit of `scripts/study/pdf_fit.py` (maximum likelihood, bootstrap over runs) of "
         "each level, against the finest level's, errors added in quadrature (95 %%: 1.96 σ); "
         "\"n/a (series too short)\" when a run has fewer than %d records below the surface." % am.MIN_PDF_RECORDS,
         "- tip path: the RMS distance between the tips of the same seed at equal grown length s = u_g t "
         "over s ≤ %.2g ⟨d⟩ (the start of growth, before the trajectories decorrelate), in ⟨d⟩, "
         "mean over the seeds ± 95 %% CI." % cfg["tip_window_d"],
         "- cost: the median over the ensemble of the growth loop's thread CPU time (`summary.yaml` "
         "cpu_seconds) less the energy budget's own CPU time (energy_seconds), the levels of a knob run "
         "side by side in this invocation on the same machine. CPU time, not wall time: the machine is "
         "shared (other runs and builds beside these), and its wall clock charges a run for its "
         "neighbours; the wall time is shown beside it. The preparations' cost is their wall time.",
         "- energy balance: every run keeps the soil's energy budget (`diagnostics.energy: 1`, "
         "docs/MODEL.md §4.5): the root's work on the disks against what they store (kinetic, "
         "gravitational, contact springs and bonds) and dissipate (damping, sliding); the residual "
         "over the root's work is the integration's error of the budget (0 for exact dynamics). "
         "The table gives it per level (mean ± 95 % CI) and its difference to the finest level's.",
         "- seeds within ±%.0f %%: of the seeds run at both levels, how many have the level's ⟨F⟩ "
         "within ±%.0f %% of the finest level's run of the same seed (`seeds_within`; reported, not "
         "ruled on): the ensembles' means can agree while single runs do not, where a root takes "
         "another path in one of them; the second figure of each knob plots the seeds one by one."
         % (100 * am.RESOLVE, 100 * am.RESOLVE),
         "- the default rule (`scripts/study/accuracy_metrics.py: choose`): each level's ⟨F⟩ and std "
         "errors (the mean and the width of the cap force's distribution) are *shown within* the "
         "tolerance when their whole 95 %% CI (|difference| + CI) lies within ±%.0f %% of the finest "
         "level's ⟨F⟩ and std (a significant but smaller error is no error worth its cost), *open* "
         "when neither is significant but one is not shown within it (these seeds cannot tell), and "
         "*bad* otherwise. The finest level always qualifies; today's default qualifies unless bad "
         "(too few seeds to tell do not move it); another level qualifies only when shown within, "
         "and only when it saves at least %.0f %% of the default's cost (the larger of %.0f %% and the "
         "cost's drift below: a smaller saving is within the noise of costs measured in different "
         "periods). The default is the cheapest level that qualifies. The energy residual, α, β and "
         "the tip path are reported, not ruled on (the residual is the budget's integration error: "
         "against the finest level it is significant wherever δt differs, however small; the tables "
         "show its size)." % (100 * am.RESOLVE, 100 * cfg.get("gain", am.GAIN), 100 * am.GAIN)]
    if cfg.get("drift"):
        L += ["- " + ar.drift_line(cfg["drift"], cfg.get("gain", am.GAIN))]
    L += [""]
    if mode == "quick":
        L += ["The quick map's scene (200 disks, 2.5 mm) is not the default run's (1500 disks, 30 mm): "
              "where it chooses a level other than today's default, the code's default stays until "
              "the full map (`scripts/rhizodem accuracy`, the reference sample, 10 mm) confirms it.", ""]
    L += ["## Defaults chosen from the map", ""] + summary_table(plans) + [""]
    for p in plans:
        if "unavailable" in p:
            L.append("- %s: not available in this build (%s)." % (p["knob"].name, p["unavailable"]))
        elif "sentence" in p:
            L.append("- " + p["sentence"])
    for p in plans:
        k = p["knob"]
        tipw = [r["errors"]["tip"].get("window_d") for r in p.get("rows", []) if "tip" in r["errors"]]
        if tipw and tipw[0] is not None and tipw[0] < cfg["tip_window_d"] - 1e-9:
            k_note = "tip path window cut to s ≤ %.2g ⟨d⟩ (the shortest run's growth)" % tipw[0]
        else:
            k_note = None
        L += ["", "## %s" % k.name, "", k.what + ("; " + k.note if k.note else "") + ".", ""]
        if "unavailable" in p:
            L.append("Not available in this build: %s" % p["unavailable"])
            continue
        if "rows" not in p:
            continue
        L += (ar.grow_table if p["kind"] == "grow" else ar.prep_table)(k, p["rows"])
        ref = next((r for r in p["rows"] if r["reference"]), None)
        if ref and p["kind"] == "grow" and ref["values"]["mean"][2]:
            m, ci, n = ref["values"]["mean"]
            L += ["", "Resolution: the finest level's ⟨F⟩ is %.3g ± %s ⟨m⟩g over %d seeds (%s of ⟨F⟩)." % (
                m, ar.num(ci, "%.2g"), n, ("%.0f %%" % (100 * ci / m)) if m and ci == ci else "–")]
        if k_note:
            L += ["", k_note + "."]
        L += ["", "![Pareto %s](%s)" % (k.name, ar.relpath(p["figure"], report))]
        if p.get("seed_figure"):
            L += ["", "![%s seed by seed](%s)" % (k.name, ar.relpath(p["seed_figure"], report))]
        L += ["", p["sentence"]]
    with open(report, "w") as f:
        f.write("\n".join(L) + "\n")
    res = {"mode": mode, "date": today, "cpu": machine.cpu_model(), "wall_seconds": wall, "config": {
        k: v for k, v in cfg.items() if k != "cli"}, "knobs": []}
    for p in plans:
        item = {"knob": p["knob"].name, "kind": p["knob"].kind}
        for key in ("unavailable", "levels", "finest", "default", "sentence", "why"):
            if key in p:
                item[key] = p[key]
        if "rows" in p:
            item["rows"] = [{k: v for k, v in r.items()} for r in p["rows"]]
            item["chosen"] = p["chosen"]["value"] if p["chosen"] else None
        res["knobs"].append(item)
    ar.write_results(os.path.join(out, "accuracy.json"), res)


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except (SpecError, ak.KnobError) as e:
        print("accuracy: error: %s" % e, file=sys.stderr)
        sys.exit(2)
    except KeyboardInterrupt:
        print("accuracy: interrupted; rerun the same command to go on (done runs are kept)", file=sys.stderr)
        sys.exit(130)
