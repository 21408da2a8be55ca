"""<F>(K_b) per sample: points over seeds and the fit <F> = F0 + (H - F0)(1 - exp(-a' K_b)).

The points are the mean and the standard deviation over the seed positions of each K_b
value. The fit weights each point by sigma_i = std/sqrt(n) (curve_fit, absolute_sigma),
with one refinement: with the 3-5 seeds of a sweep a per-point std is itself uncertain by
35-50 %, and a point whose few seeds happen to agree would dominate the fit and shrink the
error bars. So the std used is the pooled relative scatter over the seeds (the (n-1)-weighted
mean of (std/<F>)^2 over all K_b values of the curve) times that point's <F>: the run-to-run
scatter of a force is taken as proportional to the force. The parameter errors are then
scaled by sqrt(chi2/dof) where that exceeds 1 (the model or the sigmas fall short).
With fewer than 4 K_b values but a penetrometer in the same sample and gap ratio, H is fixed
at the penetrometer's and only F0 and a' are fitted (at least 3 K_b values).
Without any seed spread (every K_b value a single run) the fit is unweighted and its errors
come from the residuals' scatter.
"""
import numpy as np
from scipy.optimize import curve_fit

from study.stats import mean_std


def mean_force_model(kb, f0, h, a_prime):
    return f0 + (h - f0) * (1.0 - np.exp(-a_prime * kb))


def fit_curve(f, x, y, sigma, starts, bounds):
    """curve_fit from several starting points, the lowest chi2 kept.
    sigma None: unweighted, errors scaled by the residuals. Returns (p, cov, chi2)."""
    best = None
    for p0 in starts:
        try:
            p, cov = curve_fit(f, x, y, p0=p0, sigma=sigma, absolute_sigma=sigma is not None,
                               bounds=bounds, maxfev=20000)
        except (RuntimeError, ValueError):
            continue
        r = (y - f(x, *p)) / (sigma if sigma is not None else 1.0)
        chi2 = float(np.sum(r * r))
        if best is None or chi2 < best[2]:
            best = (p, cov, chi2)
    return best


def kb_points(runs):
    """[{kb, mean_mg, std_mg, n, runs}] over seeds, sorted by K_b, from runs with stats."""
    by_kb = {}
    for r in runs:
        kb = r.value("root.kb")
        if kb is not None:
            by_kb.setdefault(kb, []).append(r)
    pts = []
    for kb in sorted(by_kb):
        m, s, n = mean_std([r.stats["mean_mg"] for r in by_kb[kb]])
        pts.append({"kb": kb, "mean_mg": m, "std_mg": s, "n": n,
                    "runs": [r.run_id for r in by_kb[kb]]})
    sig = pooled_sigma(*(np.array([p[k] for p in pts], float) for k in ("mean_mg", "std_mg", "n"))) \
        if pts else None
    for i, p in enumerate(pts):
        p["sigma_mg"] = float(sig[i]) if sig is not None else 0.0
    return pts


def pooled_sigma(mean, std, n):
    """sigma_i = pooled relative std * <F>_i / sqrt(n_i), or None without any seed spread."""
    dof = np.maximum(n - 1, 0)
    ok = (dof > 0) & (mean != 0)
    if not np.any(ok) or not np.any(std[ok] > 0):
        return None
    rel2 = np.sum(dof[ok] * (std[ok] / mean[ok]) ** 2) / np.sum(dof[ok])
    return np.sqrt(rel2) * np.abs(mean) / np.sqrt(n)


