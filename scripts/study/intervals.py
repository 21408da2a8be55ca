"""95 % confidence intervals of ensemble means and of their differences (Student's t)."""
import numpy as np
from scipy import stats as sps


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
