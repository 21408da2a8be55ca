"""Errors of a knob's levels against its finest level, with 95 % confidence intervals.

An ensemble is one value per seed position (runs of one level that differ only by
root.seed_x, or samples that differ only by particles.seed). The error of a level is the
difference of its ensemble mean and the finest level's, with the 95 % CI of that difference:
  paired (the default when both ensembles have the same seeds): d_i = a_i - b_i per seed,
    mean(d) ± t_{0.975, n-1} sd(d)/√n;
  Welch otherwise: mean(a) - mean(b) ± t_{0.975, ν} √(s_a²/n_a + s_b²/n_b), ν from
    Welch–Satterthwaite.
It is significant when the CI does not contain 0.

The tip path: the RMS distance between the tips of two runs of the same seed over a short
early window, with the tips compared at the same grown length s = u_g t (equal time when
u_g is the same), in ⟨d⟩.
"""
import math

import numpy as np
from scipy.stats import t as student_t

CONF = 0.95


def t_quantile(dof):
    return float(student_t.ppf(0.5 + CONF / 2, dof))


def mean_ci(values):
    """(mean, CI half-width, n) of an ensemble; the half-width is nan for n < 2."""
    v = np.asarray([x for x in values if x is not None and math.isfinite(x)], dtype=float)
    n = len(v)
    if n == 0:
        return float("nan"), float("nan"), 0
    if n < 2:
        return float(v[0]), float("nan"), 1
    return float(v.mean()), t_quantile(n - 1) * float(v.std(ddof=1)) / math.sqrt(n), n


def welch(a, b):
    """(mean(a) - mean(b), CI half-width, dof) of the difference of two ensemble means."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    na, nb = len(a), len(b)
    diff = float(a.mean() - b.mean())
    if na < 2 or nb < 2:
        return diff, float("nan"), float("nan")
    va, vb = a.var(ddof=1) / na, b.var(ddof=1) / nb
    se2 = va + vb
    if se2 == 0:
        return diff, 0.0, float(na + nb - 2)
    dof = se2 ** 2 / (va ** 2 / (na - 1) + vb ** 2 / (nb - 1))
    return diff, t_quantile(dof) * math.sqrt(se2), float(dof)


def paired(a, b):
    """(mean(a - b), CI half-width, dof) for ensembles paired member by member."""
    d = np.asarray(a, float) - np.asarray(b, float)
    n = len(d)
    if n < 2:
        return float(d.mean()) if n else float("nan"), float("nan"), float("nan")
    return float(d.mean()), t_quantile(n - 1) * float(d.std(ddof=1)) / math.sqrt(n), float(n - 1)


def difference(level, ref):
    """The error of a level's ensemble against the reference's: dict with diff, ci, dof, method,
    significant. level, ref: seed -> value (None/nan values are left out)."""
    lv = {k: v for k, v in level.items() if v is not None and math.isfinite(v)}
    rf = {k: v for k, v in ref.items() if v is not None and math.isfinite(v)}
    if not lv or not rf:
        return {"diff": float("nan"), "ci": float("nan"), "dof": float("nan"), "method": "none",
                "significant": None, "n": (len(lv), len(rf))}
    neighbour_r, sd = None, float("nan")
    if sorted(lv) == sorted(rf) and len(lv) >= 2:
        keys = sorted(lv)
        diff, ci, dof = paired([lv[k] for k in keys], [rf[k] for k in keys])
        method = "paired"
        d = np.array([lv[k] - rf[k] for k in keys])
        neighbour_r = neighbour_correlation(d)
        widen = 1.0
        if neighbour_r is not None and neighbour_r > 0:
            widen = math.sqrt((1 + neighbour_r) / (1 - neighbour_r)) if neighbour_r < 1 else math.inf
        ci *= widen
        # the spread of one member's difference that the CI stands for (the widening included)
        sd = float(d.std(ddof=1)) * widen
    else:
        diff, ci, dof = welch(list(lv.values()), list(rf.values()))
        method = "welch"
    sig = None if not math.isfinite(ci) else bool(abs(diff) > ci)
    return {"diff": diff, "ci": ci, "dof": dof, "method": method, "significant": sig,
            "n": (len(lv), len(rf)), "neighbour_r": neighbour_r, "sd": sd}


MIN_NEIGHBOUR_PAIRS = 8  # ensembles this large (and larger) are checked for neighbours' correlation


def neighbour_correlation(d):
    """The correlation of each paired difference with the next one's, the members in seed order
    (seed positions side by side in one sample: a root a grain from another meets much the same
    disks), or None for fewer than MIN_NEIGHBOUR_PAIRS members or no spread. Where it is
    positive, difference() widens the paired CI by sqrt((1 + r) / (1 - r)), the ratio of the
    mean's error to the independent members' for a series whose neighbours correlate by r (a
    first-order autoregressive one), so that seeds set close together do not count as more
    independent samples than they are; a negative r leaves the CI as it is."""
    d = np.asarray(d, float)
    if len(d) < MIN_NEIGHBOUR_PAIRS:
        return None
    c = d - d.mean()
    den = float(np.dot(c, c))
    if den <= 0:
        return None
    return float(np.dot(c[:-1], c[1:]) / den)


def tip_rms(s_a, xy_a, s_b, xy_b, window, points=200):
    """RMS distance between two tip paths over grown length [0, window], both interpolated at
    `points` equally spaced s. s_*: grown length of each record; xy_*: (n, 2) tip positions.
    nan when either path does not reach the window's end."""
    s_a, s_b = np.asarray(s_a, float), np.asarray(s_b, float)
    xy_a, xy_b = np.asarray(xy_a, float), np.asarray(xy_b, float)
    if len(s_a) < 2 or len(s_b) < 2 or s_a[-1] < window or s_b[-1] < window:
        return float("nan")
    s = np.linspace(max(s_a[0], s_b[0]), window, points)
    dx = np.interp(s, s_a, xy_a[:, 0]) - np.interp(s, s_b, xy_b[:, 0])
    dy = np.interp(s, s_a, xy_a[:, 1]) - np.interp(s, s_b, xy_b[:, 1])
    return float(np.sqrt(np.mean(dx * dx + dy * dy)))


