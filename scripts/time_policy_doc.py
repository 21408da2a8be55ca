#!/usr/bin/python3
"""docs/TIME_POLICY.md: what the sub-stepped root (time.root_respa) gains and costs.

usage: time_policy_doc.py SWEEP_DIR [--same-dt DIR] [--kb OLD NEW] [--doc FILE] [--figure PNG]
                          [--reps R] [--depth M] [--no-timing | --reuse-timing]

SWEEP_DIR is the output of `scripts/rhizodem sweep config/study/time_policy.yaml`: the
default run with time.root_respa 0 (arm A) and 1 (arm C) at 5 seed positions each; --same-dt
DIR adds arm B, config/study/time_policy_dt.yaml (root_respa 0 at C's δt), which tells the
soil's δt and the sub-stepping apart. From them: the ensembles' <F> and std (mean over seeds,
95 % confidence interval), their differences (Welch, and paired by seed), and each run's CPU
seconds. Then, unless --no-timing, a side-by-side timing: R alternating pairs of
short runs of the default scene (seed 0.5, --depth deep), one per scheme, on this machine
now; the speed-up is the median of the pairs' CPU-second ratios. Nothing is typed in: rerun
the sweep and this script to refresh the page.
"""
import argparse
import datetime
import json
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study import machine, runs_io  # noqa: E402
from study.intervals import ci95, welch_ci95  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CLI = os.path.join(REPO, ".ws", "devel", "lib", "rhizodem", "rhizodem_cli")
SCENE = os.path.join(REPO, "config", "grow_default.yaml")
SAMPLE = os.path.join(REPO, "config", "samples", "reference.sample")
NAMES = {0: "root on the soil's step (time.root_respa 0)", 1: "root sub-stepped (time.root_respa 1)"}


def summary_of(run_dir):
    path = os.path.join(run_dir, "summary.yaml")
    with open(path) as f:
        return runs_io.summary_values(f.read())


def text_value(run_dir, key):
    """A quoted text value of summary.yaml (e.g. what limits a bound), or '?'."""
    import yaml
    try:
        with open(os.path.join(run_dir, "summary.yaml")) as f:
            v = (yaml.safe_load(f) or {}).get(key)
    except (OSError, yaml.YAMLError):
        v = None
    return str(v) if v is not None else "?"


def meristem_mass(limited_by):
    """'… (mass 0.000785398 kg)' -> '0.785 g'."""
    m = re.search(r"mass ([0-9.eE+-]+) kg", limited_by)
    return "%.3g g" % (1e3 * float(m.group(1))) if m else "?"


def load_runs(sweep_dir):
    """Per-run dicts (scheme, dt, seed, mean, std, cpu, wall, steps, substeps) of the done runs."""
    runs, problems = runs_io.discover(sweep_dir)
    for name, status, why in problems:
        print("[time_policy_doc] skipped %s (%s): %s" % (name, status, why), file=sys.stderr)
    out = []
    for r in runs:
        status, why = runs_io.read_status(r.dir)
        if status != "done":
            print("[time_policy_doc] skipped %s: %s %s" % (r.run_id, status, why), file=sys.stderr)
            continue
        s = summary_of(r.dir)
        f = np.asarray(runs_io.load_series(r).force_mg, dtype=float)
        out.append({
            # A build before the policy had no key and no sub-stepped root: 0.
            "scheme": int(s.get("root_respa", r.value("time.root_respa") or 0)),
            "seed": r.value("root.seed_x"), "mean": float(f.mean()), "std": float(f.std(ddof=1)),
            "cpu": s["cpu_seconds"], "wall": s["wall_seconds"], "steps": s["steps"],
            "dt": s["dt"], "substeps": s["substeps"],
            "contact_substeps": s.get("contact_substeps", 1), "depth": s["depth"],
            "contact_bound": s.get("contact_substep_bound"), "dt_bound": s.get("dt_bound"),
            "contact_limit": text_value(r.dir, "contact_substep_limited_by"),
            "dt_limit": text_value(r.dir, "dt_limited_by")})
    return sorted(out, key=lambda d: d["seed"])


