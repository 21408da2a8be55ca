"""Scaling collapse: <F>/H against X = K_b/(H <d>) for every sample, one fit of
<F>/H = 1 - (1 - F0/H) exp(-a X) for all of them, and each sample's residuals.

H is the penetrometer's hardness where one was measured in the sample (the model's
definition), else the plateau of the sample's own <F>(K_b) fit (said per sample).
H in newtons (per unit thickness) is H/<m>g times the sample's <m>g, so X is
dimensionless with K_b in N m and <d> in m. The points are weighted by their sigma
(kb_fit's pooled std over seeds / sqrt(n)) / H. That fit leaves out the uncertainty of H
itself, common to all points of a sample (it shows up as that sample's offset, its mean
residual). A second fit carries it: an error e = dH/H of the sample's H moves all its
points y = <F>/H together by -y e, so their covariance is diag(sigma^2) + y y^T (sigma_H/H)^2
within a sample (sigma_H: the penetrometer runs' std / sqrt(n), or the plateau's fit error),
fitted by generalized least squares; its chi^2 and p-value test the claim that all samples
lie on one curve within the errors of <F> and of H.
"""
import numpy as np
from scipy.linalg import block_diag
from scipy.optimize import curve_fit
from scipy.stats import chi2 as chi2_dist

from study.kb_fit import fit_curve

P_CONSISTENT = 0.05  # below it, the points are not one curve within their errors


def collapse_model(x, a, f0_over_h):
    return 1.0 - (1.0 - f0_over_h) * np.exp(-a * x)


def sample_points(name, kb, mean_mg, sem_mg, h_mg, mg, mean_d, h_source="", h_err_mg=None):
    """One sample's collapse coordinates (h_err_mg: the uncertainty of H, None if unknown)."""
    kb, mean_mg, sem_mg = (np.asarray(v, dtype=float) for v in (kb, mean_mg, sem_mg))
    return {"name": name, "x": kb / (h_mg * mg * mean_d), "y": mean_mg / h_mg,
            "sigma": sem_mg / h_mg, "H_mg": h_mg, "H_source": h_source, "mg": mg,
            "mean_d": mean_d, "H_rel_err": None if h_err_mg is None else float(h_err_mg) / h_mg}


def covariance(samples):
    """The points' covariance with the error of each sample's H (block diagonal)."""
    return block_diag(*(np.diag(s["sigma"] ** 2) + np.outer(s["y"], s["y"]) * (s.get("H_rel_err") or 0.0) ** 2
                        for s in samples))


def fit_with_h_errors(samples, x, y, starts):
    """The generalized least-squares fit with H's errors: a dict, or None when it is not made."""
    if not all(s.get("H_rel_err") is not None for s in samples):
        return None
    cov = covariance(samples)
    inv = np.linalg.inv(cov)
    best = None
    for p0 in starts:
        try:
            p, pc = curve_fit(collapse_model, x, y, p0=p0, sigma=cov, absolute_sigma=True,
                              bounds=([0.0, -np.inf], [np.inf, 1.0]), maxfev=20000)
        except (RuntimeError, ValueError, np.linalg.LinAlgError):
            continue
        r = y - collapse_model(x, *p)
        c2 = float(r @ inv @ r)
        if best is None or c2 < best[2]:
            best = (p, pc, c2)
    if best is None:
        return None
    p, pc, c2 = best
    err = np.sqrt(np.diag(pc)) if np.all(np.isfinite(pc)) else np.full(2, np.nan)
    dof = int(len(x) - 2)
    per, k = [], 0
    for s in samples:
        m = len(s["x"])
        r = s["y"] - collapse_model(s["x"], *p)
        per.append(float(r @ np.linalg.inv(cov[k:k + m, k:k + m]) @ r))
        k += m
    pval = float(chi2_dist.sf(c2, dof)) if dof > 0 else float("nan")
    return {"a": float(p[0]), "a_err": float(err[0]), "F0_over_H": float(p[1]),
            "F0_over_H_err": float(err[1]), "chi2": c2, "dof": dof, "p": pval,
            "consistent": bool(pval >= P_CONSISTENT), "chi2_per_sample": per}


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
    dof = int(len(x) - 2)
    out.update(a=float(p[0]), a_err=float(err[0]), F0_over_H=float(p[1]),
               F0_over_H_err=float(err[1]), chi2=chi2, dof=dof, weighted=weighted,
               p=float(chi2_dist.sf(chi2, dof)) if weighted and dof > 0 else None)
    with_h = fit_with_h_errors(samples, x, y, starts) if weighted else None
    if with_h:
        out["with_H"] = with_h
    res = []
    for s in samples:
        r = s["y"] - collapse_model(s["x"], *p)
        row = {"sample": s["name"], "points": int(len(r)), "mean_residual": float(np.mean(r)),
               "rms_residual": float(np.sqrt(np.mean(r * r))), "H_source": s["H_source"]}
        if weighted:
            row["chi2"] = float(np.sum((r / s["sigma"]) ** 2))
        if with_h:
            row["chi2_with_H"] = with_h["chi2_per_sample"][len(res)]
            row["H_rel_err"] = s["H_rel_err"]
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
            h_err = h["H_std_mg"] / np.sqrt(h["n"]) if h["n"] > 1 else None
        elif "H" in c["fit"]:
            h_mg, src = c["fit"]["H"], "plateau of the <F>(K_b) fit"
            h_err = c["fit"].get("H_err")
        else:
            notes.append("%s: no penetrometer run and no <F>(K_b) fit, so no H" % name)
            continue
        if not c["mg"] or not h_mg or h_mg <= 0:
            notes.append("%s: H or <m>g unknown or not positive" % name)
            continue
        pts = c["points"]
        samples.append(sample_points(
            name, [p["kb"] for p in pts], [p["mean_mg"] for p in pts],
            [p["sigma_mg"] for p in pts], h_mg, c["mg"], c["mean_d"], src,
            h_err if h_err is not None and np.isfinite(h_err) else None))
    return samples, notes


def verdict(col):
    """The claim that all samples lie on one curve, judged by the fit with H's errors: one
    sentence, or None when that fit was not made."""
    w = col.get("with_H")
    if not w:
        return None
    head = "χ²/dof = %.3g/%d, p = %.2g" % (w["chi2"], w["dof"], w["p"])
    if w["consistent"]:
        return ("With the uncertainty of H, the points are consistent with one curve (%s, at least %g)."
                % (head, P_CONSISTENT))
    worst = sorted(col["residuals"], key=lambda r: -r["chi2_with_H"])[:3]
    return ("Even with the uncertainty of H, the points are not one curve within their errors (%s, "
            "below %g; each point's σ is itself estimated from its seeds); the largest parts of χ²: %s." % (
                head, P_CONSISTENT, ", ".join("%s %.3g" % (r["sample"], r["chi2_with_H"]) for r in worst)))
