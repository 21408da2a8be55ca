#!/usr/bin/python3
"""docs/STUDY.md: the study's experiments, from the analysis of their real sweeps.

usage: study_doc.py [--doc FILE] [--keep-others] [--full-spec SPEC [--full-dir DIR]] NAME=DIR [NAME=DIR ...]

For every NAME=DIR (a sweep output directory; NAME one of pdf, kb, soil, soil_full) this runs
`scripts/analyze.py DIR --report docs/study/NAME.md --figures docs/figures/study/NAME`,
then writes the overview FILE (default docs/STUDY.md): what each sweep ran (spec, runs
done and failed, depths, seeds, K_b values, samples, code versions, core-hours measured
here) and its main numbers, all read from DIR/results.json and the run directories. With
--full-spec, the cluster-size sweep's `--dry-run` estimate is quoted too; when that sweep is
one of the NAME=DIR (soil_full), the estimate as it read before any run is made again from its
prepared samples and set against the CPU time its runs took. Nothing here
is typed in by hand: rerun this script after the sweeps to refresh the page.

--keep-others refreshes only the named experiments: the sections of the other experiments
(and the determinism section, which compares sweeps) are kept from the existing FILE as
they are, each marked with the command, date and machine that made it.
"""
import argparse
import datetime
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study import collapse, machine, report, runs_io  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TITLES = {
    "pdf": "Experiment 1: the cap-force signal and its pdf",
    "kb": "Experiment 2: ⟨F⟩(K_b) at s = 0.86 and the penetrometer's H",
    "soil": "Experiment 3: soil series and the scaling collapse",
    "soil_full": "Experiment 3 at full size: the series for a cluster, run",
}


def fail(msg):
    sys.exit("study_doc: error: " + msg)


def read_summary(run_dir):
    """(numbers, code version) of a run's summary.yaml; the version is its binary's own
    (run.yaml has the tree's at run time)."""
    try:
        with open(os.path.join(run_dir, "summary.yaml")) as f:
            text = f.read()
    except OSError:
        return {}, None
    m = re.search(r"^code_version:\s*(\S+)", text, re.M)
    values = runs_io.summary_values(text)
    stop = re.search(r"^stop_reason:\s*(\S+)", text, re.M)
    if stop:
        values["stop_reason"] = stop.group(1)
    return values, m.group(1) if m else None


def run_facts(sweep_dir):
    """Sizes of a sweep from its run directories."""
    facts = {"done": 0, "failed": 0, "missing": 0, "core_s": 0.0, "steps": 0, "versions": set(),
             "depths": set(), "seeds": set(), "kbs": set(), "samples": [], "kinds": {}, "stops": {}}
    for d in sorted(glob.glob(os.path.join(sweep_dir, "runs", "*", ""))):
        try:
            with open(os.path.join(d, "run.yaml")) as f:
                meta = yaml.safe_load(f) or {}
        except (OSError, yaml.YAMLError):
            facts["missing"] += 1
            continue
        status, _ = runs_io.read_status(d)
        facts[status] += 1
        over = meta.get("overrides") or {}
        if meta.get("sample") not in facts["samples"]:
            facts["samples"].append(meta.get("sample"))
        kind = meta.get("kind", "?")
        facts["kinds"][kind] = facts["kinds"].get(kind, 0) + 1
        for k, dest in (("root.max_depth", "depths"), ("root.seed_x", "seeds"), ("root.kb", "kbs")):
            if k in over and (k != "root.kb" or kind == "grow"):
                facts[dest].add(float(over[k]))
        if status == "done":
            nums, version = read_summary(d)
            facts["core_s"] += nums.get("cpu_seconds") or nums.get("wall_seconds") or 0.0
            facts["steps"] += int(nums.get("steps") or 0)
            facts["versions"].add(version or str(meta.get("code_version")))
            stop = facts["stops"].setdefault(nums.get("stop_reason", "?"), {})
            kb = "%g" % float(over["root.kb"]) if kind == "grow" and "root.kb" in over else kind
            stop[kb] = stop.get(kb, 0) + 1
    return facts