def load(sweep_dir, same_dt_dir):
    """The arms, in order: A (respa 0, its own δt), C (respa 1) and, with same_dt_dir,
    B (respa 0 at C's δt)."""
    main = load_runs(sweep_dir)
    arms = [("A", NAMES[0], [r for r in main if r["scheme"] == 0]),
            ("C", NAMES[1], [r for r in main if r["scheme"] == 1])]
    if same_dt_dir:
        arms.insert(1, ("B", "root on the soil's step at the sub-stepped run's δt",
                        [r for r in load_runs(same_dt_dir) if r["scheme"] == 0]))
    for key, name, runs in arms:
        if len(runs) < 2:
            sys.exit("[time_policy_doc] error: arm %s (%s) needs at least 2 done runs, has %d"
                     % (key, name, len(runs)))
    return arms


def paired_ci95(a, b):
    """(mean of b − a over the seeds both have, half-width of its 95 % interval, n)."""
    by_seed = {x["seed"]: x["mean"] for x in a}
    d = [y["mean"] - by_seed[y["seed"]] for y in b if y["seed"] in by_seed]
    m, h, n = ci95(d)
    return m, h, n


def timing(reps, depth):
    """[(cpu_0, cpu_1)] of alternating short runs, one pair per rep."""
    pairs = []
    with tempfile.TemporaryDirectory(prefix="rhizodem-policy-") as tmp:
        for k in range(reps):
            pair = []
            for scheme in (0, 1):
                out = os.path.join(tmp, "r%d_%d" % (k, scheme))
                cmd = [CLI, "grow", SCENE, "--sample", SAMPLE, "-o", out, "--quiet", "--set",
                       "time.root_respa=%d,root.max_depth=%g" % (scheme, depth)]
                p = subprocess.run(cmd, capture_output=True, text=True)
                if p.returncode != 0:
                    sys.exit("[time_policy_doc] error: timing run failed (exit %d): %s"
                             % (p.returncode, (p.stderr.strip().splitlines() or ["?"])[-1]))
                pair.append(summary_of(out)["cpu_seconds"])
                print("[time_policy_doc] timing pair %d/%d, root_respa %d: %.1f CPU s"
                      % (k + 1, reps, scheme, pair[-1]), file=sys.stderr)
            pairs.append(tuple(pair))
    return pairs


