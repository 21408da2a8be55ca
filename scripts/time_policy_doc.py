#!/usr/bin/python3
"""docs/TIME_POLICY.md: what the sub-stepped root (time.root_respa) gains and costs.

usage: time_policy_doc.py SWEEP_DIR [--doc FILE] [--figure PNG] [--reps R] [--depth M]
                          [--no-timing]

SWEEP_DIR is the output of `scripts/rhizodem sweep config/study/time_policy.yaml`: the
default run with time.root_respa 0 and 1 at 5 seed positions each. From it: the ensembles'
<F> and std (mean over seeds, 95 % confidence interval) and their difference, and each
run's CPU seconds. Then, unless --no-timing, a side-by-side timing: R alternating pairs of
short runs of the default scene (seed 0.5, --depth deep), one per scheme, on this machine
now; the speed-up is the median of the pairs' CPU-second ratios. Nothing is typed in: rerun
the sweep and this script to refresh the page.
"""
import argparse
import datetime
import os
import platform
import subprocess
import sys
import tempfile

import numpy as np
from scipy import stats as sps

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study import runs_io  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CLI = os.path.join(REPO, ".ws", "devel", "lib", "rhizodem", "rhizodem_cli")
SCENE = os.path.join(REPO, "config", "grow_default.yaml")
SAMPLE = os.path.join(REPO, "config", "samples", "reference.sample")
NAMES = {0: "root on the soil's step (time.root_respa 0)", 1: "root sub-stepped (time.root_respa 1)"}


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def summary_of(run_dir):
    path = os.path.join(run_dir, "summary.yaml")
    with open(path) as f:
        return runs_io.summary_values(f.read())


def ci95(values):
    """(mean, half-width of the 95 % interval of the mean, n)."""
    v = np.asarray(values, dtype=float)
    n = len(v)
    if n < 2:
        return float(v.mean()), float("nan"), n
    return float(v.mean()), float(sps.t.ppf(0.975, n - 1) * v.std(ddof=1) / np.sqrt(n)), n