def stop_line(stops):
    """How the done runs ended: each stop reason's count, and for all but the most common, the
    K_b values (or kinds) of its runs."""
    if not stops:
        return []
    order = sorted(stops, key=lambda r: -sum(stops[r].values()))
    parts = []
    for i, reason in enumerate(order):
        n = sum(stops[reason].values())
        where = "" if i == 0 else " (%s)" % ", ".join(
            "%s: %d" % ("K_b = %s N m" % k if k[:1].isdigit() else k, c) for k, c in sorted(stops[reason].items()))
        parts.append("%s %d%s" % (reason, n, where))
    return ["- how the done runs stopped: " + "; ".join(parts)]


def nums(values, unit=""):
    return ", ".join("%g" % v for v in sorted(values)) + unit if values else "—"


def pm(v, e, fmt="%.3g"):
    if v is None:
        return "—"
    if e is None or e != e:
        return fmt % v
    return (fmt + " ± " + fmt) % (v, e)


def analyze(name, sweep_dir):
    report = os.path.join(REPO, "docs", "study", name + ".md")
    figs = os.path.join(REPO, "docs", "figures", "study", name)
    os.makedirs(os.path.dirname(report), exist_ok=True)
    for old in glob.glob(os.path.join(figs, "*.png")):
        os.unlink(old)
    cmd = [sys.executable, os.path.join(REPO, "scripts", "analyze.py"), sweep_dir,
           "--report", report, "--figures", figs]
    p = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True)
    sys.stderr.write(p.stdout + p.stderr)
    if p.returncode != 0:
        fail("analyze of %s failed (exit %d)" % (sweep_dir, p.returncode))
    with open(os.path.join(sweep_dir, "results.json")) as f:
        return json.load(f), os.path.relpath(report, os.path.join(REPO, "docs")), figs


def engine_of(sweep_dir):
    """How the sweep ran, from what its engine left in the directory."""
    if os.path.isdir(os.path.join(sweep_dir, "slurm")):
        return "through a Slurm job array (the one-node cluster of `scripts/rhizodem cluster up`)"
    if os.path.isfile(os.path.join(sweep_dir, "parallel.joblog")):
        return "through GNU parallel"
    return "by the local pool"


def size_lines(name, sweep_dir, facts):
    spec = os.path.join(sweep_dir, "sweep.yaml")
    with open(spec) as f:
        spec_name = (yaml.safe_load(f) or {}).get("sweep", "?")
    kinds = ", ".join("%d %s" % (n, k) for k, n in sorted(facts["kinds"].items()))
    return ["- sweep `%s` (`config/study/%s.yaml`), run into `%s` %s: %d runs (%s); %d done, %d failed, "
            "%d missing" % (spec_name, spec_name, os.path.relpath(sweep_dir, REPO), engine_of(sweep_dir),
                            sum(facts["kinds"].values()), kinds, facts["done"], facts["failed"],
                            facts["missing"]),
            "- samples: %s; depth %s mm; seed positions x/width = %s; K_b = %s N m" % (
                ", ".join(facts["samples"]), nums({1e3 * d for d in facts["depths"]}), nums(facts["seeds"]),
                nums(facts["kbs"])),
            "- %.3g steps in all, %.2f core-hours of the growth loops here; code (the binaries' versions) %s" % (
                facts["steps"], facts["core_s"] / 3600, ", ".join(sorted(facts["versions"])))] + \
        stop_line(facts["stops"])


def pdf_table(res):
    rows = ["| group | runs | zero fraction | α | β | β_pred = √((1−α)(2−α)) | verdict |", "|---|---|---|---|---|---|---|"]
    for p in res["pdf"]:
        rows.append("| %s | %d | %.2f | %s | %s | %s | %s |" % (
            p["group"], len(p["run_ids"]), p["zero_fraction"], pm(p.get("alpha"), p.get("alpha_err")),
            pm(p.get("beta"), p.get("beta_err")), pm(p.get("beta_pred"), p.get("beta_pred_err")),
            p.get("verdict", "—")))
    return rows


def kb_table(res):
    rows = ["| curve | K_b values | F0 [⟨m⟩g] | H fit [⟨m⟩g] | a′ [1/(N m)] | H penetrometer [⟨m⟩g] |",
            "|---|---|---|---|---|---|"]
    for c in res["kb"]:
        f, h = c["fit"], c["H_measured"]
        hfit = ("%s (fixed)" % pm(f["H"], None)) if f.get("H_fixed") else pm(f.get("H"), f.get("H_err"))
        rows.append("| %s | %d | %s | %s | %s | %s |" % (
            c["curve"], len(c["points"]), pm(f.get("F0"), f.get("F0_err")) if "note" not in f else f["note"],
            hfit if "note" not in f else "—", pm(f.get("a_prime"), f.get("a_prime_err")) if "note" not in f else "—",
            pm(h["H_mg"], h["H_std_mg"]) + " (%d runs)" % h["n"] if h else "—"))
    return rows