def figure(arms, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    colours = ["tab:blue", "tab:green", "tab:orange"]
    for k, (key, name, runs) in enumerate(arms):
        dx = 0.008 * (k - (len(arms) - 1) / 2)
        seeds = [r["seed"] + dx for r in runs]
        c = colours[k % len(colours)]
        label = "%s: %s" % (key, name)
        a1.plot(seeds, [r["mean"] for r in runs], "o", color=c, label=label)
        m, h, _ = ci95([r["mean"] for r in runs])
        a1.axhspan(m - h, m + h, color=c, alpha=0.12)
        a1.axhline(m, color=c, lw=1)
        a2.plot(seeds, [r["cpu"] for r in runs], "s", color=c, label=label)
    a1.set_xlabel("seed position root.seed_x")
    a1.set_ylabel("<F> per run [<m>g]")
    a1.set_title("<F> per run; lines and bands: ensemble mean ± 95 % CI", fontsize=9)
    a1.legend(fontsize=7, loc="upper left")
    a2.set_xlabel("seed position root.seed_x")
    a2.set_ylabel("CPU seconds per run")
    a2.set_ylim(bottom=0)
    fig.tight_layout()
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_doc(path, fig_path, sweep_dir, same_dt_dir, arms, pairs, depth, kb_dirs=None):
    rel = os.path.relpath(fig_path, os.path.dirname(path))
    by = {key: runs for key, _, runs in arms}
    first = arms[0][2]
    src = os.path.relpath(sweep_dir, REPO) + (
        " --same-dt " + os.path.relpath(same_dt_dir, REPO) if same_dt_dir else "") + (
        " --kb " + " ".join(os.path.relpath(d, REPO) for d in kb_dirs) if kb_dirs else "")
    lines = [
        "# The time-step policy: the root's contacts on their own sub-step level",
        "",
        "Made by `scripts/time_policy_doc.py %s` from the sweeps `config/study/time_policy.yaml`%s "
        "(%s, `rhizodem_cli` Release build, %s)." % (
            src, " and `config/study/time_policy_dt.yaml`" if same_dt_dir else "", machine.cpu_model(),
            datetime.date.today().isoformat()),
        "",
        "## The policy",
        "",
        "`StepPolicy` (`src/core/time_step.cpp`) chooses δt and the sub-steps of a root run and "
        "names the stiffness and body behind each level; `grow` prints one line per level at "
        "the start, and `summary.yaml` and the bag's `run_scene` and `run_end` carry them "
        "(`root_respa`, `dt_bound`, `dt_limited_by`, `contact_substeps`, "
        "`contact_substep_bound`, `contact_substep_limited_by`, `substep_bound`, "
        "`substep_limited_by`).",
        "",
        "- `time.root_respa: 0`: the whole soil steps at the δt of the root's contacts. The "
        "lightest root body (a zero-length meristem, %s per m of thickness) makes that bound "
        "%.2f× smaller than the soil's own, set by the %s." % (
            meristem_mass(by["C"][0]["contact_limit"]),
            by["C"][0]["dt_bound"] / by["C"][0]["contact_bound"], by["C"][0]["dt_limit"]),
        "- `time.root_respa: 1` (the default): impulse RESPA in three levels "
        "(`src/core/simulation_respa.cpp`). The soil's contacts are the slow forces, kicked "
        "with δt into every disk; the root's contacts (disks, walls, itself) and its gravity "
        "take `root.contact_substeps` sub-steps (automatic: the root contacts' bound × "
        "`time.safety`) that move the root and the disks on its pair list; inside each, the "
        "joint springs take their own sub-steps. δt follows the soil alone. The meristem grows "
        "with the sub-steps, and the soil's friction springs see the listed disks' mean "
        "velocity over the step (Δx/δt). Against fine stepping over a short window "
        "(`test/test_respa.cpp`) the error falls as δt² without damping, and as δt with the "
        "joints' damping, which relaxes within a root-contact sub-step; in both it is below "
        "the error of the root on the soil's step at the same δt.",
        "",
        "## On the default run",
        "",
        "Runs of the default experiment (reference sample, 1500 disks, K_b = 1 N·m, s = 1.54, "
        "grown %.0f mm deep) at the seed positions %s, for each arm. ⟨F⟩ and std are in ⟨m⟩g, "
        "over the records with the tip below the surface; ± are 95 %% confidence intervals of "
        "the ensemble mean over seeds (Student's t)."
        % (1e3 * first[0]["depth"], ", ".join("%g" % x["seed"] for x in first)),
        "",
        "| arm | scheme | δt [s] | root-contact sub-steps | joint sub-steps | steps per run | "
        "⟨F⟩ | std | median CPU s per run |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for key, name, runs in arms:
        m, h, _ = ci95([x["mean"] for x in runs])
        sd, _, _ = ci95([x["std"] for x in runs])
        lines.append("| %s | %s | %.3g | %d | %d | %.3g | %.2f ± %.2f | %.2f | %.0f |" % (
            key, name, runs[0]["dt"], runs[0]["contact_substeps"], runs[0]["substeps"],
            np.median([x["steps"] for x in runs]), m, h, sd,
            np.median([x["cpu"] for x in runs])))
    lines += ["", "Per seed (⟨F⟩ in ⟨m⟩g / CPU seconds):", "",
              "| seed_x | " + " | ".join(key for key, _, _ in arms) + " |",
              "|---|" + "---|" * len(arms)]
    for x in first:
        cells = []
        for _, _, runs in arms:
            y = next((r for r in runs if r["seed"] == x["seed"]), None)
            cells.append("%.2f / %.0f" % (y["mean"], y["cpu"]) if y else "–")
        lines.append("| %g | %s |" % (x["seed"], " | ".join(cells)))
    lines += ["", "Differences of ⟨F⟩ (95 % intervals; paired: the same seed and sample in "
              "both arms, which start from the same state and decorrelate later):", ""]
    comparisons = [("C", "A", "the whole policy change (what the default costs)")]
    if "B" in by:
        comparisons += [("B", "A", "the soil's δt alone (2.7× larger)"),
                        ("C", "B", "sub-stepping the root at the same δt")]
    for b, a, what in comparisons:
        d, hd = welch_ci95([x["mean"] for x in by[a]], [x["mean"] for x in by[b]])
        pd, hp, n = paired_ci95(by[a], by[b])
        lines.append("- %s − %s, %s: %.2f ± %.2f ⟨m⟩g (Welch), %.2f ± %.2f ⟨m⟩g (paired, %d "
                     "seeds); relative to ⟨F⟩(%s) = %.2f: %+.0f %%." % (
                         b, a, what, d, hd, pd, hp, n, a,
                         np.mean([x["mean"] for x in by[a]]),
                         100 * d / np.mean([x["mean"] for x in by[a]])))
    lines += ["", "**The default, by the rule** (the sub-stepped scheme C stays the default unless "
              "its ⟨F⟩ differs from A's with significance, paired by seed; then B, if B does not): "
              + decision(by)]
    cpu_a = float(np.median([x["cpu"] for x in by["A"]]))
    cpu_c = float(np.median([x["cpu"] for x in by["C"]]))
    lines += ["", "- **Speed-up in the sweep.** Median CPU seconds per run %.0f (A) → %.0f (C): "
              "%.2f× (the runs ran two at a time next to other work; CPU seconds of the growth "
              "loop's thread)." % (cpu_a, cpu_c, cpu_a / cpu_c)]
    if pairs:
        ratios = [a / b for a, b in pairs]
        lines.append(
            "- **Speed-up side by side.** %d alternating pairs of the default scene at seed "
            "0.5 grown %.0f mm deep, one process at a time: CPU-second ratio A/C median %.2f× "
            "(%s)." % (len(pairs), 1e3 * depth, float(np.median(ratios)),
                       ", ".join("%.2f" % q for q in ratios)))
    lines += ["", "![<F> and CPU time per seed for each arm](%s)" % rel]
    if kb_dirs:
        lines += kb_comparison(*kb_dirs)
    lines.append("")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    print("[time_policy_doc] wrote %s and %s" % (path, fig_path), file=sys.stderr)


def kb_comparison(old_dir, new_dir):
    """Lines comparing the <F>(K_b) points and fits of two analysed sweeps of the same spec
    (results.json of `scripts/rhizodem analyze`), one per time-step scheme."""
    res = []
    for d in (old_dir, new_dir):
        path = os.path.join(d, "results.json")
        try:
            with open(path) as f:
                res.append(json.load(f)["kb"][0])
        except (OSError, ValueError, KeyError, IndexError) as e:
            sys.exit("[time_policy_doc] error: %s: no <F>(K_b) curve (%s); run "
                     "`scripts/rhizodem analyze %s` first" % (path, e, d))
    old, new = res
    schemes = []
    for d in (old_dir, new_dir):
        runs = load_runs(d)
        schemes.append("time.root_respa %d, δt %.3g s" % (runs[0]["scheme"], runs[0]["dt"]))
    lines = [
        "", "## On the study's ⟨F⟩(K_b) curve", "",
        "Experiment 2 of docs/STUDY.md (`config/study/kb_s086.yaml`: s = 0.86, 6 K_b × 5 seeds "
        "and 5 penetrometer runs, 15 mm deep) run under each scheme: `%s` (%s) and `%s` (%s), "
        "both analysed by `scripts/rhizodem analyze`. ± is the std over seeds / √n for the points "
        "and the fit's 1σ for the parameters." % (
            os.path.relpath(old_dir, REPO), schemes[0], os.path.relpath(new_dir, REPO), schemes[1]),
        "", "| K_b [N m] | ⟨F⟩, root on the soil's step | ⟨F⟩, sub-stepped | difference |",
        "|---|---|---|---|"]
    by_kb = {p["kb"]: p for p in old["points"]}
    for q in new["points"]:
        p = by_kb.get(q["kb"])
        if not p:
            continue
        e1, e2 = p["std_mg"] / np.sqrt(p["n"]), q["std_mg"] / np.sqrt(q["n"])
        lines.append("| %g | %.2f ± %.2f | %.2f ± %.2f | %+.2f ± %.2f |" % (
            q["kb"], p["mean_mg"], e1, q["mean_mg"], e2, q["mean_mg"] - p["mean_mg"],
            np.hypot(e1, e2)))
    lines += ["", "| | F0 | H (fit) | a′ [1/(N m)] | H (penetrometer) |", "|---|---|---|---|---|"]
    for name, c in (("root on the soil's step", old), ("sub-stepped", new)):
        f, h = c["fit"], c["H_measured"]
        lines.append("| %s | %.2f ± %.2f | %.2f ± %.2f | %.2f ± %.2f | %.2f ± %.2f |" % (
            name, f["F0"], f["F0_err"], f["H"], f["H_err"], f["a_prime"], f["a_prime_err"],
            h["H_mg"], h["H_std_mg"] / np.sqrt(h["n"])))
    return lines


def contact_fraction(runs):
    """The root contacts' step as a fraction of their bound: δt/contact_substeps/bound."""
    r = runs[0]
    if not r.get("contact_bound"):
        return float("nan")
    return r["dt"] / r["contact_substeps"] / r["contact_bound"]


def decision(by):
    """The sentence choosing the default scheme from the paired differences."""
    dc, hc, _ = paired_ci95(by["A"], by["C"])
    cpu = {k: float(np.median([x["cpu"] for x in v])) for k, v in by.items()}
    c_ok = abs(dc) <= hc
    text = ("C − A = %.2f ± %.2f ⟨m⟩g is %s" % (dc, hc, "not significant" if c_ok else "significant"))
    if "B" in by:
        db, hb, _ = paired_ci95(by["A"], by["B"])
        b_ok = abs(db) <= hb
        text += ", B − A = %.2f ± %.2f ⟨m⟩g %s" % (db, hb, "is not" if b_ok else "is")
        if not c_ok and b_ok:
            return (text + ": the default should be B (the root on the soil's step at the soil's "
                    "δt, %.0f CPU s per run against A's %.0f)." % (cpu["B"], cpu["A"]))
        tail = ("; B takes %.2f× C's CPU time (%.0f against %.0f CPU s per run) but runs the "
                "root contacts at %.2f × their bound, C at %.2f ×, the fraction every other force "
                "has" % (cpu["B"] / cpu["C"], cpu["B"], cpu["C"], contact_fraction(by["B"]),
                         contact_fraction(by["C"])))
    else:
        tail = ""
    if c_ok:
        return (text + ": C (time.root_respa 1) is the default, at %.2f× less CPU time than A%s."
                % (cpu["A"] / cpu["C"], tail))
    return (text + ": neither arm matches A within these ensembles; C stays the default and the "
            "difference is its accuracy cost%s." % tail)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("sweep_dir")
    ap.add_argument("--doc", default=os.path.join(REPO, "docs", "TIME_POLICY.md"))
    ap.add_argument("--figure", default=os.path.join(REPO, "docs", "figures", "time_policy.png"))
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--depth", type=float, default=0.005, help="timing runs' depth [m]")
    ap.add_argument("--no-timing", action="store_true")
    ap.add_argument("--reuse-timing", action="store_true",
                    help="the timing pairs of the last run, saved in SWEEP_DIR/timing_pairs.json")
    ap.add_argument("--same-dt", help="sweep of config/study/time_policy_dt.yaml (arm B)")
    ap.add_argument("--kb", nargs=2, metavar=("OLD", "NEW"),
                    help="two analysed sweeps of config/study/kb_s086.yaml, with time.root_respa "
                         "0 and 1: their <F>(K_b) points and fits side by side")
    a = ap.parse_args()
    if not os.path.isdir(os.path.join(a.sweep_dir, "runs")):
        sys.exit("[time_policy_doc] error: %s has no runs/ (run the sweep first)" % a.sweep_dir)
    if a.reps < 1 or not (0 < a.depth <= 0.03):
        sys.exit("[time_policy_doc] error: --reps must be >= 1 and --depth in (0, 0.03] m")
    arms = load(a.sweep_dir, a.same_dt)
    cache = os.path.join(a.sweep_dir, "timing_pairs.json")
    if a.reuse_timing:
        try:
            with open(cache) as f:
                saved = json.load(f)
            pairs, a.depth = [tuple(p) for p in saved["pairs"]], saved["depth"]
        except (OSError, ValueError, KeyError) as e:
            sys.exit("[time_policy_doc] error: --reuse-timing: cannot read %s (%s)" % (cache, e))
    elif a.no_timing:
        pairs = []
    else:
        pairs = timing(a.reps, a.depth)
        with open(cache, "w") as f:
            json.dump({"pairs": pairs, "depth": a.depth}, f)
    figure(arms, a.figure)
    write_doc(a.doc, a.figure, a.sweep_dir, a.same_dt, arms, pairs, a.depth, a.kb)


if __name__ == "__main__":
    main()