def welch_ci95(a, b):
    """(mean(b) − mean(a), half-width of its 95 % interval) by Welch's t."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    va, vb = a.var(ddof=1) / len(a), b.var(ddof=1) / len(b)
    dof = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))
    return float(b.mean() - a.mean()), float(sps.t.ppf(0.975, dof) * np.sqrt(va + vb))


def load(sweep_dir):
    """scheme -> list of per-run dicts (seed, mean, std, cpu, wall, steps, dt, substeps)."""
    runs, problems = runs_io.discover(sweep_dir)
    for name, status, why in problems:
        print("[time_policy_doc] skipped %s (%s): %s" % (name, status, why), file=sys.stderr)
    out = {0: [], 1: []}
    for r in runs:
        status, why = runs_io.read_status(r.dir)
        if status != "done":
            print("[time_policy_doc] skipped %s: %s %s" % (r.run_id, status, why), file=sys.stderr)
            continue
        scheme = int(r.value("time.root_respa"))
        s = summary_of(r.dir)
        series = runs_io.load_series(r)
        f = np.asarray(series.force_mg, dtype=float)
        out[scheme].append({
            "seed": r.value("root.seed_x"), "mean": float(f.mean()), "std": float(f.std(ddof=1)),
            "cpu": s["cpu_seconds"], "wall": s["wall_seconds"], "steps": s["steps"],
            "dt": s["dt"], "substeps": s["substeps"], "depth": s["depth"]})
    for k in out:
        out[k].sort(key=lambda d: d["seed"])
    if not out[0] or not out[1]:
        sys.exit("[time_policy_doc] error: %s needs done runs with time.root_respa 0 and 1 "
                 "(have %d and %d)" % (sweep_dir, len(out[0]), len(out[1])))
    return out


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


def figure(data, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    for scheme, colour, dx in ((0, "tab:blue", -0.006), (1, "tab:orange", 0.006)):
        runs = data[scheme]
        seeds = [r["seed"] + dx for r in runs]
        a1.plot(seeds, [r["mean"] for r in runs], "o", color=colour, label=NAMES[scheme])
        m, h, _ = ci95([r["mean"] for r in runs])
        a1.axhspan(m - h, m + h, color=colour, alpha=0.15)
        a1.axhline(m, color=colour, lw=1)
        a2.plot(seeds, [r["cpu"] for r in runs], "s", color=colour, label=NAMES[scheme])
    a1.set_xlabel("seed position root.seed_x")
    a1.set_ylabel("<F> per run [<m>g]; bands: ensemble mean ± 95 % CI")
    a1.legend(fontsize=8)
    a2.set_xlabel("seed position root.seed_x")
    a2.set_ylabel("CPU seconds per run")
    a2.set_ylim(bottom=0)
    fig.tight_layout()
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_doc(path, fig_path, sweep_dir, data, pairs, depth):
    g, r = data[0], data[1]
    mg, hg, ng = ci95([x["mean"] for x in g])
    mr, hr, nr = ci95([x["mean"] for x in r])
    sg, _, _ = ci95([x["std"] for x in g])
    sr, _, _ = ci95([x["std"] for x in r])
    d, hd = welch_ci95([x["mean"] for x in g], [x["mean"] for x in r])
    ds, hds = welch_ci95([x["std"] for x in g], [x["std"] for x in r])
    cpu_g = float(np.median([x["cpu"] for x in g]))
    cpu_r = float(np.median([x["cpu"] for x in r]))
    rel = os.path.relpath(fig_path, os.path.dirname(path))
    lines = [
        "# The time-step policy: the root's contacts on their own sub-step level",
        "",
        "Made by `scripts/time_policy_doc.py %s` from the sweep "
        "`config/study/time_policy.yaml` (%s, %s, `rhizodem_cli` Release build, %s)."
        % (os.path.relpath(sweep_dir, REPO), cpu_model(), platform.node() and "this machine",
           datetime.date.today().isoformat()),
        "",
        "## The policy",
        "",
        "`StepPolicy` (`src/core/time_step.cpp`) chooses δt and the sub-step δt/`root.substeps` "
        "of a root run and names the stiffness and body behind each; `grow` prints both lines "
        "at the start, and `summary.yaml` and the bag's `run_scene` and `run_end` carry them "
        "(`root_respa`, `dt_bound`, `dt_limited_by`, `substep_bound`, `substep_limited_by`).",
        "",
        "- `time.root_respa: 0`: the whole soil steps at the δt of the root's contacts. The "
        "lightest root body (a zero-length meristem, 0.785 g per m of thickness, against "
        "disks of 12 g and more) makes that δt 2.7× smaller than the soil's own.",
        "- `time.root_respa: 1` (the default): impulse RESPA with two levels "
        "(`src/core/simulation_respa.cpp`). The soil's contacts are the slow forces, kicked "
        "with δt into every disk; the root's contacts (disks, walls, itself), its gravity and "
        "its joint springs are the fast forces, integrated in the sub-steps that move the root "
        "and the disks on its pair list. δt follows the soil alone; the sub-step follows the "
        "smaller of the joints' and the root contacts' bounds. The meristem grows with the "
        "sub-steps, and the soil's friction springs see the listed disks' mean velocity over "
        "the step (Δx/δt), which keeps the scheme second order (`test/test_respa.cpp`).",
        "",
        "## On the default run",
        "",
        "%d + %d runs of the default experiment (reference sample, 1500 disks, K_b = 1 N·m, "
        "s = 1.54, grown %.0f mm deep), at the seed positions %s. ⟨F⟩ and std are in ⟨m⟩g, "
        "over the records with the tip below the surface; the ± are 95 %% confidence "
        "intervals of the ensemble mean over seeds (Student's t)."
        % (ng, nr, 1e3 * g[0]["depth"], ", ".join("%.1f" % x["seed"] for x in g)),
        "",
        "| scheme | δt [s] | sub-steps | steps per run | ⟨F⟩ | std | median CPU s per run |",
        "|---|---|---|---|---|---|---|",
    ]
    for scheme, runs, m, h, s in ((0, g, mg, hg, sg), (1, r, mr, hr, sr)):
        lines.append("| %s | %.3g | %d | %.3g | %.2f ± %.2f | %.2f | %.0f |" % (
            NAMES[scheme], runs[0]["dt"], runs[0]["substeps"],
            np.median([x["steps"] for x in runs]), m, h, s,
            np.median([x["cpu"] for x in runs])))
    lines += [
        "",
        "Per seed (⟨F⟩ in ⟨m⟩g, CPU seconds):",
        "",
        "| seed_x | ⟨F⟩, respa 0 | ⟨F⟩, respa 1 | CPU s, respa 0 | CPU s, respa 1 |",
        "|---|---|---|---|---|",
    ]
    by_seed = {x["seed"]: x for x in r}
    for x in g:
        y = by_seed.get(x["seed"])
        if y:
            lines.append("| %.1f | %.2f | %.2f | %.0f | %.0f |" % (
                x["seed"], x["mean"], y["mean"], x["cpu"], y["cpu"]))
    verdict = ("within" if abs(d) <= hd else "outside")
    lines += [
        "",
        "- **Accuracy cost.** ⟨F⟩(respa 1) − ⟨F⟩(respa 0) = %.2f ± %.2f ⟨m⟩g (Welch, 95 %%): "
        "zero is %s the interval. The std differs by %.2f ± %.2f ⟨m⟩g. One run is a "
        "chaotic sample (the same seed gives another ⟨F⟩ under either scheme), so only "
        "ensembles are compared; the short-window comparison with fine stepping, where "
        "trajectories have not yet decorrelated, is `test/test_respa.cpp`."
        % (d, hd, verdict, ds, hds),
        "- **Speed-up in the sweep.** Median CPU seconds per run %.0f → %.0f: %.2f× "
        "(the runs of the sweep ran two at a time next to other work)." % (cpu_g, cpu_r,
                                                                           cpu_g / cpu_r),
    ]
    if pairs:
        ratios = [a / b for a, b in pairs]
        lines.append(
            "- **Speed-up side by side.** %d alternating pairs of the default scene at seed "
            "0.5 grown %.0f mm deep, one process at a time: CPU-second ratio median %.2f× "
            "(%s)." % (len(pairs), 1e3 * depth, float(np.median(ratios)),
                       ", ".join("%.2f" % q for q in ratios)))
    lines += ["", "![<F> and CPU time per seed for both schemes](%s)" % rel, ""]
    with open(path, "w") as f:
        f.write("\n".join(lines))
    print("[time_policy_doc] wrote %s and %s" % (path, fig_path), file=sys.stderr)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("sweep_dir")
    ap.add_argument("--doc", default=os.path.join(REPO, "docs", "TIME_POLICY.md"))
    ap.add_argument("--figure", default=os.path.join(REPO, "docs", "figures", "time_policy.png"))
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--depth", type=float, default=0.005, help="timing runs' depth [m]")
    ap.add_argument("--no-timing", action="store_true")
    a = ap.parse_args()
    if not os.path.isdir(os.path.join(a.sweep_dir, "runs")):
        sys.exit("[time_policy_doc] error: %s has no runs/ (run the sweep first)" % a.sweep_dir)
    if a.reps < 1 or not (0 < a.depth <= 0.03):
        sys.exit("[time_policy_doc] error: --reps must be >= 1 and --depth in (0, 0.03] m")
    data = load(a.sweep_dir)
    pairs = [] if a.no_timing else timing(a.reps, a.depth)
    figure(data, a.figure)
    write_doc(a.doc, a.figure, a.sweep_dir, data, pairs, a.depth)


if __name__ == "__main__":
    main()