def unresolved_lines(res):
    """The curves whose rise the K_b values run do not resolve (a′'s error exceeds a′)."""
    out = []
    for c in res["kb"]:
        f = c["fit"]
        if "note" in f or not c["points"]:
            continue
        a, da = f.get("a_prime"), f.get("a_prime_err")
        if a is None or (da is not None and da <= abs(a)):
            continue
        soft = min(c["points"], key=lambda p: p["kb"])
        out.append("- %s: a′ and F0 are not resolved by these points (a′ = %s); ⟨F⟩ at the softest "
                   "K_b = %g N m is already %.0f %% of the fitted H (%.3g of %.3g ⟨m⟩g). More seeds per "
                   "point, or K_b values below the rise, would resolve them; H is measured either way."
                   % (c["curve"], pm(a, da), soft["kb"], 100 * soft["mean_mg"] / f["H"], soft["mean_mg"], f["H"]))
    return [""] + out if out else []


def collapse_lines(res):
    col = res["collapse"]
    if "note" in col:
        return ["Collapse fit not made: %s." % col["note"]]
    out = ["One fit over all samples: a = %s, F0/H = %s (χ²/dof = %.3g/%d)." % (
        pm(col["a"], col["a_err"]), pm(col["F0_over_H"], col["F0_over_H_err"]), col["chi2"], col["dof"])]
    w = col.get("with_H")
    if w:
        out += ["", "With the uncertainty of each sample's H carried (common to its points): a = %s, F0/H = %s. %s"
                % (pm(w["a"], w["a_err"]), pm(w["F0_over_H"], w["F0_over_H_err"]), collapse.verdict(col))]
    out += [""] + report.residual_table(col, "%.3g")
    return out + ["- left out: " + x for x in col.get("left_out", [])]


def step_of(sweep_dir, run_id):
    """(δt, joint sub-steps, root-contact sub-steps) of a run, from its summary.yaml."""
    try:
        with open(os.path.join(sweep_dir, "runs", run_id, "summary.yaml")) as f:
            v = runs_io.summary_values(f.read())
    except OSError:
        return None
    return (v.get("dt"), v.get("substeps"), v.get("contact_substeps", 1.0))


def shared_runs(results):
    """Runs that two sweeps both made (same kind, sample file and overrides): how many, how many
    of them ran with the same time steps (δt and sub-steps), and how many of those agree to the
    bit (runs are deterministic, whatever the engine)."""
    seen, pairs = {}, []
    for name, res in results:
        for r in res["runs"]:
            key = (r["kind"], r["sample"], tuple(sorted(r["overrides"].items())))
            r = dict(r, step=step_of(res["dir"], r["run_id"]))
            if key in seen and seen[key][0] != name:
                pairs.append((seen[key][1], r))
            seen.setdefault(key, (name, r))
    comparable = [(a, b) for a, b in pairs if a["step"] is not None and a["step"] == b["step"]]
    same = sum(all(a[k] == b[k] for k in ("records", "mean_mg", "std_mg", "max_mg"))
               for a, b in comparable)
    return len(pairs), len(comparable), same


def full_estimate(spec, out_dir):
    p = subprocess.run([sys.executable, os.path.join(REPO, "scripts", "sweep.py"), spec, "-o", out_dir,
                        "--engine", "slurm", "--dry-run"], cwd=REPO, capture_output=True, text=True)
    lines = [l for l in (p.stdout + p.stderr).splitlines() if l.startswith("[sweep]")]
    rows = {}
    for l in p.stdout.splitlines():
        f = l.split("\t")
        if len(f) == 8 and f[0].isdigit():
            over = dict(kv.split("=", 1) for kv in f[7].split(",") if "=" in kv)
            rows[f[1]] = (f[2], f[3], over, float(f[6]) if f[6] != "?" else None)
    return lines, rows