def pdf_error(fit, ref_fit, name):
    """(diff, CI half-width) of alpha or beta against the reference's fit, from the two bootstrap
    errors (independent runs: the errors add in quadrature); None when a fit has no error bar."""
    if not fit or not ref_fit:
        return None
    v, e = fit.get(name), fit.get(name + "_err")
    rv, re = ref_fit.get(name), ref_fit.get(name + "_err")
    if any(x is None or not math.isfinite(x) for x in (v, e, rv, re)):
        return None
    ci = 1.96 * math.sqrt(e * e + re * re)
    return {"diff": v - rv, "ci": ci, "significant": bool(abs(v - rv) > ci)}


RESOLVE = 0.10  # a level may replace the default only where its errors' whole 95 % CIs lie
                # within ±10 % of the finest level's ⟨F⟩ and std (shown as accurate, not
                # merely not shown inaccurate)
GAIN = 0.10     # and only when it saves at least 10 % of the default's cost (the cost's noise
                # between levels run side by side on a shared machine is a few per cent;
                # scripts/accuracy.py raises it to the measured drift between periods)


def shown_within(e, scale, resolve=RESOLVE):
    """Whether the error's whole 95 % CI, |diff| + ci, lies within ±resolve·|scale| (the error
    is shown to be that small, significant or not); None when that cannot be said (no scale,
    no CI)."""
    if resolve is None or not scale or not e or e.get("ci") is None or e.get("diff") is None:
        return None
    if not (math.isfinite(e["ci"]) and math.isfinite(e["diff"]) and math.isfinite(scale)):
        return None
    return abs(e["diff"]) + abs(e["ci"]) <= resolve * abs(scale)


def seeds_within(level, ref, resolve=RESOLVE):
    """(k, n): of the n seeds with a finite ⟨F⟩ at both levels, k have the level's ⟨F⟩ within
    `resolve` times the finest level's ⟨F⟩ of the same seed. An ensemble mean can agree while
    single runs do not (a root that takes another path in one of them)."""
    both = [k for k in level if k in ref and level[k] is not None and ref[k] is not None
            and math.isfinite(level[k]) and math.isfinite(ref[k])]
    return (sum(1 for k in both if abs(level[k] - ref[k]) <= resolve * abs(ref[k])), len(both))


def verdict(lv, ref, keys, resolve=RESOLVE):
    """'ok' (every error in `keys` shown within the tolerance, or not significant where no
    tolerance can be applied), 'open' (no error significant beyond it, but one not shown within
    it) or 'bad' (an error significant and not shown within the tolerance). The tolerance of an
    error is `resolve` times the reference's value of that quantity (⟨F⟩, std)."""
    out = "ok"
    for n, key in enumerate(keys):
        e = lv.get("errors", {}).get(key)
        if not e:
            if n == 0:
                return "bad"  # no primary error: not a candidate
            continue
        scale = ((ref or {}).get("values", {}).get("mean" if key == "F" else key) or (None,))[0]
        within = shown_within(e, scale, resolve)
        notsig = e.get("significant") is False
        if within:
            continue
        if not notsig:
            return "bad"
        if within is False:
            out = "open"
    return out


