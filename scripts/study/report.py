"""The markdown report and results.json of a sweep analysis."""
import json
import math
import os

import numpy as np

from study import collapse
from study.pdf_fit import SINGLE_RUN_BLOCKS


def pm(v, e, fmt="%.4g"):
    """'v +- e', or 'v' without an error, or '–' without a value."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "–"
    if e is None or (isinstance(e, float) and not math.isfinite(e)):
        return fmt % v
    return (fmt + " ± " + fmt) % (v, e)


def runs_table(runs):
    lines = ["| run | kind | sample | group | records | ⟨F⟩ | std | max | zero fraction | source |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in runs:
        s = r.stats
        grp = ", ".join("%s=%s" % (k, v) for k, v in sorted(r.group.items())) or "–"
        lines.append("| %s | %s | %s | %s | %d | %.4g | %.4g | %.4g | %.4f | %s |" % (
            r.run_id, r.kind, r.sample, grp, s["records"], s["mean_mg"], s["std_mg"],
            s["max_mg"], s["zero_fraction"], os.path.basename(r.series.source)))
    return lines


def bad_section(bad):
    if not bad:
        return ["Every run finished and was read."]
    lines = ["%d run(s) left out of the analysis:" % len(bad), "",
             "| run | status | what is wrong |", "|---|---|---|"]
    for run_id, status, why in bad:
        lines.append("| %s | %s | %s |" % (run_id, status, why.replace("|", "\\|")))
    return lines


def pdf_section(pdfs, figs):
    lines = ["F/⟨F⟩ pooled over the runs of each group (each run normalized by its own ⟨F⟩). "
             "Maximum likelihood on the truncated distributions: the power law on "
             "[c, 1), the exponential on [1, ∞); records below the cutoff c (F = 0 among them) "
             "are left out of the fit and counted. Errors: bootstrap over runs (a group of one "
             "run: over %d contiguous blocks of it, which leaves out the run-to-run spread). "
             "β_pred = √((1−α)(2−α)); z = (β − β_pred)/σ of the difference over the bootstrap; p: "
             "two-sided, Student's t with (runs − 1) degrees of freedom (blocks − 1 for one run; "
             "few give uncertain error bars); verdict: consistent p > 0.0455 (2σ), marginal down "
             "to 0.0027 (3σ), else inconsistent (undecided with fewer than 3 runs). Grow runs "
             "only." % SINGLE_RUN_BLOCKS, "",
             "| group | runs | records | zero fraction | below c | α | β | β_pred | z | p | verdict |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    notes = []
    for p in pdfs:
        lines.append("| %s | %d | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            p["group"], p["runs"], p.get("records", 0), pm(p.get("zero_fraction"), None, "%.4f"),
            pm(p.get("below_cutoff_fraction"), None, "%.4f"), pm(p.get("alpha"), p.get("alpha_err")),
            pm(p.get("beta"), p.get("beta_err")), pm(p.get("beta_pred"), p.get("beta_pred_err")),
            pm(p.get("z"), None, "%.2f"), pm(p.get("p_value"), None, "%.2g"), p.get("verdict", "–")))
        if p.get("note"):
            notes.append("- %s: %s" % (p["group"], p["note"]))
        if p.get("resampled", "runs") != "runs":
            notes.append("- %s: errors from %s (one run: no run-to-run spread)" % (p["group"], p["resampled"]))
    return lines + ([""] + notes if notes else []) + [""] + figs


def kb_section(kbs, figs):
    lines = ["⟨F⟩ in ⟨m⟩g, mean ± std over the seed positions. The fit weights the points by the "
             "pooled relative scatter over seeds × ⟨F⟩/√n (a 3–5 seed std is too noisy to weight "
             "with on its own).", ""]
    for c in kbs:
        f, h = c["fit"], c["H_measured"]
        lines += ["### %s" % c["curve"], "", "| K_b [N m] | seeds | ⟨F⟩ ± std over seeds |", "|---|---|---|"]
        lines += ["| %.4g | %d | %s |" % (p["kb"], p["n"], pm(p["mean_mg"], p["std_mg"])) for p in c["points"]]
        lines.append("")
        if "note" in f:
            lines.append("Fit of ⟨F⟩ = F0 + (H − F0)(1 − exp(−a′K_b)) not made: %s." % f["note"])
        else:
            lines.append("Fit of ⟨F⟩ = F0 + (H − F0)(1 − exp(−a′K_b)): F0 = %s, H = %s ⟨m⟩g%s, "
                         "a′ = %s /(N m), χ²/dof = %.3g/%d%s." % (
                             pm(f["F0"], f["F0_err"]), pm(f["H"], f["H_err"]),
                             " (fixed at the penetrometer's)" if f.get("H_fixed") else "",
                             pm(f["a_prime"], f["a_prime_err"]), f["chi2"], f["dof"],
                             (" (" + f["weighting"] + ")") if not f["weighted"] else
                             (" (errors scaled by √(χ²/dof))" if f["errors_scaled"] else "")))
        lines.append("Penetrometer H in this sample and gap ratio: %s." % (
            ("%s ⟨m⟩g over %d runs" % (pm(h["H_mg"], h["H_std_mg"]), h["n"]) if h["n"] > 1 else
             "%.4g ⟨m⟩g (one run: no spread)" % h["H_mg"]) if h else "no penetrometer run"))
        lines.append("")
    return (lines if kbs else ["No grow run with a K_b value."]) + figs


def residual_table(col, fmt="%.4g"):
    """The collapse's table of each sample's residuals (`fmt`: the residuals' digits)."""
    lines = ["| sample | H from | σ_H/H | points | mean residual | rms residual | χ² | χ² with H's error |",
             "|---|---|---|---|---|---|---|---|"]
    for r in col.get("residuals", []):
        lines.append("| %s | %s | %s | %d | %s | %s | %s | %s |" % (
            r["sample"], r["H_source"], pm(r.get("H_rel_err"), None, "%.2g"), r["points"],
            fmt % r["mean_residual"], fmt % r["rms_residual"], pm(r.get("chi2"), None, "%.3g"),
            pm(r.get("chi2_with_H"), None, "%.3g")))
    return lines


def collapse_section(col, figs):
    lines = []
    if "note" in col:
        lines.append("Collapse fit not made: %s." % col["note"])
    else:
        lines += ["One fit of ⟨F⟩/H = 1 − (1 − F0/H) exp(−a K_b/(H⟨d⟩)) over %d points of %d sample(s): "
                  "a = %s, F0/H = %s, χ²/dof = %.3g/%d%s." % (
                      col["points"], len(col["samples"]), pm(col["a"], col["a_err"]),
                      pm(col["F0_over_H"], col["F0_over_H_err"]), col["chi2"], col["dof"],
                      "" if col["weighted"] else " (unweighted)"), "",
                  ] + residual_table(col)
        w = col.get("with_H")
        if w:
            lines += ["", "The same fit with the uncertainty of each sample's H (common to its points: "
                      "their covariance diag(σ²) + y yᵀ (σ_H/H)²): a = %s, F0/H = %s. %s" % (
                          pm(w["a"], w["a_err"]), pm(w["F0_over_H"], w["F0_over_H_err"]), collapse.verdict(col))]
    lines += ["- left out: %s" % n for n in col.get("left_out", [])]
    return lines + [""] + figs


def figure_links(paths, report_path):
    base = os.path.dirname(os.path.abspath(report_path))
    return ["![%s](%s)" % (os.path.basename(p), os.path.relpath(p, base)) for p in paths]


def write_report(path, sweep_dir, runs, bad, pdfs, kbs, col, figs):
    """figs: {'pdf': [...], 'kb': [...], 'collapse': [...]} paths of the PNGs."""
    link = lambda k: figure_links(figs.get(k, []), path)
    lines = ["# Sweep analysis: %s" % os.path.relpath(os.path.abspath(sweep_dir)), "",
             "%d run(s) analysed, %d left out. Forces in ⟨m⟩g (mean particle weight); "
             "statistics over the records below the surface (depth > 0)." % (len(runs), len(bad)), "",
             "## Runs", ""] + (runs_table(runs) if runs else ["No usable run."]) + [
             "", "## Failed, missing or unreadable runs", ""] + bad_section(bad) + [
             "", "## Force pdf", ""] + pdf_section(pdfs, link("pdf")) + [
             "", "## Mean force against K_b", ""] + kb_section(kbs, link("kb")) + [
             "", "## Scaling collapse", ""] + collapse_section(col, link("collapse")) + [""]
    with open(path, "w") as f:
        f.write("\n".join(lines))


def plain(v):
    """JSON-safe copy: numpy scalars to Python, NaN/inf to None, tuples to lists."""
    if isinstance(v, dict):
        return {str(k): plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [plain(x) for x in v]
    if isinstance(v, np.ndarray):
        return plain(v.tolist())
    if isinstance(v, (np.floating, float)):
        return float(v) if math.isfinite(v) else None
    if isinstance(v, np.integer):
        return int(v)
    return v


def write_results(path, results):
    with open(path, "w") as f:
        json.dump(plain(results), f, indent=1, allow_nan=False)
        f.write("\n")
