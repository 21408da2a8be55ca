"""Per-run statistics of the cap force and grouping of runs."""
import numpy as np


def run_stats(force_mg):
    """<F>, std (n-1, as the C++ summary), max, zero and negative fractions, in <m>g."""
    f = np.asarray(force_mg, dtype=float)
    n = len(f)
    return {
        "records": n,
        "mean_mg": float(np.mean(f)),
        "std_mg": float(np.std(f, ddof=1)) if n > 1 else 0.0,
        "max_mg": float(np.max(f)),
        "zero_fraction": float(np.mean(f == 0)),
        "negative_fraction": float(np.mean(f < 0)),
    }


def group_runs(runs):
    """group_key -> [runs], in the order first met."""
    groups = {}
    for r in runs:
        groups.setdefault(r.group_key(), []).append(r)
    return groups


def group_label(key):
    """Readable label of a group key: 'grow sample=ref root.kb=0.55'."""
    kind, sample, items = key
    parts = [kind, "sample=" + sample] + ["%s=%s" % (k, fmt_num(v)) for k, v in items]
    return " ".join(parts)


def fmt_num(v):
    if isinstance(v, (int, float, np.floating)):
        return "%.4g" % v
    return str(v)


def mean_std(values):
    """(mean, std over runs with n-1, n); std is 0 for a single value."""
    v = np.asarray(values, dtype=float)
    n = len(v)
    return float(np.mean(v)), (float(np.std(v, ddof=1)) if n > 1 else 0.0), n
