"""The accuracy map's report: a table per knob, a Pareto figure per knob (error against CPU
time per run, log x, the default marked, the tolerance shaded) and the default chosen from the
numbers, in one sentence per knob."""
import json
import math
import os

from study import accuracy_metrics as am
from study import spec as spec_mod


def num(v, fmt="%.3g"):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "–"
    return fmt % v


def level_text(knob, v):
    if knob.name == "root.substeps" and v == 0:
        return "0 (auto)"
    return spec_mod.fmt(v) if isinstance(v, (int, float)) else str(v)


def err_text(e, fmt="%+.3g"):
    """'+0.12 ± 0.3' with a trailing * when significant; '0 (ref.)' / '–'."""
    if not e or e.get("diff") is None or not math.isfinite(e["diff"]):
        return "–"
    ci = e.get("ci")
    s = (fmt % e["diff"]) + (" ± %.2g" % ci if ci is not None and math.isfinite(ci) else " ± –")
    if e.get("neighbour_r") is not None:
        s += " (r %.2f)" % e["neighbour_r"]
    return s + (" *" if e.get("significant") else "")


def mean_text(m):
    v, ci, n = m
    if n == 0:
        return "–"
    return "%.3g ± %s" % (v, "%.2g" % ci if math.isfinite(ci) else "–")


def grow_table(knob, rows):
    lines = ["| %s | runs done | CPU s/run (median: the cost) | cost / default | wall s/run | steps | substeps "
             "| ⟨F⟩ [⟨m⟩g] | ⟨F⟩ error | std error | tip path RMS [⟨d⟩] | α error | β error "
             "| energy residual / root work | its error | seeds within ±%.0f %% |" % (knob.name, 100 * am.RESOLVE),
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        tags = [t for t, on in (("finest", r["reference"]), ("default", r["default"])) if on]
        lv = level_text(knob, r["value"]) + (" (%s)" % ", ".join(tags) if tags else "")
        ev = r["values"].get("energy", (0, 0, 0))
        etext = "–" if not ev[2] else "%.2g ± %s" % (ev[0], num(ev[1], "%.2g"))
        if r["reference"]:
            fe = se = te = ae = be = ee = "0 (reference)"
        else:
            fe, se = err_text(r["errors"]["F"]), err_text(r["errors"]["std"])
            ee = err_text(r["errors"].get("energy"), "%+.2g")
            t = r["errors"]["tip"]
            te = "–" if not t["n"] else ("%.3g ± %s" % (t["diff"], num(t["ci"], "%.2g")))
            if isinstance(r.get("pdf"), str):
                ae = be = r["pdf"]
            else:
                ae, be = err_text(r["errors"].get("alpha")), err_text(r["errors"].get("beta"))
        if r["reference"] and isinstance(r.get("pdf"), str):
            ae = be = r["pdf"]
        k, n = r.get("seeds_within") or (0, 0)
        within = "–" if r["reference"] or not n else "%d/%d" % (k, n)
        lines.append("| %s | %d/%d | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            lv, r["done"], r["runs"], num(r["cost"]), num(r["cost_ratio"], "%.2f"), num(r.get("wall")),
            num(r["steps"], "%.3g"), num(r["substeps"], "%d"), mean_text(r["values"]["mean"]),
            fe, se, te, ae, be, etext, ee, within))
    for r in rows:
        for members, why in failure_groups(r["failed"]):
            lines.append("")
            lines.append("- level %s, %s did not finish: %s" % (
                level_text(knob, r["value"]), members_text(members), why.replace("|", "\\|")))
    return lines


def failure_groups(failed):
    """[(members, why)] of {member: why}: the members that failed for the same reason
    together (a sample that could not be prepared fails every seed position grown in it),
    in the order of their first member."""
    groups = {}
    for member, why in sorted(failed.items()):
        groups.setdefault(why, []).append(member)
    return [(members, why) for why, members in groups.items()]


