"""PNG figures of a sweep analysis (matplotlib, Agg backend: no display needed)."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from study.collapse import collapse_model  # noqa: E402
from study.kb_fit import mean_force_model  # noqa: E402
from study.pdf_fit import fitted_pdf  # noqa: E402


def log_histogram(x, bins=40):
    """(centres, density) of x > 0 on log-spaced bins; density over all records (zeros too)."""
    pos = x[x > 0]
    if len(pos) < 2 or pos.max() <= pos.min():
        return np.array([]), np.array([])
    edges = np.logspace(np.log10(max(pos.min(), 1e-4)), np.log10(pos.max()), bins + 1)
    counts, _ = np.histogram(pos, edges)
    dens = counts / (len(x) * np.diff(edges))
    keep = counts > 0
    return np.sqrt(edges[:-1] * edges[1:])[keep], dens[keep]


def lin_histogram(x, bins=50):
    edges = np.linspace(0.0, max(x.max(), 1e-9), bins + 1)
    counts, _ = np.histogram(x[x >= 0], edges)
    dens = counts / (len(x) * np.diff(edges))
    keep = counts > 0
    return 0.5 * (edges[:-1] + edges[1:])[keep], dens[keep]


def pdf_figures(groups, out_dir):
    """groups: [(label, pooled x, fit dict)]. Writes pdf_loglog.png and pdf_loglin.png."""
    paths = []
    for name, logx in (("pdf_loglog.png", True), ("pdf_loglin.png", False)):
        fig, ax = plt.subplots(figsize=(7, 5))
        for i, (label, x, fit) in enumerate(groups):
            color = "C%d" % (i % 10)
            cx, d = log_histogram(x) if logx else lin_histogram(x)
            ax.plot(cx, d, "o", ms=3, color=color, label=label)
            if np.isfinite(fit.get("alpha", np.nan)) and np.isfinite(fit.get("beta", np.nan)):
                hi = max(x.max(), 1.5)
                xm = np.logspace(np.log10(fit["cutoff"]), np.log10(hi), 200) if logx \
                    else np.linspace(fit["cutoff"], hi, 200)
                ax.plot(xm, fitted_pdf(xm, fit), "-", lw=1, color=color)
        if logx:
            ax.set_xscale("log")
        ax.set_yscale("log")
        ax.axvline(1.0, color="0.6", lw=0.5)
        ax.set_xlabel("F / <F>")
        ax.set_ylabel("pdf")
        ax.set_title("cap-force pdf per group (points), fits on [c, 1) and [1, inf) (lines)")
        ax.legend(fontsize=6, loc="best")
        fig.tight_layout()
        paths.append(_save(fig, out_dir, name))
    return paths


def kb_figure(curves, label, out_dir):
    """curves: kb_study's result. Writes mean_force_kb.png."""
    fig, ax = plt.subplots(figsize=(7, 5))
    for i, (key, c) in enumerate(curves.items()):
        color = "C%d" % (i % 10)
        kb = np.array([p["kb"] for p in c["points"]])
        m = np.array([p["mean_mg"] for p in c["points"]])
        s = np.array([p["std_mg"] for p in c["points"]])
        ax.errorbar(kb, m, yerr=s, fmt="o", color=color, capsize=3, label=label(key))
        f = c["fit"]
        if "H" in f and np.all(kb > 0):
            km = np.logspace(np.log10(kb.min()), np.log10(kb.max()), 200)
            ax.plot(km, mean_force_model(km, f["F0"], f["H"], f["a_prime"]), "-", color=color, lw=1)
        h = c["H_measured"]
        if h is not None:
            ax.axhspan(h["H_mg"] - h["H_std_mg"], h["H_mg"] + h["H_std_mg"], color=color, alpha=0.15)
            ax.axhline(h["H_mg"], color=color, ls="--", lw=1)
    if curves and all(p["kb"] > 0 for c in curves.values() for p in c["points"]):
        ax.set_xscale("log")
    return _finish(fig, ax, out_dir, "mean_force_kb.png", "K_b [N m/rad]",
                   "<F> / <m>g  (mean +- std over seeds)",
                   "mean cap force against K_b; dashed: penetrometer H +- std")


def collapse_figure(samples, fit, out_dir):
    """Writes collapse.png: every sample's points and the fitted curve (dashed: the fit that
    carries the uncertainty of H)."""
    fig, ax = plt.subplots(figsize=(7, 5))
    for i, s in enumerate(samples):
        ax.errorbar(s["x"], s["y"], yerr=s["sigma"], fmt="o", color="C%d" % (i % 10),
                    capsize=3, label=s["name"])
    xs = np.concatenate([s["x"] for s in samples]) if samples else np.array([])
    logx = len(xs) > 0 and np.all(xs > 0)
    if "a" in fit and len(xs):
        xm = np.logspace(np.log10(xs.min()), np.log10(xs.max()), 200) if logx \
            else np.linspace(0.0, xs.max() * 1.05, 200)
        ax.plot(xm, collapse_model(xm, fit["a"], fit["F0_over_H"]), "k-", lw=1,
                label="fit: a = %.3g, F0/H = %.3g" % (fit["a"], fit["F0_over_H"]))
        w = fit.get("with_H")
        if w:
            ax.plot(xm, collapse_model(xm, w["a"], w["F0_over_H"]), "k--", lw=1,
                    label="with H's error: a = %.3g, F0/H = %.3g, p = %.2g" % (w["a"], w["F0_over_H"], w["p"]))
    if logx:
        ax.set_xscale("log")
    return _finish(fig, ax, out_dir, "collapse.png", "K_b / (H <d>)", "<F> / H", "scaling collapse")


def _finish(fig, ax, out_dir, name, xlabel, ylabel, title):
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(fontsize=6, loc="best")
    fig.tight_layout()
    return _save(fig, out_dir, name)


def _save(fig, out_dir, name):
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, name)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