def seeds_needed(lv, ref, keys=("F", "std"), resolve=RESOLVE):
    """How many paired seeds would show an 'open' level within the tolerance if its differences
    kept the mean and spread these seeds gave: the smallest n with |diff| + 1.96 sd / sqrt(n)
    within `resolve` times the finest level's value, the largest over `keys`; math.inf when a
    difference is already at or beyond the tolerance (no number of seeds like these would show
    it within); None when an error has no paired spread (unpaired ensembles) or no scale."""
    need = 0
    for key in keys:
        e = lv.get("errors", {}).get(key)
        scale = ((ref or {}).get("values", {}).get("mean" if key == "F" else key) or (None,))[0]
        if not e or scale is None or not math.isfinite(e.get("sd", float("nan"))):
            return None
        room = resolve * abs(scale) - abs(e["diff"])
        if room <= 0:
            return math.inf
        need = max(need, math.ceil((1.96 * e["sd"] / room) ** 2))
    return need


def choose(levels, error_key="F", resolve=RESOLVE, gain=GAIN, also=("std",)):
    """The default rule. Each level gets a verdict (verdict(): its ⟨F⟩ error and the errors in
    `also`, the std of the cap force, the pdf's width that ⟨F⟩ alone does not see): 'ok' when
    every error's whole 95 % CI lies within `resolve` times the finest level's value (shown that
    accurate; a significant but smaller error is then no error worth its cost), 'open' when none
    is significant but one is not shown within it (an ensemble too small to tell), 'bad'
    otherwise. The finest level always qualifies; today's default qualifies unless 'bad' (an
    ensemble too small to tell does not move it); another level qualifies only when 'ok' and
    when it costs at most (1 - gain) times the default (a saving within the cost's noise does
    not move it either). Without a reference value (no 'values') a tolerance cannot be applied
    and 'not significant' decides. Each level dict gets 'rule' (its verdict). levels: dicts
    with 'value', 'cost' (median s/run, None when no run finished), 'reference' and 'default'
    (bools), 'values' ({'mean': (m, ci, n), 'std': ...}) and 'errors' (difference() dicts).
    Returns (level dict or None, why): why is 'within', 'reference-only', 'unresolved' (a
    cheaper level was 'open', so today's default or a dearer level stays) or 'none'."""
    ref = next((lv for lv in levels if lv.get("reference")), None)
    keys = (error_key,) + tuple(also)
    ok, unresolved = [], []
    for lv in levels:
        if lv.get("cost") is None:
            continue
        if lv.get("reference"):
            lv["rule"] = "ok"
            ok.append(lv)
            continue
        lv["rule"] = verdict(lv, ref, keys, resolve)
        if lv["rule"] == "ok" or (lv["rule"] == "open" and lv.get("default")):
            ok.append(lv)
        elif lv["rule"] == "open":
            unresolved.append(lv)
    if not ok:
        return None, "none"
    dflt = next((lv for lv in ok if lv.get("default")), None)
    if dflt is not None and dflt.get("cost"):
        ok = [lv for lv in ok if lv is dflt or lv["cost"] <= (1 - gain) * dflt["cost"]]
        unresolved = [lv for lv in unresolved if lv["cost"] <= (1 - gain) * dflt["cost"]]
    best = min(ok, key=lambda lv: lv["cost"])
    if any(lv["cost"] < best["cost"] for lv in unresolved):
        return best, "unresolved"
    return best, ("reference-only" if len(ok) == 1 and best.get("reference") else "within")


def median(values):
    v = [x for x in values if x is not None and math.isfinite(x)]
    return float(np.median(v)) if v else None


# -- one knob's table ------------------------------------------------------------------------
MIN_PDF_RECORDS = 2000  # per run, below the surface: a shorter series gives no pdf fit