def fit_kb(kb, mean, std, n, min_points=4, h_fixed=None):
    """Fit of the model to the points; a dict (parameters, errors, chi2) or a 'note'.
    h_fixed = (H, H_err): H fixed at the penetrometer's, F0 and a' fitted from as few as 3
    K_b values (a soil series with a few K_b per sample); H_err is the error of the
    penetrometer's mean and is not propagated into F0 and a'."""
    kb, mean, std, n = (np.asarray(v, dtype=float) for v in (kb, mean, std, n))
    out = {"points": int(len(kb))}
    what = "F0 and a' with H fixed" if h_fixed else "F0, H and a'"
    if len(kb) < min_points:
        out["note"] = "too few K_b values to fit %s (%d, need at least %d)" % (what, len(kb), min_points)
        return out
    sigma = pooled_sigma(mean, std, n)
    scale = max(float(np.median(kb)), 1e-12)
    a_starts = np.logspace(-2, 2, 9) / scale
    if h_fixed:
        model = lambda k, f0, a_prime: mean_force_model(k, f0, h_fixed[0], a_prime)  # noqa: E731
        starts, bounds = [(mean[0], a) for a in a_starts], ([-np.inf, 0.0], [np.inf, np.inf])
    else:
        model = mean_force_model
        starts = [(mean[0], mean[-1], a) for a in a_starts]
        bounds = ([-np.inf, -np.inf, 0.0], [np.inf, np.inf, np.inf])
    best = fit_curve(model, kb, mean, sigma, starts, bounds)
    if best is None:
        out["note"] = "the fit of %s did not converge" % what
        return out
    p, cov, chi2 = best
    dof = len(kb) - len(p)
    err = np.sqrt(np.diag(cov)) if np.all(np.isfinite(cov)) else np.full(len(p), np.nan)
    inflate = sigma is not None and dof > 0 and chi2 > dof
    if inflate:
        err = err * np.sqrt(chi2 / dof)
    if h_fixed:
        p, err = (p[0], h_fixed[0], p[1]), (err[0], h_fixed[1], err[1])
        out["H_fixed"] = True
    out.update(F0=float(p[0]), H=float(p[1]), a_prime=float(p[2]), F0_err=float(err[0]),
               H_err=float(err[1]), a_prime_err=float(err[2]), chi2=chi2, dof=dof,
               weighted=sigma is not None, errors_scaled=bool(inflate))
    if sigma is None:
        out["weighting"] = "unweighted (no seed spread); errors from the scatter"
    return out


def hardness(pen_runs):
    """H as mean +- std of the penetrometer runs' <F> (in <m>g), or None."""
    if not pen_runs:
        return None
    m, s, n = mean_std([r.stats["mean_mg"] for r in pen_runs])
    return {"H_mg": m, "H_std_mg": s, "n": n, "runs": [r.run_id for r in pen_runs]}


def same(a, b):
    """Equal scene values (None only equals None)."""
    return a == b if a is None or b is None else bool(np.isclose(a, b, rtol=1e-9, atol=0))


def series_key(run):
    """Runs of one <F>(K_b) curve: same sample and same group values except K_b."""
    items = tuple(sorted((str(k), v) for k, v in run.group.items()
                         if k not in ("root.kb", "sample")))
    return (run.sample, items)


def kb_study(grow_runs, pen_runs):
    """{series_key: {points, fit, H_measured, mg, mean_d}} for every curve."""
    curves = {}
    for r in grow_runs:
        curves.setdefault(series_key(r), []).append(r)
    out = {}
    for key, runs in curves.items():
        pts = kb_points(runs)
        cols = [[p[k] for p in pts] for k in ("kb", "mean_mg", "std_mg", "n")]
        fit = fit_kb(*cols)
        s = runs[0].value("root.gap_ratio")
        match = [p for p in pen_runs if p.sample == key[0] and same(p.value("root.gap_ratio"), s)]
        h = hardness(match)
        if "note" in fit and h and len(pts) >= 3:
            fit = fit_kb(*cols, min_points=3, h_fixed=(h["H_mg"], h["H_std_mg"] / np.sqrt(h["n"])))
        mgs = [r.series.mg for r in runs if r.series.mg]
        out[key] = {"points": pts, "fit": fit, "H_measured": h,
                    "mg": float(np.median(mgs)) if mgs else None,
                    "mean_d": float(np.median([r.series.mean_d for r in runs]))}
    return out