def estimate_before(spec, sweep_dir):
    """The dry run as it reads before any run: in a scratch directory holding only the sweep's
    prepared samples (and its defaults record), so that it times them instead of reading the
    finished runs."""
    with tempfile.TemporaryDirectory(prefix="rhizodem-estimate-") as tmp:
        for name in ("samples", "defaults.yaml"):
            src = os.path.join(sweep_dir, name)
            if os.path.isdir(src):
                shutil.copytree(src, os.path.join(tmp, name))
            elif os.path.isfile(src):
                shutil.copy2(src, tmp)
        lines, rows = full_estimate(spec, tmp)
    return [l.replace(tmp, os.path.relpath(sweep_dir, REPO)) for l in lines], rows


def estimate_check(rows, sweep_dir):
    """Estimated against measured core-hours of the runs done, by kind and K_b and by sample."""
    by_kb, by_sample, total = {}, {}, [0, 0.0, 0.0]
    for run_id, (kind, sample, over, est) in rows.items():
        nums_, _ = read_summary(os.path.join(sweep_dir, "runs", run_id))
        cpu = nums_.get("cpu_seconds")
        if est is None or not cpu:
            continue
        for table, key in ((by_kb, kind + (" K_b = %s N m" % over["root.kb"] if kind == "grow" and
                                           "root.kb" in over else "")), (by_sample, sample)):
            t = table.setdefault(key, [0, 0.0, 0.0])
            t[0], t[1], t[2] = t[0] + 1, t[1] + est, t[2] + cpu
        total = [total[0] + 1, total[1] + est, total[2] + cpu]
    if not total[0]:
        return ["No run of the sweep is done: nothing to compare the estimate with."]

    def table(title, t):
        out = ["| %s | runs | estimated core-h | measured core-h | measured / estimated |" % title,
               "|---|---|---|---|---|"]
        for k, (n, e, m) in sorted(t.items(), key=lambda kv: -kv[1][2]):
            out.append("| %s | %d | %.3f | %.3f | %.2f |" % (k, n, e / 3600, m / 3600, m / e))
        return out
    return ["The estimate against the CPU time the %d runs took (their growth loops' threads): %.2f "
            "core-hours estimated, %.2f measured, %.2f times the estimate." % (
                total[0], total[1] / 3600, total[2] / 3600, total[2] / total[1]), ""] + \
        table("kind", by_kb) + [""] + table("sample", by_sample)


def old_sections(doc):
    """(provenance, {title: lines}) of an existing page: its 'Made by' sentence (up to 'from
    the real sweeps') and the lines of each '## ' section."""
    try:
        with open(doc) as f:
            lines = f.read().splitlines()
    except OSError:
        fail("--keep-others: no existing page %s to keep sections from" % doc)
    made = next((l for l in lines if l.startswith("Made by ") or l.startswith("Kept from ")), "")
    made = made.split(" from the real sweeps")[0]
    sections, title = {}, None
    for l in lines:
        if l.startswith("## "):
            title = l[3:]
            sections[title] = []
        elif title is not None:
            sections[title].append(l)
    return made, sections


