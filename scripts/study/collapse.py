"""Scaling collapse: <F>/H against X = K_b/(H <d>) for every sample, one fit of
<F>/H = 1 - (1 - F0/H) exp(-a X) for all of them, and each sample's residuals.

H is the penetrometer's hardness where one was measured in the sample (the model's
definition), else the plateau of the sample's own <F>(K_b) fit (said per sample).
H in newtons (per unit thickness) is H/<m>g times the sample's <m>g, so X is
dimensionless with K_b in N m and <d> in m. The points are weighted by their sigma
(kb_fit's pooled std over seeds / sqrt(n)) / H; the uncertainty of H itself, common to
all points of a sample, is not propagated into the weights (it shows up as that sample's
offset, i.e. its mean residual).
"""
import numpy as np

from study.kb_fit import fit_curve


def collapse_model(x, a, f0_over_h):
    return 1.0 - (1.0 - f0_over_h) * np.exp(-a * x)


def sample_points(name, kb, mean_mg, sem_mg, h_mg, mg, mean_d, h_source=""):
    """One sample's collapse coordinates."""
    kb, mean_mg, sem_mg = (np.asarray(v, dtype=float) for v in (kb, mean_mg, sem_mg))
    return {"name": name, "x": kb / (h_mg * mg * mean_d), "y": mean_mg / h_mg,
            "sigma": sem_mg / h_mg, "H_mg": h_mg, "H_source": h_source, "mg": mg,
            "mean_d": mean_d}


def fit_collapse(samples, min_points=3):
    """One (a, F0/H) for all samples; a dict with the parameters, errors and per-sample residuals."""
    out = {"samples": [s["name"] for s in samples]}
    if not samples:
        out["note"] = "no sample with both <F>(K_b) points and a hardness H"
        return out
    x = np.concatenate([s["x"] for s in samples])
    y = np.concatenate([s["y"] for s in samples])
    sig = np.concatenate([s["sigma"] for s in samples])
    out["points"] = int(len(x))
    if len(x) < min_points:
        out["note"] = "too few points for the collapse fit (%d, need at least %d)" % (len(x), min_points)
        return out
    weighted = bool(np.all(sig > 0))
    sigma = sig if weighted else None
    scale = max(float(np.median(x)), 1e-12)
    starts = [(a / scale, max(min(y.min(), 0.99), -1.0)) for a in np.logspace(-2, 2, 9)]
    best = fit_curve(collapse_model, x, y, sigma, starts, ([0.0, -np.inf], [np.inf, 1.0]))
    if best is None:
        out["note"] = "the collapse fit did not converge"
        return out
    p, cov, chi2 = best
    err = np.sqrt(np.diag(cov)) if np.all(np.isfinite(cov)) else np.full(2, np.nan)
    out.update(a=float(p[0]), a_err=float(err[0]), F0_over_H=float(p[1]),
               F0_over_H_err=float(err[1]), chi2=chi2, dof=int(len(x) - 2), weighted=weighted)
    res = []
    for s in samples:
        r = s["y"] - collapse_model(s["x"], *p)
        row = {"sample": s["name"], "points": int(len(r)), "mean_residual": float(np.mean(r)),
               "rms_residual": float(np.sqrt(np.mean(r * r))), "H_source": s["H_source"]}
        if weighted:
            row["chi2"] = float(np.sum((r / s["sigma"]) ** 2))
        res.append(row)
    out["residuals"] = res
    return out


def collapse_study(kb_curves, label):
    """Collapse samples from kb_study's curves: (samples, notes on the ones left out)."""
    samples, notes = [], []
    for key, c in kb_curves.items():
        name = label(key)
        h = c["H_measured"]
        if h is not None:
            h_mg, src = h["H_mg"], "penetrometer (%d runs)" % h["n"]
        elif "H" in c["fit"]:
            h_mg, src = c["fit"]["H"], "plateau of the <F>(K_b) fit"
        else:
            notes.append("%s: no penetrometer run and no <F>(K_b) fit, so no H" % name)
            continue
        if not c["mg"] or not h_mg or h_mg <= 0:
            notes.append("%s: H or <m>g unknown or not positive" % name)
            continue
        pts = c["points"]
        samples.append(sample_points(
            name, [p["kb"] for p in pts], [p["mean_mg"] for p in pts],
            [p["sigma_mg"] for p in pts], h_mg, c["mg"], c["mean_d"], src))
    return samples, notes