def evaluate(levels, finest, default, data, tip_window_d=None, pdf_boot=200, kind="grow"):
    """Rows of a knob's table, finest first. data: level -> seed -> record (see
    accuracy_runs.collect / run_prep). kind 'grow' compares <F>, std, the tip path and the pdf;
    'prep' compares Φ and Z."""
    from study import pdf_fit  # scipy's optimizer: only when a table is made

    order = [finest] + [v for v in levels if v != finest]
    ref = data.get(finest, {})
    ok = lambda recs: {s: r for s, r in recs.items() if "failed" not in r}
    ref_ok = ok(ref)
    ref_fit = None
    fields = ("mean", "std") if kind == "grow" else ("phi", "z")
    if kind == "grow":
        long_enough = ref_ok and all(r["records"] >= MIN_PDF_RECORDS for r in ref_ok.values())
        if long_enough:
            ref_fit = pdf_fit.fit_group([r["force"] for r in ref_ok.values()], n_boot=pdf_boot)
    if kind == "grow" and tip_window_d:
        # the window, cut to the shortest run's growth when a run grew less (a shallow run)
        ends = [r["tip_s"][-1] for recs in data.values() for r in ok(recs).values() if len(r["tip_s"])]
        tip_window_d = min([tip_window_d] + ends) if ends else tip_window_d
    rows = []
    for v in order:
        recs = data.get(v, {})
        good = ok(recs)
        row = {"value": v, "reference": v == finest, "default": v == default,
               "runs": len(recs), "done": len(good),
               "failed": {s: r["failed"] for s, r in recs.items() if "failed" in r},
               # the cost: CPU time where the runs measured it (a shared machine's wall clock
               # charges a run for its neighbours), else wall time (the preparations)
               "cost": median([r.get("cpu") if r.get("cpu") is not None else r.get("wall")
                               for r in good.values()]),
               "wall": median([r.get("wall") for r in good.values()]),
               "cpu": median([r.get("cpu") for r in good.values()]),
               "errors": {}, "values": {}}
        for f in fields:
            row["values"][f] = mean_ci([r[f] for r in good.values()])
            row["errors"][f] = difference({s: r[f] for s, r in good.items()},
                                          {s: r[f] for s, r in ref_ok.items()})
        if kind == "grow":
            row["errors"]["F"] = row["errors"]["mean"]
            # each seed's ⟨F⟩, and how many seeds agree with the finest level's own run of the seed
            row["per_seed"] = {s: r["mean"] for s, r in good.items()}
            row["seeds_within"] = seeds_within(row["per_seed"],
                                               {s: r["mean"] for s, r in ref_ok.items()})
            # the energy balance: residual / root work of each run, and its difference to the finest
            row["values"]["energy"] = mean_ci([r.get("energy") for r in good.values()])
            row["errors"]["energy"] = difference({s: r.get("energy") for s, r in good.items()},
                                                 {s: r.get("energy") for s, r in ref_ok.items()})
            for k in ("steps", "dt", "substeps"):
                row[k] = median([r.get(k) for r in good.values()])
            tips = {}
            for s, r in good.items():
                if s in ref_ok:
                    q = ref_ok[s]
                    tips[s] = tip_rms(r["tip_s"], r["tip_xy"], q["tip_s"], q["tip_xy"], tip_window_d)
            m, ci, n = mean_ci(list(tips.values()))
            row["errors"]["tip"] = {"diff": m, "ci": ci, "n": n, "per_seed": tips, "window_d": tip_window_d}
            short = not good or any(r["records"] < MIN_PDF_RECORDS for r in good.values())
            if short or ref_fit is None:
                row["pdf"] = "n/a (series too short)"
            else:
                fit = pdf_fit.fit_group([r["force"] for r in good.values()], n_boot=pdf_boot)
                row["pdf"] = {"alpha": fit.get("alpha"), "beta": fit.get("beta"),
                              "alpha_err": fit.get("alpha_err"), "beta_err": fit.get("beta_err")}
                row["errors"]["alpha"] = pdf_error(fit, ref_fit, "alpha")
                row["errors"]["beta"] = pdf_error(fit, ref_fit, "beta")
        else:
            row["errors"]["F"] = None
        rows.append(row)
    dflt = next((r for r in rows if r["default"]), None)
    for r in rows:
        r["cost_ratio"] = (r["cost"] / dflt["cost"]) if dflt and dflt["cost"] and r["cost"] else None
    return rows


def choose_prep(rows):
    """The prep knob's rule: the cheapest level whose Φ and Z errors are both within their CI."""
    cand = []
    for r in rows:
        if r["cost"] is None:
            continue
        if r["reference"] or all(r["errors"][f].get("significant") is False for f in ("phi", "z")):
            cand.append(r)
    if not cand:
        return None, "none"
    best = min(cand, key=lambda r: r["cost"])
    return best, ("reference-only" if len(cand) == 1 and best["reference"] else "within")