def prep_table(knob, rows):
    lines = ["| %s | samples | prep wall s (median) | cost / default | Φ | Φ error | Z | Z error |" % knob.name,
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        tags = [t for t, on in (("finest", r["reference"]), ("default", r["default"])) if on]
        lv = level_text(knob, r["value"]) + (" (%s)" % ", ".join(tags) if tags else "")
        pe = "0 (reference)" if r["reference"] else err_text(r["errors"]["phi"], "%+.2g")
        ze = "0 (reference)" if r["reference"] else err_text(r["errors"]["z"], "%+.2g")
        phi, z = r["values"]["phi"], r["values"]["z"]
        lines.append("| %s | %d/%d | %s | %s | %s | %s | %s | %s |" % (
            lv, r["done"], r["runs"], num(r["cost"]), num(r["cost_ratio"], "%.2f"),
            "%.5f ± %s" % (phi[0], num(phi[1], "%.2g")) if phi[2] else "–", pe,
            "%.3f ± %s" % (z[0], num(z[1], "%.2g")) if z[2] else "–", ze))
    for r in rows:
        for seed, why in sorted(r["failed"].items()):
            lines += ["", "- level %s, particles.seed %s failed: %s" % (level_text(knob, r["value"]), seed, why)]
    return lines


def drift_line(d, gain):
    """The report's line on the cost axis's drift (accuracy_runs.cost_drift)."""
    if d.get("ratio") is None:
        return "the cost's drift: the defaults' ensemble run again at the end did not finish"
    return ("the cost's drift: the defaults' ensemble, run again after every knob (the same %d "
            "runs%s), took %.3g× the CPU time of its first run (median; per seed %s): costs "
            "measured in different periods of this machine differ by that much, so the default "
            "rule's saving threshold is %.0f %%" % (
                len(d["seeds"]), ", the same ⟨F⟩ bit for bit" if d["same_results"] else
                ", but NOT the same ⟨F⟩: the runs are not deterministic",
                d["ratio"], ", ".join("%.3g" % r for r in d["ratios"]), 100 * gain))


def errs_text(r, kind):
    """A level's errors as the rule reads them: ⟨F⟩ and std (grow), Φ and Z (prep)."""
    keys = (("⟨F⟩", "F"), ("std", "std")) if kind == "grow" else (("Φ", "phi"), ("Z", "z"))
    return ", ".join("%s %s" % (label, err_text(r["errors"][k])) for label, k in keys
                     if r["errors"].get(k))


def sentence(knob, rows, chosen, why, kind="grow", gain=None):
    """The default and the reason, from the numbers (the rule: accuracy_metrics.choose, and
    choose_prep for the preparation criterion)."""
    dflt = next((r for r in rows if r["default"]), None)
    ref = next((r for r in rows if r["reference"]), None)
    name = knob.name
    if chosen is None:
        return "%s: no default follows from these runs: no level finished%s." % (
            name, "" if ref and ref["cost"] else " (the finest level did not finish)")
    tol = 100 * am.RESOLVE
    gain = am.GAIN if gain is None else gain
    cv = level_text(knob, chosen["value"])
    unit = "CPU s/run" if kind == "grow" else "s/sample"
    cost = "%s %s" % (num(chosen["cost"]), unit)
    etxt = "the finest level" if chosen["reference"] else errs_text(chosen, kind)
    rmean = ((ref or {}).get("values", {}).get("mean") or (None,))[0]
    if kind != "grow":
        shown = "Φ and Z errors within their 95 % CIs"
    elif rmean:
        shown = "errors shown within ±%.0f %% of the finest level's ⟨F⟩ and std (their whole 95 %% CIs)" % tol
    else:  # no finest-level value to scale a tolerance by
        shown = "⟨F⟩ and std errors not significant"
    cheaper = [r for r in rows if r["cost"] is not None and not r["reference"]
               and r["cost"] < chosen["cost"]]
    listing = "; ".join("%s: %s" % (level_text(knob, r["value"]), errs_text(r, kind)) for r in cheaper)
    dflt_bad = ""
    if dflt is not None and dflt is not chosen and dflt.get("rule") == "bad":
        dflt_bad = "; today's default %s has an error significant beyond the tolerance (%s)" % (
            level_text(knob, dflt["value"]), errs_text(dflt, kind))
    dtxt = "–"
    if dflt is not None:
        dtxt = level_text(knob, dflt["value"])
        if dflt.get("cost") and chosen.get("cost"):
            dtxt += ": %s %s; this level %.2f× its cost" % (num(dflt["cost"]), unit, chosen["cost"] / dflt["cost"])
    head = ("%s: default %s kept (%s, %s)" % (name, cv, etxt, cost) if dflt is chosen else
            "%s: default %s (today's default %s)" % (name, cv, dtxt))
    if why == "reference-only" and dflt is not chosen:
        return ("%s: every cheaper level that finished has an error significant beyond the "
                "tolerance (%s)." % (head, listing or "none finished"))
    if why == "unresolved":
        opens = [r for r in cheaper if r.get("rule") == "open"]
        open_ = "; ".join("%s: %s" % (level_text(knob, r["value"]), errs_text(r, kind)) for r in opens)
        needs = [(r, am.seeds_needed(r, ref)) for r in opens]
        need = "; ".join("%s %s" % (level_text(knob, r["value"]), "about %d seeds" % n
                                    if math.isfinite(n) else "no number of seeds (a difference "
                                    "is at or beyond the tolerance)")
                         for r, n in needs if n is not None)
        need = (" (if the paired differences keep these seeds' mean and spread: %s)" % need
                if need else "")
        return ("%s: the cheaper levels %s are not shown within ±%.0f %% of the finest level's ⟨F⟩ "
                "and std (their 95 %% CIs reach beyond it) nor shown to differ, so these runs cannot "
                "tell whether they are as accurate; only more seeds can tell%s%s." % (
                    head, open_, tol, need, dflt_bad))
    if dflt is chosen:
        res = ""
        e = chosen["errors"].get("F") if kind == "grow" else None
        if e and e.get("ci") is not None and math.isfinite(e["ci"]) and rmean and \
                abs(e["ci"]) > am.RESOLVE * abs(rmean):
            res = " (with %d seeds its own ⟨F⟩ CI is ±%.2g ⟨m⟩g, %.0f %% of ⟨F⟩)" % (
                (e.get("n") or (0,))[0], e["ci"], 100 * e["ci"] / abs(rmean))
        what = "saves ≥ %.0f %% of its cost with %s" % (100 * gain, shown) if kind == "grow" \
            else "is cheaper with %s" % shown
        return "%s: no other level %s%s." % (head, what, res)
    reason = "the cheapest level with %s%s (%s, %s)" % (
        shown, " that saves ≥ %.0f %% of the default's cost" % (100 * gain) if kind == "grow" else "",
        etxt, cost)
    if knob.keep and dflt is not None:
        return "%s: default %s kept, although %s is %s: %s." % (
            name, level_text(knob, dflt["value"]), cv, reason, knob.keep)
    return "%s: it is %s%s." % (head, reason, dflt_bad)


def pareto_figure(knob, rows, chosen, path, kind="grow"):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    key = "F" if kind == "grow" else "phi"
    fig, ax = plt.subplots(figsize=(5.6, 4.2))
    pts = [r for r in rows if r["cost"] is not None]
    for r in pts:
        e = r["errors"][key] if not r["reference"] else {"diff": 0.0, "ci": r["errors"][key].get("ci")}
        y = e.get("diff") if e.get("diff") is not None and math.isfinite(e.get("diff")) else 0.0
        ci = e.get("ci") if e.get("ci") is not None and math.isfinite(e.get("ci")) else 0.0
        marker = "s" if r["reference"] else "o"
        ax.errorbar([r["cost"]], [y], yerr=[ci], fmt=marker, color="C0", capsize=3, ms=6)
        if r["default"]:
            ax.plot([r["cost"]], [y], "*", color="C3", ms=16, zorder=5, label="today's default")
        if chosen is r:
            ax.plot([r["cost"]], [y], "o", mfc="none", mec="C2", ms=18, mew=2, zorder=6,
                    label="chosen default")
        ax.annotate(level_text(knob, r["value"]), (r["cost"], y), textcoords="offset points",
                    xytext=(6, 6), fontsize=8)
    ax.axhline(0, color="0.5", lw=0.8)
    ref = next((r for r in rows if r["reference"]), None)
    rmean = ((ref or {}).get("values", {}).get("mean") or (None,))[0]
    if kind == "grow" and rmean is not None and math.isfinite(rmean) and rmean:
        tol = am.RESOLVE * abs(rmean)
        ax.axhspan(-tol, tol, color="C2", alpha=0.12, lw=0,
                   label="±%.0f %% of the finest ⟨F⟩"
                   % (100 * am.RESOLVE))
    ax.set_xscale("log")
    ax.set_xlabel("CPU time per run [s] (median over the seeds)" if kind == "grow"
                  else "wall time per sample [s] (median over the seeds)")
    ax.set_ylabel("⟨F⟩ error [⟨m⟩g] (95 % CI)" if kind == "grow" else "Φ error (95 % CI)")
    ax.set_title("%s (square: finest)" % knob.name, fontsize=10)
    if pts:
        lo, hi = min(r["cost"] for r in pts), max(r["cost"] for r in pts)
        ax.set_xlim(lo / 1.6, hi * 1.6)
    h, l = ax.get_legend_handles_labels()
    if h:
        ax.legend(dict(zip(l, h)).values(), dict(zip(l, h)).keys(), fontsize=8, loc="upper center",
                  bbox_to_anchor=(0.5, -0.2), ncol=3, frameon=False, handletextpad=0.3, columnspacing=1.0)
    fig.tight_layout()
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def seeds_figure(knob, rows, path):
    """Each seed's ⟨F⟩ at every level against the finest level's run of the same seed, with the
    ±RESOLVE band around the diagonal: where the ensembles' means agree and single runs do not."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ref = next((r for r in rows if r["reference"]), None)
    if ref is None or not ref.get("per_seed"):
        return None
    fig, ax = plt.subplots(figsize=(5.2, 4.6))
    rv = ref["per_seed"]
    top = max([v for r in rows for v in (r.get("per_seed") or {}).values()] + [1.0]) * 1.08
    xs = [0.0, top]
    ax.fill_between(xs, [(1 - am.RESOLVE) * x for x in xs], [(1 + am.RESOLVE) * x for x in xs],
                    color="C2", alpha=0.12, lw=0, label="±%.0f %% of the finest run" % (100 * am.RESOLVE))
    ax.plot(xs, xs, color="0.5", lw=0.8)
    marks = "osD^v<>"
    others = [r for r in rows if not r["reference"] and r.get("per_seed")]
    for c, r in enumerate(others):
        seeds = sorted(s for s in r["per_seed"] if s in rv)
        k, n = r.get("seeds_within") or (0, 0)
        ax.plot([rv[s] for s in seeds], [r["per_seed"][s] for s in seeds], marks[c % len(marks)],
                color="C%d" % (c % 10), ms=5, mfc="none",
                label="%s%s: %d/%d within" % (level_text(knob, r["value"]),
                                              " (default)" if r["default"] else "", k, n))
    ax.set_xlim(0, top)
    ax.set_ylim(0, top)
    ax.set_xlabel("⟨F⟩ of the seed at the finest level %s [⟨m⟩g]" % level_text(knob, ref["value"]))
    ax.set_ylabel("⟨F⟩ of the same seed at the level [⟨m⟩g]")
    ax.set_title("%s: one point per seed and level" % knob.name, fontsize=10)
    ax.legend(fontsize=8, loc="upper left", frameon=False)
    fig.tight_layout()
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plain(o):
    """rows -> JSON-able (drops numpy types, nan -> None)."""
    if isinstance(o, dict):
        return {str(k): plain(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [plain(v) for v in o]
    if hasattr(o, "item"):
        o = o.item()
    if isinstance(o, float) and not math.isfinite(o):
        return None
    return o


def write_results(path, results):
    with open(path, "w") as f:
        json.dump(plain(results), f, indent=1)
        f.write("\n")


def member_text(member):
    """An ensemble member for the reader: a seed position, or the sample's particle seed and
    the position (scripts/study/accuracy_runs.py: member_key)."""
    if isinstance(member, tuple):
        return "particles.seed %d, seed x = %s" % (member[0], spec_mod.fmt(member[1]))
    return "seed x = %s" % spec_mod.fmt(member)


def members_text(members):
    """Several ensemble members for the reader, the seed positions of one sample together:
    "particles.seed 13, seed x = 0.2, 0.32 (2 runs)"."""
    if len(members) == 1:
        return member_text(members[0])
    by_sample = {}
    for m in members:
        by_sample.setdefault(m[0] if isinstance(m, tuple) else None, []).append(
            m[1] if isinstance(m, tuple) else m)
    parts = [("seed x = " if ps is None else "particles.seed %d, seed x = " % ps)
             + ", ".join(spec_mod.fmt(x) for x in xs) for ps, xs in by_sample.items()]
    return "%s (%d runs)" % ("; ".join(parts), len(members))


def relpath(target, report):
    return os.path.relpath(target, os.path.dirname(os.path.abspath(report)))