def kept_section(title, lines, made):
    """An old section, marked with what made it (its own mark if it has one)."""
    body = list(lines)
    while body and not body[0].strip():
        body.pop(0)
    if not (body and body[0].startswith("Kept from the page ")):
        body = ["Kept from the page %s (not refreshed with the other sections)." %
                (made[:1].lower() + made[1:]), ""] + body
    return ["## " + title, ""] + body


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sweeps", nargs="+", metavar="NAME=DIR")
    ap.add_argument("--doc", default=os.path.join(REPO, "docs", "STUDY.md"))
    ap.add_argument("--keep-others", action="store_true",
                    help="keep the other experiments' sections of the existing page")
    ap.add_argument("--full-spec", metavar="SPEC")
    ap.add_argument("--full-dir", metavar="DIR", default="/tmp/study_doc_dry",
                    help="output directory of the cluster sweep's dry run (its samples, if prepared there, "
                         "are timed)")
    a = ap.parse_args()
    parts = []
    for item in a.sweeps:
        name, _, d = item.partition("=")
        if name not in TITLES or not d:
            fail("'%s': expected NAME=DIR with NAME one of %s" % (item, ", ".join(TITLES)))
        if not os.path.isfile(os.path.join(d, "sweep.yaml")):
            fail("%s: not a sweep output directory (no sweep.yaml)" % d)
        parts.append((name, os.path.abspath(d)))
    out = ["# The study: ensembles, force statistics, ⟨F⟩(K_b) and the scaling collapse", "",
           "Made by `scripts/study_doc.py %s` on %s (%s, %d cores) from the real sweeps below; every "
           "number and figure comes from `scripts/rhizodem analyze` of their runs (per-sweep reports in "
           "[docs/study/](study/)). Forces are in units of the mean particle weight ⟨m⟩g. The pdf of "
           "x = F/⟨F⟩ is fitted by k x^−α below the mean and k e^{β(1−x)} above it (continuity of slope "
           "at the mean predicts β² = (1−α)(2−α)); ⟨F⟩(K_b) by F0 + (H − F0)(1 − e^{−a′K_b}), H being "
           "the hardness a rigid penetrometer measures; the collapse by ⟨F⟩/H = 1 − (1 − F0/H) "
           "e^{−a K_b/(H⟨d⟩)}." % (" ".join(sys.argv[1:]), datetime.date.today().isoformat(), machine.cpu_model(),
                                    os.cpu_count()), ""]
    made, old = old_sections(a.doc) if a.keep_others else ("", {})
    named = {name for name, _ in parts}
    done = []
    dirs = dict(parts)
    for name, title in TITLES.items():
        if name not in named:
            if a.keep_others and title in old:
                out += kept_section(title, old[title], made)
            continue
        d = dirs[name]
        res, report, figs = analyze(name, d)
        done.append((name, res))
        facts = run_facts(d)
        out += ["## " + TITLES[name], ""] + size_lines(name, d, facts) + \
               ["- the whole analysis: [%s](%s)" % (report, report), ""]
        if res["pdf"]:
            out += ["Force pdf fits (maximum likelihood each side of the mean, bootstrap over runs):", ""] + \
                   pdf_table(res) + [""]
        if res["kb"]:
            out += ["⟨F⟩(K_b) = F0 + (H − F0)(1 − exp(−a′K_b)), next to the penetrometer:", ""] + kb_table(res) + \
                unresolved_lines(res) + [""]
        if name in ("soil", "soil_full"):
            out += collapse_lines(res) + [""]
        for png in sorted(glob.glob(os.path.join(figs, "*.png"))):
            rel = os.path.relpath(png, os.path.dirname(a.doc))
            out.append("![%s](%s)" % (os.path.basename(png), rel))
        out.append("")
    n, comparable, same = shared_runs(done)
    det = "Determinism across sweeps and engines"
    if a.keep_others and det in old and len(named) < len(TITLES):
        out += kept_section(det, old[det], made)
    elif n:
        out += ["## Determinism across sweeps and engines", "",
                "%d runs were made by two of the sweeps above (the same sample and overrides, run by different "
                "engines and builds); %d of them ran with the same time steps (δt and sub-steps), and %d of "
                "those gave the same ⟨F⟩, std, max and record count to the last bit.%s"
                % (n, comparable, same,
                   "" if comparable == n else " The other %d were made under another time-step policy "
                   "(docs/TIME_POLICY.md), so they are other samples of the same chaotic process, not "
                   "the same run." % (n - comparable)), ""]
    if a.full_spec:
        full = os.path.abspath(a.full_dir)
        ran = any(d == full for _, d in parts)
        out += ["## For a cluster", ""]
        if ran:
            lines, rows = estimate_before(a.full_spec, full)
            out += ["`scripts/rhizodem sweep %s -o %s --engine slurm --dry-run` as it reads before any run (made again in a "
                    "scratch directory holding only the sweep's prepared samples; its timing runs on this "
                    "machine):" % (os.path.relpath(a.full_spec, REPO), os.path.relpath(full, REPO)),
                    "", "```"] + lines + ["```", ""] + estimate_check(rows, full) + [""]
        else:
            out += ["`scripts/rhizodem sweep %s -o %s --engine slurm --dry-run` here (steps per CPU second from timing runs "
                    "per sample and kind):" % (os.path.relpath(a.full_spec, REPO), os.path.relpath(full, REPO)),
                    "", "```"] + full_estimate(a.full_spec, full)[0] + ["```", ""]
    with open(a.doc + ".tmp", "w") as f:
        f.write("\n".join(re.sub(r"\s+$", "", l) for l in out) + "\n")
    os.replace(a.doc + ".tmp", a.doc)
    print("study_doc: wrote %s" % a.doc)


if __name__ == "__main__":
    main()
